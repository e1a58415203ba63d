// Named, typed, documented model parameters. Every number of a model is one of these, so a
// user can override it with `--set name=value` or a config file's [params] table, and
// result.json records all of them.
//
//   ParamSet p;
//   p.Add("dt", 0.1, "s", "time step (zero-order hold)");
//   p.Set("dt", "0.05");            // from --set dt=0.05
//   double dt = p.Double("dt");
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace frdp {

using ParamValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

struct Param {
  std::string name;
  ParamValue value;
  std::string unit;  // "" when dimensionless
  std::string doc;
};

class ParamSet {
 public:
  void Add(std::string name, double v, std::string unit, std::string doc);
  void Add(std::string name, int v, std::string unit, std::string doc);
  void Add(std::string name, bool v, std::string unit, std::string doc);
  void Add(std::string name, const char* v, std::string unit, std::string doc);
  void Add(std::string name, std::vector<double> v, std::string unit, std::string doc);

  /// Parses `text` as the parameter's type: double ("0.1", "1e-3"), integer, bool
  /// (true/false/1/0), string, or a comma-separated list of doubles. Throws UserError for
  /// an unknown name (listing the known ones) or a value of the wrong type.
  void Set(const std::string& name, const std::string& text);
  /// Parses a "name=value" assignment as given to --set.
  void SetAssignment(const std::string& assignment);
  /// Applies every key of a TOML table ([params] of a config file), type-checked.
  void SetFromToml(const toml::table& table, const std::string& where);

  /// Applies every key of a JSON object (result.json's model.params), type-checked.
  void SetFromJson(const nlohmann::json& object, const std::string& where);

  bool Has(const std::string& name) const;
  double Double(const std::string& name) const;
  std::int64_t Int(const std::string& name) const;
  bool Bool(const std::string& name) const;
  const std::string& String(const std::string& name) const;
  const std::vector<double>& List(const std::string& name) const;

  const std::vector<Param>& all() const { return params_; }
  nlohmann::json ToJson() const;
  /// "0.1" / "21" / "true" / "0.6,1,1.4" for listings.
  static std::string Format(const ParamValue& v);
  static std::string TypeName(const ParamValue& v);

 private:
  Param& Find(const std::string& name);
  const Param& Find(const std::string& name) const;
  std::vector<Param> params_;
};

}  // namespace frdp
