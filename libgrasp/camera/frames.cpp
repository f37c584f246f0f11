#include "grasp/camera/frames.hpp"

#include <fmt/format.h>

#include <cmath>
#include <deque>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

constexpr int kFrameCount = 9;

Eigen::Isometry3d FromRowsAndTranslation(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  return X;
}

}  // namespace

const char* FrameName(Frame frame) {
  switch (frame) {
    case Frame::kWorld:
      return "w";
    case Frame::kRobotBase:
      return "rb";
    case Frame::kRobot:
      return "r";
    case Frame::kCamera:
      return "c";
    case Frame::kGripper:
      return "g";
    case Frame::kLaser:
      return "l";
    case Frame::kPoseCamera:
      return "p";
    case Frame::kObject:
      return "o";
    case Frame::kTarget:
      return "t";
  }
  return "?";
}

std::vector<Frame> FrameGraph::Path(Frame a, Frame b) const {
  if (a == b) return {a};
  std::vector<int> previous(kFrameCount, -1);
  std::vector<bool> seen(kFrameCount, false);
  std::deque<Frame> queue{a};
  seen[static_cast<int>(a)] = true;
  while (!queue.empty()) {
    const Frame f = queue.front();
    queue.pop_front();
    for (const auto& [edge, X] : edges_) {
      Frame next;
      if (edge.first == f)
        next = edge.second;
      else if (edge.second == f)
        next = edge.first;
      else
        continue;
      if (seen[static_cast<int>(next)]) continue;
      seen[static_cast<int>(next)] = true;
      previous[static_cast<int>(next)] = static_cast<int>(f);
      queue.push_back(next);
    }
  }
  if (!seen[static_cast<int>(b)]) return {};
  std::vector<Frame> path{b};
  while (path.back() != a) path.push_back(static_cast<Frame>(previous[static_cast<int>(path.back())]));
  return {path.rbegin(), path.rend()};
}

bool FrameGraph::Connected(Frame a, Frame b) const { return !Path(a, b).empty(); }

void FrameGraph::Set(Frame a, Frame b, const Eigen::Isometry3d& X_AB) {
  if (a == b) throw InvalidArgumentError(fmt::format("FrameGraph: X_{0}{0} relates a frame to itself", FrameName(a)));
  const Eigen::Matrix3d R = X_AB.linear();
  constexpr double kRigid = 1e-9;  // orthonormality of a rotation built in double precision
  if (!X_AB.matrix().allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > kRigid ||
      R.determinant() < 0.0) {
    throw InvalidArgumentError(
        fmt::format("FrameGraph: X_{}{} is not a rigid transform (rotation not orthonormal with det +1)", FrameName(a),
                    FrameName(b)));
  }
  const auto key = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
  const Eigen::Isometry3d stored = a < b ? X_AB : X_AB.inverse();
  if (edges_.count(key) == 0 && Connected(a, b)) {
    std::string through;
    for (Frame f : Path(a, b)) through += (through.empty() ? "" : " - ") + std::string(FrameName(f));
    throw InvalidArgumentError(
        fmt::format("FrameGraph: {} and {} are already joined ({}); setting X_{}{} would close a loop", FrameName(a),
                    FrameName(b), through, FrameName(a), FrameName(b)));
  }
  edges_[key] = stored;
}

Eigen::Isometry3d FrameGraph::Get(Frame a, Frame b) const {
  const std::vector<Frame> path = Path(a, b);
  if (path.empty()) {
    throw InvalidArgumentError(
        fmt::format("FrameGraph: no chain of transforms from {} to {}", FrameName(a), FrameName(b)));
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Frame from = path[k], to = path[k + 1];
    if (from < to)
      X = X * edges_.at({from, to});
    else
      X = X * edges_.at({to, from}).inverse();
  }
  return X;
}

