#pragma once
// Options structs and their YAML form.
//
// Every options struct of libgrasp is an aggregate with in-class defaults that
// reproduce the thesis. Next to it, a `Describe…Options(Options&)` function
// lists its fields as OptionFields: YAML key, unit, doc string, a pointer to
// the member and its valid range. That one table drives validation, YAML
// loading (unknown keys and out-of-range values rejected by name) and saving,
// so no field can be forgotten by one of them.
//
// File layout: a YAML mapping of group name to a mapping of field to value,
//
//   planner:
//     min_facet_area_m2: 250.0e-6
//   gripper:
//     max_opening_m: 0.070
//   hull:
//     off_plane_allowance_m: 0.002
//
// Groups and fields that the file leaves out keep their current values. A key
// that has moved to another group stays listed as a MovedField, so that a file
// still using it fails with a message naming the new place.
// (tests/planner/contract_test.cpp loads this example verbatim.)
#include <filesystem>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace grasp {

/// An enumeration seen through its names: YAML holds one of `names`, the
/// member holds the matching enumerator (get/set convert by index).
struct ChoiceRef {
  std::vector<std::string> names;
  std::function<int()> get;
  std::function<void(int)> set;
};

/// A key that no longer lives here: loading it throws, naming `new_place`
/// ("planner.min_point_height_m"). Not validated, not saved.
struct MovedKey {
  std::string new_place;
};

struct OptionField {
  std::string name;  ///< YAML key, snake_case with a unit suffix (_m, _rad, _n, …)
  std::string unit;  ///< SI unit for the docs ("m", "rad", "N", "" for counts/flags)
  std::string doc;   ///< one line: what it is and where the thesis sets it
  std::variant<double*, int*, bool*, std::string*, ChoiceRef, MovedKey> value;
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive, numbers only
  double max = std::numeric_limits<double>::infinity();   ///< inclusive, numbers only
};

struct OptionGroup {
  std::string name;  ///< top-level YAML key, e.g. "planner"
  std::vector<OptionField> fields;
};

/// Builders for OptionField entries of a Describe…Options function.
OptionField NumberField(std::string name, double& value, double min, double max, std::string unit,
                        std::string doc);
OptionField IntegerField(std::string name, int& value, int min, int max, std::string doc);
OptionField FlagField(std::string name, bool& value, std::string doc);
OptionField TextField(std::string name, std::string& value, std::string doc);
/// A key that moved to `new_place` ("group.key"); see MovedKey.
OptionField MovedField(std::string name, std::string new_place);

/// An enum field: `names[i]` is the YAML name of the enumerator with value i.
template <typename Enum>
OptionField ChoiceField(std::string name, Enum& value, std::vector<std::string> names, std::string doc) {
  ChoiceRef ref{std::move(names), [&value] { return static_cast<int>(value); },
                [&value](int index) { value = static_cast<Enum>(index); }};
  return OptionField{std::move(name), "", std::move(doc), std::move(ref)};
}

/// Throws InvalidArgumentError "group.field = value: expected a value in [min, max] unit"
/// for the first field that is NaN or out of range.
void ValidateOptions(std::span<const OptionGroup> groups);

/// Applies the YAML text to the groups' fields, then validates. `source` names
/// the text in error messages (usually the file path). Throws FileError for
/// YAML syntax errors and InvalidArgumentError for unknown groups or keys,
/// values of the wrong type, and out-of-range values, naming "source: group.key".
void LoadOptionsYamlString(const std::string& text, const std::string& source,
                           std::span<const OptionGroup> groups);

/// Reads the file and calls LoadOptionsYamlString. Throws FileError if it cannot be read.
void LoadOptionsYamlFile(const std::filesystem::path& path, std::span<const OptionGroup> groups);

/// The groups as YAML, each field preceded by a comment with its doc and unit.
/// Loading the result reproduces the values exactly.
std::string SaveOptionsYamlString(std::span<const OptionGroup> groups);

}  // namespace grasp
