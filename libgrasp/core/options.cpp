#include "grasp/core/options.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

std::string FieldNames(const OptionGroup& group) {
  std::string names;
  for (const auto& field : group.fields) names += (names.empty() ? "" : ", ") + field.name;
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
      throw InvalidArgumentError(fmt::format("{} = '{}': expected one of: {}", key, text, names));
    }
  } catch (const YAML::Exception&) {
    const char* expected = std::holds_alternative<double*>(field.value) ? "a number"
                           : std::holds_alternative<int*>(field.value)  ? "an integer"
                                                                        : "true or false";
    throw InvalidArgumentError(fmt::format("{} = '{}': expected {}", key, text, expected));
  }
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
  for (const auto& entry : root) {
    const std::string group_name = entry.first.as<std::string>();
    const OptionGroup* group = nullptr;
    for (const auto& candidate : groups) {
      if (candidate.name == group_name) group = &candidate;
    }
    if (group == nullptr) {
      throw InvalidArgumentError(fmt::format("{}: {}: unknown group; expected one of: {}", source, group_name,
                                             GroupNames(groups)));
    }
    const std::string where = fmt::format("{}: {}.", source, group_name);
    if (entry.second.IsNull()) continue;
    if (!entry.second.IsMap()) {
      throw InvalidArgumentError(fmt::format("{}: {}: expected a mapping of fields", source, group_name));
    }
    for (const auto& item : entry.second) {
      const std::string key = item.first.as<std::string>();
      const OptionField* field = nullptr;
      for (const auto& candidate : group->fields) {
        if (candidate.name == key) field = &candidate;
      }
      if (field == nullptr) {
        throw InvalidArgumentError(
            fmt::format("{}{}: unknown key; expected one of: {}", where, key, FieldNames(*group)));
      }
      ApplyScalar(where, *field, item.second);
      ValidateField(where, *field);
    }
  }
}

void LoadOptionsYamlFile(const std::filesystem::path& path, std::span<const OptionGroup> groups) {
  std::ifstream in(path);
  if (!in) throw FileError(fmt::format("{}: cannot open options file", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  LoadOptionsYamlString(buffer.str(), path.string(), groups);
}

std::string SaveOptionsYamlString(std::span<const OptionGroup> groups) {
  std::string out;
  for (const auto& group : groups) {
    out += group.name + ":\n";
    for (const auto& field : group.fields) {
      out += fmt::format("  # {}{}\n", field.doc, field.unit.empty() ? "" : fmt::format(" [{}]", field.unit));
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
