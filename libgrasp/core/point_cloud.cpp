#include "grasp/core/point_cloud.hpp"

#include <cmath>

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {

void CheckFinite(const Eigen::Matrix3Xd& points, const std::string& what) {
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (!points.col(i).allFinite()) {
      throw DegenerateInputError(fmt::format("{}: point {} is ({}, {}, {}); expected finite coordinates",
                                             what, i, points(0, i), points(1, i), points(2, i)));
    }
  }
}

}  // namespace grasp
