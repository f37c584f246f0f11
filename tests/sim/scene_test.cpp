#include "grasp/sim/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

TEST(Playfield, LayoutIsDeterministicAndCoversTheGrid) {
  const PlayfieldOptions options;
  const std::vector<PlayfieldBump> a = MakePlayfieldBumps(options);
  const std::vector<PlayfieldBump> b = MakePlayfieldBumps(options);
  // 0.32 m / 0.04 m + 1 = 9 columns, 0.44 / 0.04 + 1 = 12 rows.
  ASSERT_EQ(a.size(), 9u * 12u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre_W, b[i].centre_W);
    const double top = a[i].centre_W.z() + a[i].radius_m;
    EXPECT_GE(top, options.bump_height_min_m);
    EXPECT_LE(top, options.bump_height_max_m);
  }
  PlayfieldOptions other = options;
  other.layout_seed = options.layout_seed + 1;
  EXPECT_NE(MakePlayfieldBumps(other)[0].centre_W, a[0].centre_W);
}

TEST(Playfield, BadOptionsNameTheField) {
  PlayfieldOptions options;
  options.bump_height_max_m = 0.05;  // above the sphere's diameter
  EXPECT_TRUE(
      ThrowsWithMessage<InvalidArgumentError>([&] { MakePlayfieldBumps(options); }, "bump_height_max_m = 0.05"));
  options = {};
  options.bump_pitch_m = -1.0;
  EXPECT_THROW(MakePlayfieldBumps(options), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp
