#include "grasp/hardware/backend_params.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

bool ParseDouble(const std::string& text, double* value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;  // YAML allows +1.5; from_chars does not
  const auto [ptr, ec] = std::from_chars(begin, end, *value);
  if (ec == std::errc() && ptr == end) return true;
  // YAML's spellings of the specials.
  if (text == ".inf" || text == "+.inf" || text == ".Inf" || text == "+.Inf") {
    *value = std::numeric_limits<double>::infinity();
    return true;
  }
  if (text == "-.inf" || text == "-.Inf") {
    *value = -std::numeric_limits<double>::infinity();
    return true;
  }
  return false;
}

std::string RangeText(double min, double max) {
  if (std::isinf(min) && std::isinf(max)) return "a finite number";
  if (std::isinf(max)) return fmt::format("a number >= {}", min);
  if (std::isinf(min)) return fmt::format("a number <= {}", max);
  return fmt::format("a number in [{}, {}]", min, max);
}

}  // namespace

void BackendParams::SetScalar(const std::string& key, std::string value) {
  values_[key] = Value{false, {std::move(value)}};
}

void BackendParams::SetList(const std::string& key, std::vector<std::string> values) {
  values_[key] = Value{true, std::move(values)};
}

const BackendParams::Value* BackendParams::Find(const std::string& key) const {
  asked_.insert(key);
  const auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

std::string BackendParams::Shown(const Value& value) const {
  if (!value.is_list) return value.items.front();
  return fmt::format("[{}]", fmt::join(value.items, ", "));
}

const std::string& BackendParams::Scalar(const std::string& key, const Value& value, const char* expected) const {
  if (value.is_list) {
    throw InvalidArgumentError(fmt::format("{}.{} = {}: expected {}, not a list", source_, key, Shown(value), expected));
  }
  return value.items.front();
}

double BackendParams::Number(const std::string& key, double default_value, double min, double max) const {
  const Value* value = Find(key);
  if (value == nullptr) return default_value;
  const std::string& text = Scalar(key, *value, RangeText(min, max).c_str());
  double number = 0.0;
  // NaN fails both comparisons; an infinity passes only an infinite bound.
  if (!ParseDouble(text, &number) || !(number >= min && number <= max)) {
    throw InvalidArgumentError(fmt::format("{}.{} = {}: expected {}", source_, key, text, RangeText(min, max)));
  }
  return number;
}

int BackendParams::Integer(const std::string& key, int default_value, int min, int max) const {
  const Value* value = Find(key);
  if (value == nullptr) return default_value;
  const std::string expected = fmt::format("an integer in [{}, {}]", min, max);
  const std::string& text = Scalar(key, *value, expected.c_str());
  int number = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
  if (ec != std::errc() || ptr != text.data() + text.size() || number < min || number > max) {
    throw InvalidArgumentError(fmt::format("{}.{} = {}: expected {}", source_, key, text, expected));
  }
  return number;
}

bool BackendParams::Flag(const std::string& key, bool default_value) const {
  const Value* value = Find(key);
  if (value == nullptr) return default_value;
  const std::string& text = Scalar(key, *value, "true or false");
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  throw InvalidArgumentError(fmt::format("{}.{} = {}: expected true or false", source_, key, text));
}

std::string BackendParams::Text(const std::string& key, const std::string& default_value) const {
  const Value* value = Find(key);
  if (value == nullptr) return default_value;
  return Scalar(key, *value, "a text value");
}

std::filesystem::path BackendParams::Path(const std::string& key, const std::filesystem::path& default_value,
                                          const std::filesystem::path& base_dir) const {
  const Value* value = Find(key);
  if (value == nullptr) return default_value;
  const std::string& text = Scalar(key, *value, "a path");
  if (text.empty()) throw InvalidArgumentError(fmt::format("{}.{} is empty: expected a path", source_, key));
  const std::filesystem::path path(text);
  return path.is_absolute() || base_dir.empty() ? path : base_dir / path;
}

Eigen::Vector3d BackendParams::Vector3(const std::string& key, const Eigen::Vector3d& default_value) const {
  const Value* value = Find(key);
  if (value == nullptr) return default_value;
  constexpr const char* kExpected = "a list of 3 finite numbers";
  if (!value->is_list || value->items.size() != 3) {
    throw InvalidArgumentError(fmt::format("{}.{} = {}: expected {}", source_, key, Shown(*value), kExpected));
  }
  Eigen::Vector3d vector;
  for (int i = 0; i < 3; ++i) {
    double number = 0.0;
    if (!ParseDouble(value->items[static_cast<std::size_t>(i)], &number) || !std::isfinite(number)) {
      throw InvalidArgumentError(fmt::format("{}.{} = {}: expected {}", source_, key, Shown(*value), kExpected));
    }
    vector[i] = number;
  }
  return vector;
}

void BackendParams::RejectUnknown(const std::string& backend) const {
  for (const auto& [key, value] : values_) {
    if (asked_.count(key) == 0) {
      throw InvalidArgumentError(fmt::format("{}.{}: unknown parameter for backend '{}' (known: {})", source_, key,
                                             backend, asked_.empty() ? "none" : fmt::format("{}", fmt::join(asked_, ", "))));
    }
  }
}

}  // namespace grasp
