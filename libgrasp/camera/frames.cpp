#include "grasp/camera/frames.hpp"

#include <fmt/format.h>

#include <cmath>
#include <deque>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

namespace grasp {
namespace {

constexpr int kFrameCount = 9;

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
  if (!IsRigidTransform(X_AB)) {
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

FramePose<Frame::kWorld, Frame::kRobotBase> RobotBaseInWorld() {
  return FramePose<Frame::kWorld, Frame::kRobotBase>(RobotBaseInWorldPose());
}

FramePose<Frame::kRobot, Frame::kGripper> GripperInRobot(const MountModel& mounts) {
  return FramePose<Frame::kRobot, Frame::kGripper>(GripperInFlange(mounts));
}

FramePose<Frame::kRobot, Frame::kCamera> CameraInRobot(const MountModel& mounts) {
  return FramePose<Frame::kRobot, Frame::kCamera>(CameraInFlange(mounts));
}

FramePose<Frame::kRobot, Frame::kLaser> LaserInRobot(const MountModel& mounts) {
  return FramePose<Frame::kRobot, Frame::kLaser>(LaserInFlange(mounts));
}

FramePose<Frame::kRobotBase, Frame::kRobot> RobotInRobotBase(const Eigen::Vector3d& position_m,
                                                             const Eigen::Vector3d& rpy) {
  if (!position_m.allFinite() || !rpy.allFinite()) {
    throw InvalidArgumentError("RobotInRobotBase: position and angles must be finite");
  }
  return FramePose<Frame::kRobotBase, Frame::kRobot>(PoseFromXyzRpy(position_m, rpy));
}

FrameGraph MakeWorkcellFrameGraph(const MountModel& options,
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
