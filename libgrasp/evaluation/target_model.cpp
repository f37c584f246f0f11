#include "grasp/evaluation/target_model.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <string_view>

#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp {
namespace {

constexpr std::string_view kMagic = "grasp-target-model";
constexpr int kVersion = 1;

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string token; in >> token;) out.push_back(token);
  return out;
}

bool ParseNumber(const std::string& token, double& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

bool ParseInteger(const std::string& token, int& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

/// A face name for the sheet: the normal's dominant axis.
std::string FaceName(const Eigen::Vector3d& n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return fmt::format("{}{}", n[axis] >= 0.0 ? '+' : '-', "xyz"[axis]);
}

}  // namespace

const RingTargetSpec* TargetModel::Find(int id) const {
  for (const RingTargetSpec& target : targets) {
    if (target.id == id) return &target;
  }
  return nullptr;
}

TargetModel ThesisBlockTargetModel() {
  TargetModel model;
  model.object = "block";
  model.targets = ThesisBlockTargets();
  model.centre_O = ThesisBlockCentre();
  return model;
}

TargetModel TargetModelForObject(const std::string& name) {
  if (name == "block") return ThesisBlockTargetModel();
  throw InvalidArgumentError(
      fmt::format("object '{}' carries no ring targets; known: block (the repeatability block, §7.3)", name));
}

void ValidateTargetModel(const TargetModel& model, const std::string& what) {
  if (!model.centre_O.allFinite()) throw InvalidArgumentError(fmt::format("{}: centre_m must be finite", what));
  if (model.targets.empty()) throw InvalidArgumentError(fmt::format("{}: has no targets", what));
  std::set<int> ids;
  for (std::size_t i = 0; i < model.targets.size(); ++i) {
    const RingTargetSpec& t = model.targets[i];
    const std::string name = fmt::format("{}: target {} (id {})", what, i, t.id);
    if (!t.centre_O.allFinite()) throw InvalidArgumentError(name + ": centre must be finite");
    if (!(t.normal_O.allFinite() && std::abs(t.normal_O.norm() - 1.0) <= 1e-6)) {
      throw InvalidArgumentError(name + ": normal must be a unit vector");
    }
    if (!(t.outer_radius_m > 0.0 && t.outer_radius_m < 1.0)) {
      throw InvalidArgumentError(fmt::format("{}: outer radius {} m; must be in (0, 1)", name, t.outer_radius_m));
    }
    if (t.rings < 1 || t.rings > kMaxTargetRings) {  // before the id's range below, which shifts by it
      throw InvalidArgumentError(fmt::format("{}: {} rings; must be in [1, {}]", name, t.rings, kMaxTargetRings));
    }
    if (!IsValidRingTargetId(t.id, t.rings)) {
      throw InvalidArgumentError(fmt::format("{}: not a valid id for {} rings (the outer ring, bit {}, must be set: "
                                             "{} … {})",
                                             name, t.rings, t.rings - 1, 1 << (t.rings - 1), (1 << t.rings) - 1));
    }
    if (!ids.insert(t.id).second) throw InvalidArgumentError(name + ": id appears twice");
  }
}

TargetModel LoadTargetModel(const std::filesystem::path& path) {
  TargetModel model = TargetModelFromText(ReadFileBytes(path, "target model"), path.string());
  if (model.object.empty()) model.object = path.stem().string();
  return model;
}

TargetModel TargetModelFromText(const std::string& text, const std::string& source) {
  const std::string& file = source;
  std::istringstream in(text);
  TargetModel model;
  double radius = 0.006;
  int rings = 5;
  bool header = false;
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> tokens = Tokens(line);
    if (tokens.empty()) continue;
    const auto fail = [&](const std::string& why) {
      return InvalidArgumentError(fmt::format("{}:{}: {}", file, line_number, why));
    };
    if (!header) {
      int version = 0;
      if (tokens.size() != 2 || tokens[0] != kMagic || !ParseInteger(tokens[1], version)) {
        throw fail(fmt::format("expected '{} {}' as the first line", kMagic, kVersion));
      }
      if (version != kVersion) throw fail(fmt::format("version {}; this build reads {}", version, kVersion));
      header = true;
      continue;
    }
    const std::string& key = tokens[0];
    const bool keyword = !key.empty() && std::isalpha(static_cast<unsigned char>(key[0]));
    if (keyword) {
      if (!model.targets.empty()) throw fail(fmt::format("'{}' must come before the first target", key));
      if (key == "object" && tokens.size() == 2) {
        model.object = tokens[1];
      } else if (key == "outer_radius_m" && tokens.size() == 2 && ParseNumber(tokens[1], radius)) {
      } else if (key == "rings" && tokens.size() == 2 && ParseInteger(tokens[1], rings)) {
      } else if (key == "centre_m" && tokens.size() == 4 && ParseNumber(tokens[1], model.centre_O.x()) &&
                 ParseNumber(tokens[2], model.centre_O.y()) && ParseNumber(tokens[3], model.centre_O.z())) {
      } else {
        throw fail(fmt::format("'{}': expected 'object NAME', 'outer_radius_m R', 'rings N' or 'centre_m X Y Z'",
                               line));
      }
      continue;
    }
    if (tokens.size() != 4 && tokens.size() != 7) {
      throw fail(fmt::format("{} values; a target is 'x y z id' or 'x y z id nx ny nz' (metres)", tokens.size()));
    }
    RingTargetSpec target;
    target.outer_radius_m = radius;
    target.rings = rings;
    for (int k = 0; k < 3; ++k) {
      if (!ParseNumber(tokens[k], target.centre_O[k])) throw fail(fmt::format("'{}': not a number", tokens[k]));
    }
    if (!ParseInteger(tokens[3], target.id)) throw fail(fmt::format("id '{}': not an integer", tokens[3]));
    if (tokens.size() == 7) {
      for (int k = 0; k < 3; ++k) {
        if (!ParseNumber(tokens[4 + k], target.normal_O[k])) {
          throw fail(fmt::format("'{}': not a number", tokens[4 + k]));
        }
      }
      const double norm = target.normal_O.norm();
      if (!(norm > 0.5 && norm < 2.0)) throw fail("the normal must be about unit length");
      target.normal_O /= norm;
    }
    model.targets.push_back(target);
  }
  if (!header) throw InvalidArgumentError(fmt::format("{}: empty; expected '{} {}'", file, kMagic, kVersion));
  ValidateTargetModel(model, file);
  return model;
}

