#include "grasp/core/options.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp {
namespace {

std::string FieldNames(const OptionGroup& group) {
  std::string names;
  for (const auto& field : group.fields) {
    if (!std::holds_alternative<MovedKey>(field.value)) names += (names.empty() ? "" : ", ") + field.name;
  }
  return names;
}

std::string GroupNames(std::span<const OptionGroup> groups) {
  std::string names;
  for (const auto& group : groups) names += (names.empty() ? "" : ", ") + group.name;
  return names;
}

std::string RangeText(const OptionField& field) {
  return fmt::format("[{}, {}]{}{}", field.min, field.max, field.unit.empty() ? "" : " ", field.unit);
}

void ValidateField(const std::string& where, const OptionField& field) {
  double number = 0.0;
  if (const auto* d = std::get_if<double*>(&field.value)) {
    number = **d;
  } else if (const auto* i = std::get_if<int*>(&field.value)) {
    number = static_cast<double>(**i);
  } else {
    return;  // flags and text have no range
  }
  if (std::isnan(number) || number < field.min || number > field.max) {
    throw InvalidArgumentError(fmt::format("{}{} = {}: expected a value in {}", where, field.name, number,
                                           RangeText(field)));
  }
}

// Parses one scalar node into the field; throws naming where.key on a type mismatch.
void ApplyScalar(const std::string& where, const OptionField& field, const YAML::Node& node) {
  const std::string key = where + field.name;
  if (const auto* moved = std::get_if<MovedKey>(&field.value)) {
    throw InvalidArgumentError(
        fmt::format("{}: this key has moved to {}; write it there instead", key, moved->new_place));
  }
  if (!node.IsScalar()) {
    throw InvalidArgumentError(fmt::format("{}: expected a scalar value", key));
  }
  const std::string text = node.Scalar();
  try {
    if (auto* d = std::get_if<double*>(&field.value)) {
      **d = node.as<double>();
    } else if (auto* i = std::get_if<int*>(&field.value)) {
      **i = node.as<int>();
    } else if (auto* b = std::get_if<bool*>(&field.value)) {
      **b = node.as<bool>();
    } else if (auto* s = std::get_if<std::string*>(&field.value)) {
      **s = text;
    } else if (const auto* c = std::get_if<ChoiceRef>(&field.value)) {
      for (std::size_t index = 0; index < c->names.size(); ++index) {
        if (c->names[index] == text) {
          c->set(static_cast<int>(index));
          return;
        }
      }
      std::string names;
      for (const auto& n : c->names) names += (names.empty() ? "" : ", ") + n;
      throw InvalidArgumentError(fmt::format("{} = {}: expected one of: {}", key, QuoteForMessage(text), names));
    }
  } catch (const YAML::Exception&) {
    const char* expected = std::holds_alternative<double*>(field.value) ? "a number"
                           : std::holds_alternative<int*>(field.value)  ? "an integer"
                                                                        : "true or false";
    throw InvalidArgumentError(fmt::format("{} = {}: expected {}", key, QuoteForMessage(text), expected));
  }
}

// A key for an error message: as written when it is short plain text, else quoted and shortened.
std::string KeyForMessage(const std::string& key) {
  const bool plain = key.size() <= 40 && std::all_of(key.begin(), key.end(), [](char c) {
                       return c > 0x20 && c < 0x7f;
                     });
  return plain ? key : QuoteForMessage(key);
}

// A mapping key as text; a key that is not a scalar (`? [a, b]`) is refused.
std::string KeyText(const YAML::Node& key, const std::string& where) {
  if (!key.IsScalar()) throw InvalidArgumentError(fmt::format("{}: expected a plain key, found a {}", where,
                                                              key.IsMap() ? "mapping" : key.IsSequence() ? "sequence" : "null"));
  return key.Scalar();
}

}  // namespace

OptionField NumberField(std::string name, double& value, double min, double max, std::string unit,
                        std::string doc) {
  return OptionField{std::move(name), std::move(unit), std::move(doc), &value, min, max};
}

OptionField IntegerField(std::string name, int& value, int min, int max, std::string doc) {
  return OptionField{std::move(name), "", std::move(doc), &value, static_cast<double>(min),
                     static_cast<double>(max)};
}

OptionField FlagField(std::string name, bool& value, std::string doc) {
  return OptionField{std::move(name), "", std::move(doc), &value};
}

OptionField TextField(std::string name, std::string& value, std::string doc) {
  return OptionField{std::move(name), "", std::move(doc), &value};
}

