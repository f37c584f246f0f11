#pragma once
// BackendParams: the parameters of one device backend, as the workcell YAML
// gives them (workcell.hpp), in a small key → value map of our own so that no
// public header needs yaml-cpp.
//
// A value is a scalar or a flat list of scalars, kept as text and converted
// when a backend asks for it. Each getter takes the default that applies when
// the key is absent and, for numbers, the valid range; a present value of the
// wrong type or out of range throws InvalidArgumentError naming
// "<source>.<key> = <value>" and what was expected. Every key a backend asks
// for is remembered, so after the backend is built the registry rejects keys
// nobody asked for (a typo such as `max_sped_mps`) by name, listing the known
// ones — no backend has to keep its own list of keys.
//
//   double v = params.Number("max_speed_mps", 0.5, 0.0, 10.0);   // [m/s]
//   Eigen::Vector3d lo = params.Vector3("workspace_min_m", {-0.8, -0.8, 0.0});
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace grasp {

class BackendParams {
 public:
  /// source: where the values come from, for messages, e.g. "cell.yaml: workcell.arm.params".
  explicit BackendParams(std::string source = "params") : source_(std::move(source)) {}

  void SetScalar(const std::string& key, std::string value);
  void SetList(const std::string& key, std::vector<std::string> values);

  bool Has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& Source() const { return source_; }

  /// A number in [min, max] (finite unless the bounds are infinite).
  double Number(const std::string& key, double default_value,
                double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity()) const;
  /// An integer in [min, max].
  int Integer(const std::string& key, int default_value, int min, int max) const;
  /// true or false.
  bool Flag(const std::string& key, bool default_value) const;
  /// Any scalar, as text.
  std::string Text(const std::string& key, const std::string& default_value) const;
  /// A path; a relative one is taken relative to base_dir (the YAML file's folder).
  std::filesystem::path Path(const std::string& key, const std::filesystem::path& default_value,
                             const std::filesystem::path& base_dir) const;
  /// A list of exactly 3 finite numbers.
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& default_value) const;

  /// Throws InvalidArgumentError "<source>.<key>: unknown parameter for backend '<backend>'
  /// (known: a, b, c)" for the first key no getter has asked for.
  void RejectUnknown(const std::string& backend) const;

 private:
  struct Value {
    bool is_list = false;
    std::vector<std::string> items;
  };
  const Value* Find(const std::string& key) const;
  const std::string& Scalar(const std::string& key, const Value& value, const char* expected) const;
  std::string Shown(const Value& value) const;

  std::string source_;
  std::map<std::string, Value> values_;
  mutable std::set<std::string> asked_;
};

}  // namespace grasp