std::string TargetModelText(const TargetModel& model) {
  ValidateTargetModel(model);
  std::string out = fmt::format("{} {}\n", kMagic, kVersion);
  out += "# Ring-barcode targets (thesis Figure 7-16): x y z [m] in the object frame, id (7-10), outward normal.\n";
  out += fmt::format("object {}\n", model.object.empty() ? "unnamed" : model.object);
  const RingTargetSpec& first = model.targets.front();
  bool uniform = true;
  for (const RingTargetSpec& t : model.targets) {
    uniform = uniform && t.outer_radius_m == first.outer_radius_m && t.rings == first.rings;
  }
  if (!uniform) throw InvalidArgumentError("target model: the file format needs one radius and ring count for all");
  out += fmt::format("outer_radius_m {:.9g}\nrings {}\n", first.outer_radius_m, first.rings);
  out += fmt::format("centre_m {:.9g} {:.9g} {:.9g}\n", model.centre_O.x(), model.centre_O.y(), model.centre_O.z());
  for (const RingTargetSpec& t : model.targets) {
    out += fmt::format("{:.9g} {:.9g} {:.9g} {} {:.9g} {:.9g} {:.9g}\n", t.centre_O.x(), t.centre_O.y(),
                       t.centre_O.z(), t.id, t.normal_O.x(), t.normal_O.y(), t.normal_O.z());
  }
  return out;
}

namespace {
void WriteNew(const std::filesystem::path& path, const std::string& bytes, bool overwrite, const char* what) {
  if (!overwrite && std::filesystem::exists(path)) {
    throw FileError(fmt::format("{}: exists; not replacing it without --force", path.string()));
  }
  WriteFileAtomically(path, bytes, what);
}
}  // namespace

void SaveTargetModel(const TargetModel& model, const std::filesystem::path& path, bool overwrite) {
  WriteNew(path, TargetModelText(model), overwrite, "target model");
}