OptionGroup DescribeWorkcellFrameOptions(WorkcellFrameOptions& o) {
  return OptionGroup{
      "frames",
      {NumberField("gripper_tip_offset_z_m", o.gripper_tip_offset_z_m, -1.0, 1.0, "m",
                   "t_zg: flange to gripper tip centre along Z_r (4-2), 26.1 mm"),
       NumberField("gripper_length_m", o.gripper_length_m, 0.0, 2.0, "m",
                   "L_g: end effector to gripper tip centre in the Z_r plane (4-2), 144.59 mm"),
       NumberField("camera_to_tool_centre_x_m", o.camera_to_tool_centre_x_m, -1.0, 1.0, "m",
                   "cameraToToolCenter_x (4-3), measured per setup"),
       NumberField("camera_to_tool_centre_y_m", o.camera_to_tool_centre_y_m, -1.0, 1.0, "m",
                   "cameraToToolCenter_y (4-3), measured per setup"),
       NumberField("laser_length_m", o.laser_length_m, 0.0, 2.0, "m", "L_l: robot to laser (4-4), 155 mm")}};
}

FramePose<Frame::kWorld, Frame::kRobotBase> RobotBaseInWorld() {
  // (4-1): axes parallel, x and y opposed; the origins coincide.
  const Eigen::Matrix3d R = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  return FramePose<Frame::kWorld, Frame::kRobotBase>(FromRowsAndTranslation(R, Eigen::Vector3d::Zero()));
}

FramePose<Frame::kRobot, Frame::kGripper> GripperInRobot(const WorkcellFrameOptions& o) {
  const double c = std::cos(M_PI / 4.0), s = std::sin(M_PI / 4.0);
  Eigen::Matrix3d R;
  R << c, -s, 0.0,    //
      s, c, 0.0,      //
      0.0, 0.0, 1.0;  // (4-2)
  const double lg = o.gripper_length_m / std::sqrt(2.0);
  return FramePose<Frame::kRobot, Frame::kGripper>(
      FromRowsAndTranslation(R, Eigen::Vector3d(lg, lg, o.gripper_tip_offset_z_m)));
}

FramePose<Frame::kRobot, Frame::kCamera> CameraInRobot(const WorkcellFrameOptions& o) {
  const double c = std::cos(M_PI / 4.0), s = std::sin(M_PI / 4.0);
  Eigen::Matrix3d R;
  R << 0.0, c, -s,    //
      0.0, s, c,      //
      1.0, 0.0, 0.0;  // (4-3)
  const double ty = o.camera_to_tool_centre_y_m / std::sqrt(2.0);
  return FramePose<Frame::kRobot, Frame::kCamera>(
      FromRowsAndTranslation(R, Eigen::Vector3d(ty, ty, o.gripper_tip_offset_z_m + o.camera_to_tool_centre_x_m)));
}

FramePose<Frame::kRobot, Frame::kLaser> LaserInRobot(const WorkcellFrameOptions& o) {
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  Eigen::Matrix3d R;
  R << -s, 0.0, c,    //
      c, 0.0, s,      //
      0.0, 1.0, 0.0;  // (4-4)
  const double ll = o.laser_length_m / std::sqrt(2.0);
  return FramePose<Frame::kRobot, Frame::kLaser>(FromRowsAndTranslation(R, Eigen::Vector3d(-ll, -ll, 0.0)));
}

FramePose<Frame::kRobotBase, Frame::kRobot> RobotInRobotBase(const Eigen::Vector3d& position_m,
                                                             const Eigen::Vector3d& rpy) {
  if (!position_m.allFinite() || !rpy.allFinite()) {
    throw InvalidArgumentError("RobotInRobotBase: position and angles must be finite");
  }
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return FramePose<Frame::kRobotBase, Frame::kRobot>(FromRowsAndTranslation(R, position_m));
}

FrameGraph MakeWorkcellFrameGraph(const WorkcellFrameOptions& options,
                                  const FramePose<Frame::kRobotBase, Frame::kRobot>& X_RbR) {
  FrameGraph graph;
  graph.Set(RobotBaseInWorld());
  graph.Set(X_RbR);
  graph.Set(GripperInRobot(options));
  graph.Set(CameraInRobot(options));
  graph.Set(LaserInRobot(options));
  return graph;
}

}  // namespace grasp
