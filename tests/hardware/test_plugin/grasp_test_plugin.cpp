// A plug-in with its own small devices, registered through the entry point the
// way an out-of-tree backend would be (docs/hardware.md).
#include <cmath>
#include <cstdint>
#include <memory>

#include "grasp/hardware/registry.hpp"

namespace {

// A camera that renders a gradient whose top-left sample counts the frames.
class GradientCamera final : public grasp::Camera {
 public:
  explicit GradientCamera(const grasp::BackendContext& context)
      : clock_(context.clock),
        width_(context.params.Integer("width_px", 64, 1, 4096)),
        height_(context.params.Integer("height_px", 48, 1, 4096)),
        period_s_(1.0 / context.params.Number("frame_rate_hz", 60.0, 1e-3, 1e6)) {}

 protected:
  grasp::CaptureResult DoCapture(double /*timeout_s*/) override {
    clock_.SleepFor(period_s_);
    grasp::Image image;
    image.width = width_;
    image.height = height_;
    image.channels = 3;
    image.stamp_s = clock_.NowS();
    image.data.resize(static_cast<std::size_t>(width_ * height_ * 3));
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        std::uint8_t* p = &image.data[static_cast<std::size_t>((y * width_ + x) * 3)];
        p[0] = static_cast<std::uint8_t>(x);
        p[1] = static_cast<std::uint8_t>(y);
        p[2] = static_cast<std::uint8_t>(frame_);
      }
    }
    ++frame_;
    return {grasp::Status::Ok(), std::move(image)};
  }
  grasp::CameraCalibration DoCalibration() const override { return {}; }

 private:
  grasp::Clock& clock_;
  int width_;
  int height_;
  double period_s_;
  int frame_ = 0;
};

// An arm whose tool origin reaches a ball around the base; moves at the commanded speed.
class BallArm final : public grasp::Arm {
 public:
  explicit BallArm(const grasp::BackendContext& context)
      : clock_(context.clock), reach_m_(context.params.Number("reach_m", 0.9, 0.01, 10.0)) {
    X_BF_.translation() = Eigen::Vector3d(0.3, 0.0, 0.3);
  }

 protected:
  grasp::Status DoMoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double /*timeout_s*/) override {
    if (X_BT.translation().norm() > reach_m_) {
      return grasp::Status::Failure(grasp::StatusCode::kOutOfReach, "beyond the ball of reach");
    }
    clock_.SleepFor(((X_BF_ * X_FT_).translation() - X_BT.translation()).norm() / speed_mps);
    X_BF_ = X_BT * X_FT_.inverse();
    return grasp::Status::Ok();
  }
  grasp::PoseReading DoReadToolPose() override { return {grasp::Status::Ok(), X_BF_ * X_FT_}; }
  grasp::Status DoSetToolTransform(const Eigen::Isometry3d& X_FT) override {
    X_FT_ = X_FT;
    return grasp::Status::Ok();
  }
  Eigen::Isometry3d DoToolTransform() const override { return X_FT_; }

 private:
  grasp::Clock& clock_;
  double reach_m_;
  Eigen::Isometry3d X_BF_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_FT_ = Eigen::Isometry3d::Identity();
};

// A two-position gripper: open or shut, instantly, holding nothing.
class BangBangGripper final : public grasp::Gripper {
 public:
  explicit BangBangGripper(const grasp::BackendContext& context)
      : open_width_m_(context.params.Number("open_width_m", 0.05, 0.001, 1.0)), width_m_(open_width_m_) {}

 protected:
  grasp::Status DoOpen() override {
    width_m_ = open_width_m_;
    return grasp::Status::Ok();
  }
  grasp::Status DoClose(double /*force_n*/) override {
    width_m_ = 0.0;
    return grasp::Status::Ok();
  }
  grasp::GripperState DoReadState() override { return {grasp::Status::Ok(), width_m_, false}; }

 private:
  double open_width_m_;
  double width_m_;
};

}  // namespace

GRASP_DEFINE_PLUGIN(registry) {
  registry.Register<GradientCamera>("plugin_camera");
  registry.Register<BallArm>("plugin_arm");
  registry.Register<BangBangGripper>("plugin_gripper");
}