std::string TargetSheetSvg(const TargetModel& model) {
  ValidateTargetModel(model);
  // One cell per target, in the model's order, 4 per row; 1 user unit = 1 mm.
  double max_r_mm = 0.0;
  for (const RingTargetSpec& t : model.targets) max_r_mm = std::max(max_r_mm, t.outer_radius_m * 1e3);
  const double cell = 2 * max_r_mm + 16.0, margin = 15.0;
  const int per_row = 4;
  const int rows = (static_cast<int>(model.targets.size()) + per_row - 1) / per_row;
  const double width = std::max(2 * margin + per_row * cell, 2 * margin + 60.0);
  const double height = 2 * margin + 18.0 + rows * cell + 20.0;
  std::string svg = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.3f}mm\" height=\"{1:.3f}mm\" "
      "viewBox=\"0 0 {0:.3f} {1:.3f}\">\n"
      "<!-- libgrasp ring-barcode targets (thesis Appendix B, eq. 7-10): print at 100 %; 1 unit = 1 mm. -->\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{2:.3f}\" y=\"{3:.3f}\" font-family=\"sans-serif\" font-size=\"5\">{4}: {5} targets, "
      "outer diameter {6:.1f} mm (cut along the dashed squares)</text>\n",
      width, height, margin, margin + 4.0, model.object.empty() ? "targets" : model.object, model.targets.size(),
      2 * max_r_mm);
  for (std::size_t i = 0; i < model.targets.size(); ++i) {
    const RingTargetSpec& t = model.targets[i];
    const double x0 = margin + static_cast<double>(i % per_row) * cell;
    const double y0 = margin + 18.0 + static_cast<double>(i / per_row) * cell;
    const double cx = x0 + cell / 2, cy = y0 + max_r_mm + 3.0;
    const double r_mm = t.outer_radius_m * 1e3, ring_mm = r_mm / t.rings;
    svg += fmt::format(
        "<rect x=\"{:.3f}\" y=\"{:.3f}\" width=\"{:.3f}\" height=\"{:.3f}\" fill=\"none\" stroke=\"#999\" "
        "stroke-width=\"0.2\" stroke-dasharray=\"1,1\"/>\n",
        cx - r_mm - 2.0, cy - r_mm - 2.0, 2 * r_mm + 4.0, 2 * r_mm + 4.0);
    // Outermost ring first: painted rings red, unpainted white, each drawn as a full disc over the ones outside.
    for (int ring = t.rings - 1; ring >= 0; --ring) {
      svg += fmt::format("<circle cx=\"{:.3f}\" cy=\"{:.3f}\" r=\"{:.4f}\" fill=\"{}\"/>\n", cx, cy,
                         ring_mm * (ring + 1), RingIsPainted(t.id, ring) ? "#d8140f" : "white");
    }
    svg += fmt::format(
        "<text x=\"{:.3f}\" y=\"{:.3f}\" font-family=\"sans-serif\" font-size=\"3.5\" text-anchor=\"middle\">"
        "id {} · face {} · ({:.1f}, {:.1f}, {:.1f}) mm</text>\n",
        cx, cy + r_mm + 6.0, t.id, FaceName(t.normal_O), t.centre_O.x() * 1e3, t.centre_O.y() * 1e3,
        t.centre_O.z() * 1e3);
  }
  const double bar_y = height - margin;
  svg += fmt::format(
      "<line x1=\"{0:.3f}\" y1=\"{1:.3f}\" x2=\"{2:.3f}\" y2=\"{1:.3f}\" stroke=\"black\" stroke-width=\"0.5\"/>\n"
      "<text x=\"{0:.3f}\" y=\"{3:.3f}\" font-family=\"sans-serif\" font-size=\"3.5\">50 mm: check the print "
      "scale</text>\n</svg>\n",
      margin, bar_y, margin + 50.0, bar_y - 2.0);
  return svg;
}

void SaveTargetSheetSvg(const TargetModel& model, const std::filesystem::path& path, bool overwrite) {
  WriteNew(path, TargetSheetSvg(model), overwrite, "target sheet");
}

}  // namespace grasp
