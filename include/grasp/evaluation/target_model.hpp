#pragma once
// The stored model of an object's targets (thesis §7.7, Figure 7-16): where
// each ring-barcode target sits on the object and its id, so that targets
// found in an image can be matched to points on the object; and the
// printable sheet of Appendix B, so a user can put the same targets on a real
// object.
//
// File (docs/formats.md, "Target model"): plain text, one target per line as
// Figure 7-16 prints it — x y z id — in metres in the object frame, optionally
// followed by the face's outward normal nx ny nz; `#` starts a comment; the
// first non-comment line is `grasp-target-model 1`; optional lines
// `object NAME`, `outer_radius_m R`, `rings N` and `centre_m x y z` (§7.7's
// object-frame origin, the object's centre) come before the targets.
//
//   grasp::TargetModel model = grasp::LoadTargetModel("block_targets.txt");
//   grasp::SaveTargetSheetSvg(model, "sheet.svg");  // Appendix B, true scale
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/core/ring_targets.hpp"

namespace grasp {

struct TargetModel {
  /// For messages and the sheet's title. []
  std::string object;
  /// The targets, each with its id unique in the model. Frame O. [m]
  std::vector<RingTargetSpec> targets;
  /// §7.7: the origin of the object frame used for pose offsets, the object's centre, in frame O. [m]
  Eigen::Vector3d centre_O = Eigen::Vector3d::Zero();

  /// The target with this id, or nullptr.
  [[nodiscard]] const RingTargetSpec* Find(int id) const;
};

/// The repeatability block's model: ThesisBlockTargets(), centre ThesisBlockCentre().
TargetModel ThesisBlockTargetModel();
/// The target model of a named object: "block" (the only thesis object with targets, §7.3). Throws
/// InvalidArgumentError for another name, listing the known ones.
TargetModel TargetModelForObject(const std::string& name);

/// Throws InvalidArgumentError naming `what`, the target and field unless every target is valid (finite centre,
/// unit normal within 1e-6, 0 < radius < 1 m, IsValidRingTargetId) and ids are unique, and centre_O is finite.
void ValidateTargetModel(const TargetModel& model, const std::string& what = "target model");

/// Reads a model file (the format above); an unnamed model takes the file's stem as its name. Throws FileError
/// (unreadable) or InvalidArgumentError naming the file, line and what was expected.
TargetModel LoadTargetModel(const std::filesystem::path& path);
/// The model of a file's text; `source` names it in messages ("source:line: …"). Throws InvalidArgumentError.
TargetModel TargetModelFromText(const std::string& text, const std::string& source);
/// The file text of a model (round-trips through LoadTargetModel to 1e-9 m).
std::string TargetModelText(const TargetModel& model);
/// Writes TargetModelText; refuses to replace an existing file unless `overwrite` (FileError).
void SaveTargetModel(const TargetModel& model, const std::filesystem::path& path, bool overwrite = false);

/// The printable sheet (Appendix B): every target at true size (1 SVG user unit = 1 mm, width and height in mm so
/// a printer at 100 % keeps the scale), labelled with its id and face, and a 50 mm scale bar to check the print.
std::string TargetSheetSvg(const TargetModel& model);
/// Writes TargetSheetSvg; refuses to replace an existing file unless `overwrite` (FileError).
void SaveTargetSheetSvg(const TargetModel& model, const std::filesystem::path& path, bool overwrite = false);

}  // namespace grasp
