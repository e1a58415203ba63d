#include "model/params.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include "common/error.h"

namespace frdp {
namespace {

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ParseInt(const std::string& s, std::int64_t* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

}  // namespace

void ParamSet::Add(std::string name, double v, std::string unit, std::string doc) {
  params_.push_back({std::move(name), v, std::move(unit), std::move(doc)});
}
void ParamSet::Add(std::string name, int v, std::string unit, std::string doc) {
  params_.push_back({std::move(name), static_cast<std::int64_t>(v), std::move(unit),
                     std::move(doc)});
}
void ParamSet::Add(std::string name, bool v, std::string unit, std::string doc) {
  params_.push_back({std::move(name), v, std::move(unit), std::move(doc)});
}
void ParamSet::Add(std::string name, const char* v, std::string unit, std::string doc) {
  params_.push_back({std::move(name), std::string(v), std::move(unit), std::move(doc)});
}
void ParamSet::Add(std::string name, std::vector<double> v, std::string unit, std::string doc) {
  params_.push_back({std::move(name), std::move(v), std::move(unit), std::move(doc)});
}

bool ParamSet::Has(const std::string& name) const {
  for (const Param& p : params_)
    if (p.name == name) return true;
  return false;
}

Param& ParamSet::Find(const std::string& name) {
  return const_cast<Param&>(static_cast<const ParamSet*>(this)->Find(name));
}

const Param& ParamSet::Find(const std::string& name) const {
  for (const Param& p : params_)
    if (p.name == name) return p;
  std::string known;
  for (const Param& p : params_) known += (known.empty() ? "" : ", ") + p.name;
  throw UserError(Str("unknown parameter '", name, "' (known: ", known, ")"));
}

std::string ParamSet::TypeName(const ParamValue& v) {
  switch (v.index()) {
    case 0: return "number";
    case 1: return "integer";
    case 2: return "bool";
    case 3: return "string";
    default: return "list of numbers";
  }
}

std::string ParamSet::Format(const ParamValue& v) {
  std::ostringstream os;
  os.precision(15);
  if (auto* d = std::get_if<double>(&v)) os << *d;
  if (auto* i = std::get_if<std::int64_t>(&v)) os << *i;
  if (auto* b = std::get_if<bool>(&v)) os << (*b ? "true" : "false");
  if (auto* s = std::get_if<std::string>(&v)) os << *s;
  if (auto* l = std::get_if<std::vector<double>>(&v)) {
    for (size_t k = 0; k < l->size(); ++k) os << (k ? "," : "") << (*l)[k];
  }
  return os.str();
}

void ParamSet::Set(const std::string& name, const std::string& text) {
  Param& p = Find(name);
  const auto bad = [&]() {
    return UserError(Str("parameter '", name, "' expects a ", TypeName(p.value), ", got '", text,
                         "'"));
  };
  switch (p.value.index()) {
    case 0: {
      double v;
      if (!ParseDouble(text, &v)) throw bad();
      p.value = v;
      break;
    }
    case 1: {
      std::int64_t v;
      if (!ParseInt(text, &v)) throw bad();
      p.value = v;
      break;
    }
    case 2:
      if (text == "true" || text == "1") {
        p.value = true;
      } else if (text == "false" || text == "0") {
        p.value = false;
      } else {
        throw bad();
      }
      break;
    case 3:
      p.value = text;
      break;
    default: {
      std::vector<double> list;
      std::stringstream ss(text);
      std::string item;
      while (std::getline(ss, item, ',')) {
        double v;
        if (!ParseDouble(item, &v)) throw bad();
        list.push_back(v);
      }
      if (list.empty()) throw bad();
      p.value = list;
    }
  }
}

void ParamSet::SetAssignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  FRDP_THROW_UNLESS(eq != std::string::npos && eq > 0,
                    Str("--set expects name=value, got '", assignment, "'"));
  Set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void ParamSet::SetFromToml(const toml::table& table, const std::string& where) {
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    Param& p = Find(name);
    const auto bad = [&]() {
      return UserError(Str(where, ": parameter '", name, "' expects a ", TypeName(p.value)));
    };
    switch (p.value.index()) {
      case 0:
        if (auto v = node.value<double>(); v && (node.is_floating_point() || node.is_integer())) {
          p.value = *v;
        } else {
          throw bad();
        }
        break;
      case 1:
        if (!node.is_integer()) throw bad();
        p.value = *node.value<std::int64_t>();
        break;
      case 2:
        if (!node.is_boolean()) throw bad();
        p.value = *node.value<bool>();
        break;
      case 3:
        if (!node.is_string()) throw bad();
        p.value = *node.value<std::string>();
        break;
      default: {
        const toml::array* arr = node.as_array();
        if (!arr || arr->empty()) throw bad();
        std::vector<double> list;
        for (const auto& e : *arr) {
          if (!(e.is_floating_point() || e.is_integer())) throw bad();
          list.push_back(*e.value<double>());
        }
        p.value = list;
      }
    }
  }
}

void ParamSet::SetFromJson(const nlohmann::json& object, const std::string& where) {
  FRDP_THROW_UNLESS(object.is_object(), Str(where, ": parameters must be an object"));
  for (const auto& item : object.items()) {
    const std::string name = item.key();  // a named variable: lambdas may not capture bindings
    const nlohmann::json& v = item.value();
    Param& p = Find(name);
    const auto bad = [&]() {
      return UserError(Str(where, ": parameter '", name, "' expects a ", TypeName(p.value)));
    };
    switch (p.value.index()) {
      case 0:
        if (!v.is_number()) throw bad();
        p.value = v.get<double>();
        break;
      case 1:
        if (!v.is_number_integer()) throw bad();
        p.value = v.get<std::int64_t>();
        break;
      case 2:
        if (!v.is_boolean()) throw bad();
        p.value = v.get<bool>();
        break;
      case 3:
        if (!v.is_string()) throw bad();
        p.value = v.get<std::string>();
        break;
      default:
        if (!v.is_array()) throw bad();
        p.value = v.get<std::vector<double>>();
    }
  }
}

double ParamSet::Double(const std::string& name) const { return std::get<double>(Find(name).value); }
std::int64_t ParamSet::Int(const std::string& name) const {
  return std::get<std::int64_t>(Find(name).value);
}
bool ParamSet::Bool(const std::string& name) const { return std::get<bool>(Find(name).value); }
const std::string& ParamSet::String(const std::string& name) const {
  return std::get<std::string>(Find(name).value);
}
const std::vector<double>& ParamSet::List(const std::string& name) const {
  return std::get<std::vector<double>>(Find(name).value);
}

nlohmann::json ParamSet::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const Param& p : params_) {
    std::visit([&](const auto& v) { j[p.name] = v; }, p.value);
  }
  return j;
}

}  // namespace frdp