OptionField MovedField(std::string name, std::string new_place) {
  return OptionField{std::move(name), "", "moved to " + new_place, MovedKey{std::move(new_place)}};
}

void ValidateOptions(std::span<const OptionGroup> groups) {
  for (const auto& group : groups) {
    for (const auto& field : group.fields) ValidateField(group.name + ".", field);
  }
}

void LoadOptionsYamlString(const std::string& text, const std::string& source,
                           std::span<const OptionGroup> groups) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(fmt::format("{}: line {}: YAML syntax error: {}", source, e.mark.line + 1, e.msg));
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap()) {
    throw InvalidArgumentError(fmt::format("{}: expected a mapping of groups ({})", source, GroupNames(groups)));
  }
  std::set<std::string> seen_groups;
  for (const auto& entry : root) {
    const std::string group_name = KeyText(entry.first, source);
    const OptionGroup* group = nullptr;
    for (const auto& candidate : groups) {
      if (candidate.name == group_name) group = &candidate;
    }
    if (group == nullptr) {
      throw InvalidArgumentError(fmt::format("{}: {}: unknown group; expected one of: {}", source,
                                             KeyForMessage(group_name), GroupNames(groups)));
    }
    if (!seen_groups.insert(group_name).second) {
      throw InvalidArgumentError(fmt::format("{}: {}: the group appears twice; write each group once", source, group_name));
    }
    const std::string where = fmt::format("{}: {}.", source, group_name);
    if (entry.second.IsNull()) continue;
    if (!entry.second.IsMap()) {
      throw InvalidArgumentError(fmt::format("{}: {}: expected a mapping of fields", source, group_name));
    }
    std::set<std::string> seen_keys;
    for (const auto& item : entry.second) {
      const std::string key = KeyText(item.first, where);
      const OptionField* field = nullptr;
      for (const auto& candidate : group->fields) {
        if (candidate.name == key) field = &candidate;
      }
      if (field == nullptr) {
        throw InvalidArgumentError(fmt::format("{}{}: unknown key; expected one of: {}", where, KeyForMessage(key),
                                               FieldNames(*group)));
      }
      if (!seen_keys.insert(key).second) {
        throw InvalidArgumentError(fmt::format("{}{}: the key appears twice; which value is meant?", where, key));
      }
      ApplyScalar(where, *field, item.second);
      ValidateField(where, *field);
    }
  }
}

void LoadOptionsYamlFile(const std::filesystem::path& path, std::span<const OptionGroup> groups) {
  FileReadLimits limits;
  limits.max_bytes = kMaxTextFileBytes;
  limits.text = true;
  LoadOptionsYamlString(ReadFileBytes(path, "options", limits), path.string(), groups);
}

std::string SaveOptionsYamlString(std::span<const OptionGroup> groups) {
  std::string out;
  for (const auto& group : groups) {
    out += group.name + ":\n";
    for (const auto& field : group.fields) {
      if (std::holds_alternative<MovedKey>(field.value)) continue;  // lives elsewhere now
      const bool numeric = std::holds_alternative<double*>(field.value) || std::holds_alternative<int*>(field.value);
      out += fmt::format("  # {}{}{}\n", field.doc, field.unit.empty() ? "" : fmt::format(" [{}]", field.unit),
                         numeric ? ", valid " + RangeText(field) : std::string());
      std::string value;
      if (const auto* d = std::get_if<double*>(&field.value)) {
        if (std::isinf(**d)) {
          value = **d > 0 ? ".inf" : "-.inf";  // YAML's spelling, which the loader reads back
        } else {
          value = fmt::format("{}", **d);  // shortest round-trip representation
        }
      } else if (const auto* i = std::get_if<int*>(&field.value)) {
        value = fmt::format("{}", **i);
      } else if (const auto* b = std::get_if<bool*>(&field.value)) {
        value = **b ? "true" : "false";
      } else if (const auto* c = std::get_if<ChoiceRef>(&field.value)) {
        const int index = c->get();
        GRASP_CHECK(index >= 0 && index < static_cast<int>(c->names.size()), "enum value has no name");
        value = c->names[static_cast<std::size_t>(index)];
      } else if (const auto* s = std::get_if<std::string*>(&field.value)) {
        YAML::Emitter emitter;
        emitter << YAML::DoubleQuoted << **s;
        value = emitter.c_str();
      }
      out += fmt::format("  {}: {}\n", field.name, value);
    }
  }
  return out;
}

}  // namespace grasp
