#include "cli_common.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <utility>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/point_cloud.hpp"

namespace grasp::cli {

nlohmann::json ToJson(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json ToJson(const Eigen::Isometry3d& X) {
  nlohmann::json rows = nlohmann::json::array();
  const Eigen::Matrix4d m = X.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

nlohmann::json ToJsonRowMajor(const Eigen::Matrix3d& R) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({R(r, 0), R(r, 1), R(r, 2)});
  return rows;
}

void WriteOutput(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text << '\n';
    return;
  }
  WriteFileAtomically(path, text + '\n', "output");
}

void CheckStdout() {
  std::cout.flush();
  if (!std::cout) throw FileError("standard output: write failed (disk full or closed?); the output is incomplete");
}

CLI::Validator FiniteNumber(double min, double max, const std::string& unit, bool min_open) {
  const std::string range =
      fmt::format("{}{}, {}]{}{}", min_open ? "(" : "[", min, max, unit.empty() ? "" : " ", unit);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double value = 0.0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
          return fmt::format("{}: expected a finite number in {}", QuoteForMessage(text), range);
        }
        if (value < min || value > max || (min_open && value == min)) {
          return fmt::format("{}: expected a value in {}", QuoteForMessage(text), range);
        }
        return {};
      },
      "NUMBER in " + range);
}

CLI::Validator SeedNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end) {
          return fmt::format("{}: expected an unsigned 64-bit integer (0 … 18446744073709551615)",
                             QuoteForMessage(text));
        }
        return {};
      },
      "UINT64");
}

}  // namespace grasp::cli

#include <filesystem>

#include "grasp/planner/grasp_planner.hpp"

namespace grasp::cli {

PlanningConfig LoadPlanningConfig(const std::string& path) {
  PlanningConfig config;
  if (path.empty()) return config;
  std::vector<OptionGroup> groups = {DescribeHullOptions(config.hull)};
  for (auto& g : DescribePlannerOptions(config.planner)) groups.push_back(std::move(g));
  groups.push_back(DescribeAntipodalOptions(config.antipodal));
  groups.push_back(DescribeFlatFaceOptions(config.flat_face));
  groups.push_back(DescribeContactPlannerOptions(config.contact));
  LoadOptionsYamlFile(path, groups);
  ValidatePlannerOptions(config.planner);
  ValidateContactPlannerOptions(config.contact);
  return config;
}

std::string PlanningConfigYaml(PlanningConfig config) {
  std::vector<OptionGroup> groups = {DescribeHullOptions(config.hull)};
  for (auto& g : DescribePlannerOptions(config.planner)) groups.push_back(std::move(g));
  groups.push_back(DescribeAntipodalOptions(config.antipodal));
  groups.push_back(DescribeFlatFaceOptions(config.flat_face));
  groups.push_back(DescribeContactPlannerOptions(config.contact));
  return SaveOptionsYamlString(groups);
}

nlohmann::json GraspJson(const PlannedGrasp& g, PlannerKind planner, const ContactScoreWeights* contact_weights) {
  const auto& c = g.candidate;
  const auto& p = g.pose;
  nlohmann::json terms = nullptr;
  const bool thesis_terms = planner == PlannerKind::kThesis || (planner == PlannerKind::kContact && !c.contact);
  if (thesis_terms) terms = {{"area", c.terms.area}, {"com", c.terms.com}, {"centre", c.terms.centre}};
  nlohmann::json out = {
      {"grip_val", c.grip_val},
      {"terms", terms},
      {"width_m", c.width_m},
      {"normal", ToJson(c.normal)},
      {"facet_area_m2", c.facet_area_m2},
      {"p_facet", ToJson(c.p_facet)},
      {"p_opposite", ToJson(c.p_opposite)},
      {"tip_centre", ToJson(c.tip_centre)},
      {"support_raise_m", c.support_raise_m},
      {"approach", ToJson(p.approach)},
      {"approach_point", ToJson(p.approach_point)},
      {"X_WG", ToJson(p.X_WG)},
      {"angles_rad", {{"theta_x", p.theta_x}, {"theta_y", p.theta_y}, {"theta_z", p.theta_z}}},
      {"class", c.class_id >= 0 ? nlohmann::json(c.class_id) : nlohmann::json(nullptr)},
      {"d_com_m", c.d_com_m},
      {"dist_b_minus_dist_a_m", c.dist_b_minus_dist_a_m},
  };
  if (planner == PlannerKind::kContact) {
    out["stage"] = c.contact ? "contact" : "thesis";
    out["housing_raise_m"] = c.housing_raise_m;
    if (c.contact) {
      const ContactTerms& t = *c.contact;
      out["terms"] = {{"com", t.com}, {"alignment", t.alignment}, {"patch", t.patch}, {"depth", t.depth}};
      out["patch_area_m2"] = {t.patch_area_m2[0], t.patch_area_m2[1]};
      out["contact_depth_m"] = t.depth_m;
      out["com_arm_m"] = t.com_arm_m;
      if (contact_weights != nullptr) {
        out["weights"] = {{"com", contact_weights->com},
                          {"alignment", contact_weights->alignment},
                          {"patch", contact_weights->patch},
                          {"depth", contact_weights->depth}};
      }
    }
  }
  return out;
}

namespace {

// Both overloads: `Points` is const Eigen::Matrix3Xd& (the filter copies the
// points kept) or Eigen::Matrix3Xd (moved in: filtered in place). Either way
// the filtered points are moved into the hull.
template <typename Points>
PlanningHull PlanningHullOf(const std::string& cloud_path, Points&& points, const PlanningConfig& config) {
  return WithErrorContext(cloud_path, [&] {
    PlanningHull planning;
    planning.points_in = static_cast<std::size_t>(points.cols());
    if (!points.allFinite()) CheckFinite(points, "ComputeConvexHull: cloud");  // names the point by its file index
    planning.kept = PointsAboveSupport(points, config.planner);  // §6.4.5, the one place the filter runs
    if (planning.kept.size() < 4) {
      throw DegenerateInputError(fmt::format(
          "cloud has {} points at least planner.min_point_height_m = {} m above the table (of {} given); a hull "
          "needs at least 4 non-coplanar points",
          planning.kept.size(), config.planner.min_point_height_m, planning.points_in));
    }
    planning.hull = ComputeConvexHull(SelectPoints(std::forward<Points>(points), planning.kept), config.hull);
    return planning;
  });
}

}  // namespace

PlanningHull ComputePlanningHull(const std::string& cloud_path, const Eigen::Matrix3Xd& points,
                                 const PlanningConfig& config) {
  return PlanningHullOf(cloud_path, points, config);
}

PlanningHull ComputePlanningHull(const std::string& cloud_path, Eigen::Matrix3Xd&& points,
                                 const PlanningConfig& config) {
  return PlanningHullOf(cloud_path, std::move(points), config);
}

nlohmann::json HullSummaryJson(const PlanningHull& planning) {
  const ConvexHull& hull = planning.hull;
  return {
      {"points_in", planning.points_in},
      {"points_used", hull.points.cols()},
      {"vertices", hull.vertex_indices.size()},
      {"facets", hull.facets.size()},
      {"area_m2", hull.area},
      {"volume_m3", hull.volume},
      {"com", ToJson(hull.solid_centroid)},
      {"surface_centroid", ToJson(hull.surface_centroid)},
  };
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace grasp::cli
