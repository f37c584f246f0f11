#include "grasp/evaluation/pose_offset.hpp"

#include <gtest/gtest.h>

namespace grasp {
namespace {
}  // namespace
}  // namespace grasp
