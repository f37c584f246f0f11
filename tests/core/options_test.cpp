#include "grasp/core/options.hpp"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

using ::testing::HasSubstr;

struct Demo {
  double width_m = 0.07;
  int count = 3;
  bool enabled = true;
  std::string label = "thesis";
};

std::vector<OptionGroup> Describe(Demo& d) {
  return {OptionGroup{"demo",
                      {NumberField("width_m", d.width_m, 0.0, 0.2, "m", "jaw opening"),
                       IntegerField("count", d.count, 1, 10, "how many"),
                       FlagField("enabled", d.enabled, "on or off"),
                       TextField("label", d.label, "a name")}}};
}

TEST(Options, LoadsKnownKeysAndKeepsTheRest) {
  Demo d;
  auto groups = Describe(d);
  LoadOptionsYamlString("demo:\n  width_m: 0.05\n  enabled: false\n", "cfg.yaml", groups);
  EXPECT_DOUBLE_EQ(d.width_m, 0.05);
  EXPECT_FALSE(d.enabled);
  EXPECT_EQ(d.count, 3);
  EXPECT_EQ(d.label, "thesis");
}

TEST(Options, RejectsUnknownKeyByName) {
  Demo d;
  auto groups = Describe(d);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { LoadOptionsYamlString("demo:\n  widht_m: 0.05\n", "cfg.yaml", groups); },
      "cfg.yaml: demo.widht_m: unknown key", "width_m"));
}

TEST(Options, RejectsUnknownGroup) {
  Demo d;
  auto groups = Describe(d);
  EXPECT_THROW(LoadOptionsYamlString("planer:\n  width_m: 0.05\n", "cfg.yaml", groups), InvalidArgumentError);
}

TEST(Options, RejectsOutOfRangeByName) {
  Demo d;
  auto groups = Describe(d);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { LoadOptionsYamlString("demo:\n  width_m: 0.5\n", "cfg.yaml", groups); }, "demo.width_m = 0.5",
      "[0, 0.2] m"));
  EXPECT_THROW(LoadOptionsYamlString("demo:\n  count: 11\n", "cfg.yaml", groups), InvalidArgumentError);
}

TEST(Options, RejectsWrongTypes) {
  Demo d;
  auto groups = Describe(d);
  EXPECT_THROW(LoadOptionsYamlString("demo:\n  width_m: wide\n", "c", groups), InvalidArgumentError);
  EXPECT_THROW(LoadOptionsYamlString("demo:\n  count: 2.5\n", "c", groups), InvalidArgumentError);
  EXPECT_THROW(LoadOptionsYamlString("demo:\n  enabled: maybe\n", "c", groups), InvalidArgumentError);
  EXPECT_THROW(LoadOptionsYamlString("demo:\n  width_m: [1, 2]\n", "c", groups), InvalidArgumentError);
}

TEST(Options, SyntaxErrorIsAFileError) {
  Demo d;
  auto groups = Describe(d);
  EXPECT_THROW(LoadOptionsYamlString("demo: [unclosed\n", "c", groups), FileError);
}

TEST(Options, MissingFileIsAFileError) {
  Demo d;
  auto groups = Describe(d);
  EXPECT_THROW(LoadOptionsYamlFile("/nonexistent/cfg.yaml", groups), FileError);
}

TEST(Options, SaveThenLoadRoundTrips) {
  Demo a;
  a.width_m = 0.1 / 3.0;  // not exactly representable in short decimal
  a.count = 7;
  a.enabled = false;
  a.label = "a: tricky \"label\"";
  auto groups_a = Describe(a);
  const std::string yaml = SaveOptionsYamlString(groups_a);
  Demo b;
  auto groups_b = Describe(b);
  LoadOptionsYamlString(yaml, "saved", groups_b);
  EXPECT_EQ(b.width_m, a.width_m);
  EXPECT_EQ(b.count, a.count);
  EXPECT_EQ(b.enabled, a.enabled);
  EXPECT_EQ(b.label, a.label);
}

TEST(Options, ValidateNamesTheField) {
  Demo d;
  d.width_m = std::nan("");
  auto groups = Describe(d);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { ValidateOptions(groups); }, "demo.width_m"));
}

}  // namespace
}  // namespace grasp

namespace grasp {
namespace {

enum class Colour { kRed, kGreen, kBlue };

TEST(Options, ChoiceFieldLoadsSavesAndRejects) {
  Colour colour = Colour::kRed;
  std::vector<OptionGroup> groups = {
      OptionGroup{"paint", {ChoiceField("colour", colour, {"red", "green", "blue"}, "which colour")}}};
  LoadOptionsYamlString("paint:\n  colour: blue\n", "c", groups);
  EXPECT_EQ(colour, Colour::kBlue);
  EXPECT_THAT(SaveOptionsYamlString(groups), ::testing::HasSubstr("colour: blue"));
  EXPECT_TRUE(
      ThrowsWithMessage<InvalidArgumentError>([&] { LoadOptionsYamlString("paint:\n  colour: purple\n", "c", groups); },
                                              "paint.colour = 'purple': expected one of: red, green, blue"));
  EXPECT_EQ(colour, Colour::kBlue);
}

}  // namespace
}  // namespace grasp

namespace grasp {
namespace {

TEST(Options, InfinitySavesAsYamlInfinity) {
  double height = -std::numeric_limits<double>::infinity();
  std::vector<OptionGroup> groups = {
      OptionGroup{"g", {NumberField("h_m", height, -std::numeric_limits<double>::infinity(), 1.0, "m", "height")}}};
  const std::string yaml = SaveOptionsYamlString(groups);
  EXPECT_THAT(yaml, ::testing::HasSubstr("h_m: -.inf"));
  height = 0.0;
  LoadOptionsYamlString(yaml, "saved", groups);
  EXPECT_EQ(height, -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace grasp
