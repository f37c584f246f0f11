// Fuzz target: the options YAML of `grasp plan` / `grasp hull --config`,
// with the groups LoadPlanningConfig (apps/grasp/cli_common.cpp) builds: the
// hull group and the planner groups, then ValidatePlannerOptions.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_util.hpp"
#include "grasp/core/options.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/planner_options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = grasp::fuzz::AsText(data, size);
  return grasp::fuzz::Guarded([&] {
    grasp::HullOptions hull;
    grasp::PlannerOptions planner;
    std::vector<grasp::OptionGroup> groups = {grasp::DescribeHullOptions(hull)};
    for (auto& g : grasp::DescribePlannerOptions(planner)) groups.push_back(std::move(g));
    grasp::LoadOptionsYamlString(text, "config.yaml", groups);
    grasp::ValidatePlannerOptions(planner);
    // What `--print-config` does with the result: it must write back.
    (void)grasp::SaveOptionsYamlString(groups);
  });
}
