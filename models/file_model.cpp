// A ContinuousModel defined by a TOML model file (see file_model.h and
// models/examples/README.md for the format).
//
// Two stages. ParseModelFile reads the file and checks everything that does not depend on
// parameter values: the keys, the names, every expression (syntax, known symbols, arity,
// one value each), an equation per state, the drift-free axes. FileModel's constructor
// then evaluates what does depend on them (boxes, action grids, dt, γ, shapes), since
// --set may change parameters, and compiles the expressions with the parameters as
// muparser constants (the optimizer folds them).
//
// Semantics of the shorthands (s(x) ≤ 0 ⇔ x in the closed shape):
//   box      s(x) = max_k max(lo_k - x_k, x_k - hi_k)
//   ellipse  s(x) = Σ_k ((x_k - c_k) / r_k)² - 1        (circle: one radius, equal units)
// A constraint `inside_*` has h = s (safe in the closed shape), `outside_*` has h = -s (a
// violation strictly inside: an obstacle is the open shape). A goal entry `inside_*` holds
// iff s ≤ 0, `outside_*` iff s ≥ 0, `where = "expr"` iff the expression is nonzero; the
// goal is the intersection of its entries.
#include "models/file_model.h"

#include <muParser.h>
#include <omp.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"

namespace frdp::models {

// One expression as written in the file.
struct Expr {
  std::string text;
  std::string where;  // "path:line"
  std::string what;   // "[dynamics] dv", for messages
};

// A number, or an expression of parameters only (box bounds, action grids, shapes).
struct Scalar {
  double number = 0;
  bool is_expr = false;
  Expr expr;
};

struct StateDef {
  std::string name, unit, where;
  Scalar lo, hi;
  bool periodic = false;
};

struct InputDef {
  std::string name, unit, where;
  Scalar lo, hi, levels;
  std::vector<Scalar> values;  // non-empty: an explicit list instead of lo/hi/levels
};

enum class CondKind { kExpr, kBox, kEllipse };

// One [[constraint]] or [[goal]] entry.
struct Condition {
  std::string name;   // for legends
  std::string where;  // "path:line" of the entry
  std::string key;    // "h", "where", "inside_box", ...
  CondKind kind = CondKind::kExpr;
  bool inside = true;
  Expr expr;              // kExpr
  std::vector<int> axes;  // kBox, kEllipse: state indices
  std::vector<Scalar> a;  // box: lo; ellipse: center
  std::vector<Scalar> b;  // box: hi; ellipse: radius per axis
};

struct ModelFileDef {
  std::string path, text, name, description, default_grid;
  ParamSet defaults;  // gamma, dt, then [params] in file order
  std::vector<StateDef> states;
  std::vector<InputDef> inputs;
  std::vector<Expr> rhs;  // one per state, in state order
  std::vector<Condition> constraints, goal;
  Expr reward, reward_in_goal;
  std::vector<double> fr_levels;
  std::vector<int> drift_free;  // sorted state indices
  std::unique_ptr<toml::table> grid;
};

namespace {

constexpr int kMaxStates = 16;       // successors.cpp keeps points in std::array<double, 16>
constexpr int kMaxConstraints = 32;  // ContinuousModel::Violates keeps h in std::array<.., 32>
constexpr std::int64_t kMaxActions = 100000;

std::string Join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : sep) + e;
  return s;
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// The symbols an expression may use, by context.
enum class Context { kParams, kState, kStateInput };

struct Symbols {
  std::vector<std::string> states, inputs, params;
};

std::string ContextHint(const Symbols& sym, Context ctx) {
  std::string s = "known: ";
  if (ctx != Context::kParams) s += "states " + Join(sym.states) + "; ";
  if (ctx == Context::kStateInput && !sym.inputs.empty()) s += "inputs " + Join(sym.inputs) + "; ";
  s += "parameters " + Join(sym.params) + "; constant pi";
  return s;
}

std::string Quote(const Expr& e) { return Str(e.where, ": ", e.what, " = \"", e.text, "\""); }

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// Compiles `e` with every symbol of `ctx` as a variable and returns the variables it uses.
// Throws UserError: unknown symbol, wrong number of arguments, syntax, not one value.
std::vector<std::string> CheckExpr(const Expr& e, const Symbols& sym, Context ctx) {
  std::vector<std::string> names = sym.params;
  if (ctx != Context::kParams) names.insert(names.end(), sym.states.begin(), sym.states.end());
  if (ctx == Context::kStateInput) names.insert(names.end(), sym.inputs.begin(), sym.inputs.end());
  std::vector<double> dummy(names.size(), 0.5);
  mu::Parser p;
  for (size_t k = 0; k < names.size(); ++k) p.DefineVar(names[k], &dummy[k]);
  if (!Contains(sym.params, "pi")) p.DefineConst("pi", M_PI);
  int results = 0;
  try {
    p.SetExpr(e.text);
    p.Eval(results);
  } catch (const mu::Parser::exception_type& err) {
    const std::string tok = err.GetToken();
    const std::string col = err.GetPos() >= 0 ? Str(" at column ", err.GetPos() + 1) : "";
    switch (err.GetCode()) {
      case mu::ecUNASSIGNABLE_TOKEN: {
        std::string why = "unknown symbol '" + tok + "'" + col;
        if (ctx == Context::kState && Contains(sym.inputs, tok))
          why +=
              ": '" + tok + "' is an input, and constraints and the goal depend on the state only";
        else if (ctx == Context::kParams &&
                 (Contains(sym.states, tok) || Contains(sym.inputs, tok)))
          why += ": bounds, levels and shapes may use parameters only";
        throw UserError(Str(Quote(e), ": ", why, " (", ContextHint(sym, ctx), ")"));
      }
      case mu::ecTOO_MANY_PARAMS:
      case mu::ecTOO_FEW_PARAMS:
        throw UserError(Str(Quote(e), ": wrong number of arguments for function '", tok, "'", col,
                            " (", err.GetMsg(), ")"));
      case mu::ecUNEXPECTED_EOF:
      case mu::ecEMPTY_EXPRESSION:
        throw UserError(Str(Quote(e), ": incomplete expression (", err.GetMsg(), ")"));
      default:
        throw UserError(Str(Quote(e), ": ", err.GetMsg()));
    }
  }
  FRDP_THROW_UNLESS(results == 1, Str(Quote(e), ": expected one value, got ", results,
                                      " (comma-separated expressions)"));
  p.SetExpr(e.text);  // GetUsedVar re-parses; the bytecode above must not be reused
  std::vector<std::string> used;
  for (const auto& [name, ptr] : p.GetUsedVar()) used.push_back(name);
  return used;
}

// ------------------------------------------------------------------ reading the TOML

class Reader {
 public:
  explicit Reader(ModelFileDef* d) : d_(d) {}

  std::string At(const toml::node& n) const { return Str(d_->path, ":", n.source().begin.line); }
  template <typename N>
  std::string At(const toml::node_view<N>& v) const {
    return v.node() ? At(*v.node()) : d_->path;
  }

  void CheckKeys(const toml::table& t, const std::string& what,
                 const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      FRDP_THROW_UNLESS(Contains(allowed, std::string(k.str())),
                        Str(At(v), ": ", what, " has unknown key '", k.str(), "' (expected ",
                            Join(allowed), ")"));
    }
  }

  std::string String(const toml::table& t, const char* key, const std::string& what,
                     const std::string& def, bool required = false) const {
    const auto n = t[key];
    if (!n) {
      FRDP_THROW_UNLESS(!required, Str(At(t), ": ", what, " needs ", key, " = \"...\""));
      return def;
    }
    FRDP_THROW_UNLESS(n.is_string(), Str(At(n), ": ", what, " ", key, " must be a string"));
    return *n.value<std::string>();
  }

  double Number(const toml::node& n, const std::string& what) const {
    FRDP_THROW_UNLESS(n.is_integer() || n.is_floating_point(),
                      Str(At(n), ": ", what, " must be a number"));
    return *n.value<double>();
  }

  // A number or a string expression (of parameters, or of `ctx`'s symbols).
  Expr ExprOf(const toml::node& n, const std::string& what) const {
    Expr e{"", At(n), what};
    if (n.is_string()) {
      e.text = *n.value<std::string>();
    } else {
      FRDP_THROW_UNLESS(n.is_integer() || n.is_floating_point(),
                        Str(At(n), ": ", what, " must be an expression string or a number"));
      std::ostringstream os;
      os.precision(17);
      os << *n.value<double>();
      e.text = os.str();
    }
    return e;
  }

  Scalar ScalarOf(const toml::node& n, const std::string& what) const {
    Scalar s;
    if (n.is_string()) {
      s.is_expr = true;
      s.expr = ExprOf(n, what);
    } else {
      s.number = Number(n, what + " (a number or an expression of parameters)");
    }
    return s;
  }

  void Params(const toml::table& root) {
    const auto top = [&](const char* key, const char* unit, const char* doc) {
      const auto n = root[key];
      FRDP_THROW_UNLESS(n, Str(d_->path, ": a model file needs ", key, " = <number> (", doc, ")"));
      d_->defaults.Add(key, Number(*n.node(), key), unit, doc);
    };
    top("gamma", "", "discount factor");
    top("dt", "s", "time step (zero-order hold)");
    const auto pn = root["params"];
    if (!pn) return;
    const toml::table* pt = pn.as_table();
    FRDP_THROW_UNLESS(pt, Str(At(pn), ": [params] must be a table"));
    // toml++ keeps keys sorted; list the parameters in the file's order instead.
    std::vector<std::pair<std::string, const toml::node*>> entries;
    for (const auto& [k, v] : *pt) entries.emplace_back(std::string(k.str()), &v);
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      return a.second->source().begin.line < b.second->source().begin.line;
    });
    for (const auto& [name, node] : entries) {
      const std::string what = "parameter '" + name + "'";
      FRDP_THROW_UNLESS(IsIdentifier(name),
                        Str(At(*node), ": ", what, " is not a name (letters, digits, _)"));
      FRDP_THROW_UNLESS(name != "gamma" && name != "dt",
                        Str(At(*node), ": ", name, " is a top-level key, not a [params] entry"));
      const toml::node* value = node;
      std::string unit, doc;
      if (const toml::table* t = node->as_table()) {
        CheckKeys(*t, what, {"value", "unit", "doc"});
        FRDP_THROW_UNLESS((*t)["value"], Str(At(*node), ": ", what, " needs value = <number>"));
        value = (*t)["value"].node();
        unit = String(*t, "unit", what, "");
        doc = String(*t, "doc", what, "");
      }
      if (value->is_integer()) {
        const std::int64_t v = *value->value<std::int64_t>();
        FRDP_THROW_UNLESS(
            v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max(),
            Str(At(*value), ": ", what, " = ", v, " is out of range"));
        d_->defaults.Add(name, static_cast<int>(v), unit, doc);
      } else {
        d_->defaults.Add(name, Number(*value, what), unit, doc);
      }
    }
  }

  void States(const toml::table& root) {
    const toml::array* arr = root["state"].as_array();
    FRDP_THROW_UNLESS(arr && !arr->empty(),
                      Str(d_->path, ": a model file needs [[state]] tables (one per coordinate)"));
    for (const toml::node& n : *arr) {
      const toml::table* t = n.as_table();
      FRDP_THROW_UNLESS(t, Str(At(n), ": each state must be a [[state]] table"));
      StateDef s;
      s.where = At(n);
      s.name = String(*t, "name", "[[state]]", "", true);
      const std::string what = "state '" + s.name + "'";
      CheckKeys(*t, what, {"name", "unit", "lo", "hi", "periodic"});
      s.unit = String(*t, "unit", what, "");
      FRDP_THROW_UNLESS((*t)["lo"] && (*t)["hi"],
                        Str(s.where, ": ", what, " needs its box: lo = ..., hi = ..."));
      s.lo = ScalarOf(*(*t)["lo"].node(), what + " lo");
      s.hi = ScalarOf(*(*t)["hi"].node(), what + " hi");
      if (const auto p = (*t)["periodic"]) {
        FRDP_THROW_UNLESS(p.is_boolean(),
                          Str(At(p), ": ", what, " periodic must be true or false"));
        s.periodic = *p.value<bool>();
      }
      d_->states.push_back(s);
    }
    FRDP_THROW_UNLESS(
        d_->states.size() <= kMaxStates,
        Str(d_->path, ": ", d_->states.size(), " states; frdp supports at most ", kMaxStates));
  }

  void Inputs(const toml::table& root) {
    const toml::array* arr = root["action"].as_array();
    FRDP_THROW_UNLESS(arr && !arr->empty(),
                      Str(d_->path, ": a model file needs [[action]] tables (one per input)"));
    for (const toml::node& n : *arr) {
      const toml::table* t = n.as_table();
      FRDP_THROW_UNLESS(t, Str(At(n), ": each input must be an [[action]] table"));
      InputDef in;
      in.where = At(n);
      in.name = String(*t, "name", "[[action]]", "", true);
      const std::string what = "input '" + in.name + "'";
      CheckKeys(*t, what, {"name", "unit", "lo", "hi", "levels", "values"});
      in.unit = String(*t, "unit", what, "");
      const bool grid = (*t)["lo"] || (*t)["hi"] || (*t)["levels"];
      if (const auto v = (*t)["values"]) {
        FRDP_THROW_UNLESS(
            !grid, Str(At(v), ": ", what, " has both values and lo/hi/levels; give one of them"));
        const toml::array* va = v.as_array();
        FRDP_THROW_UNLESS(va && !va->empty(),
                          Str(At(v), ": ", what, " values must be a non-empty list"));
        for (const toml::node& e : *va) in.values.push_back(ScalarOf(e, what + " value"));
      } else {
        FRDP_THROW_UNLESS((*t)["lo"] && (*t)["hi"] && (*t)["levels"],
                          Str(in.where, ": ", what,
                              " needs lo, hi and levels (evenly spaced), or values = [...]"));
        in.lo = ScalarOf(*(*t)["lo"].node(), what + " lo");
        in.hi = ScalarOf(*(*t)["hi"].node(), what + " hi");
        in.levels = ScalarOf(*(*t)["levels"].node(), what + " levels");
      }
      d_->inputs.push_back(in);
    }
  }

  int StateIndex(const std::string& name, const toml::node& at, const std::string& what) const {
    for (size_t k = 0; k < d_->states.size(); ++k)
      if (d_->states[k].name == name) return static_cast<int>(k);
    std::vector<std::string> names;
    for (const auto& s : d_->states) names.push_back(s.name);
    throw UserError(Str(At(at), ": ", what, " names '", name,
                        "', which is not a state (states: ", Join(names), ")"));
  }

  void Dynamics(const toml::table& root) {
    const auto dn = root["dynamics"];
    const toml::table* dt = dn.as_table();
    FRDP_THROW_UNLESS(dt, Str(d_->path,
                              ": a model file needs a [dynamics] table: one equation "
                              "per state, e.g. ",
                              d_->states[0].name, " = \"...\""));
    d_->rhs.resize(d_->states.size());
    std::vector<bool> seen(d_->states.size(), false);
    for (const auto& [k, v] : *dt) {
      const int i = StateIndex(std::string(k.str()), v, "[dynamics]");
      d_->rhs[i] = ExprOf(v, "[dynamics] " + std::string(k.str()));
      seen[i] = true;
    }
    for (size_t i = 0; i < seen.size(); ++i)
      FRDP_THROW_UNLESS(seen[i], Str(d_->states[i].where, ": state '", d_->states[i].name,
                                     "' has no equation in [dynamics] (add ", d_->states[i].name,
                                     " = \"...\", its time derivative)"));
  }

  // The shapes' tables: inside_box = { x = [lo, hi], ... }; inside_circle = { center =
  // { x = .., y = .. }, radius = r }; inside_ellipse = { center = {...}, radii = {...} }.
  void Shape(const toml::node& n, const std::string& key, Condition* c) const {
    const std::string what = c->key;
    const toml::table* t = n.as_table();
    FRDP_THROW_UNLESS(t && !t->empty(), Str(At(n), ": ", what, " must be a non-empty table"));
    c->inside = key.starts_with("inside_");
    const std::string shape = key.substr(key.find('_') + 1);
    if (shape == "box") {
      c->kind = CondKind::kBox;
      for (const auto& [k, v] : *t) {
        c->axes.push_back(StateIndex(std::string(k.str()), v, what));
        const toml::array* lh = v.as_array();
        FRDP_THROW_UNLESS(lh && lh->size() == 2,
                          Str(At(v), ": ", what, " ", k.str(), " must be [lo, hi], got ",
                              lh ? Str(lh->size(), " values") : std::string("no list")));
        c->a.push_back(ScalarOf(*lh->get(0), what + " " + std::string(k.str()) + " lo"));
        c->b.push_back(ScalarOf(*lh->get(1), what + " " + std::string(k.str()) + " hi"));
      }
      return;
    }
    c->kind = CondKind::kEllipse;
    const bool circle = shape == "circle";
    CheckKeys(*t, what,
              circle ? std::vector<std::string>{"center", "radius"}
                     : std::vector<std::string>{"center", "radii"});
    const toml::table* center = (*t)["center"].as_table();
    FRDP_THROW_UNLESS(center && !center->empty(),
                      Str(At(n), ": ", what, " needs center = { <state> = <number>, ... }"));
    for (const auto& [k, v] : *center) {
      c->axes.push_back(StateIndex(std::string(k.str()), v, what));
      c->a.push_back(ScalarOf(v, what + " center " + std::string(k.str())));
    }
    if (circle) {
      const auto r = (*t)["radius"];
      FRDP_THROW_UNLESS(r, Str(At(n), ": ", what, " needs radius = <number>"));
      for (size_t k = 0; k < c->axes.size(); ++k)
        c->b.push_back(ScalarOf(*r.node(), what + " radius"));
      // A circle measures distance across its axes, so they must share a unit.
      const StateDef& s0 = d_->states[c->axes[0]];
      for (int ax : c->axes)
        FRDP_THROW_UNLESS(d_->states[ax].unit == s0.unit,
                          Str(At(n), ": inconsistent units: ", what, " spans ", s0.name, " [",
                              s0.unit, "] and ", d_->states[ax].name, " [", d_->states[ax].unit,
                              "]; use an ellipse with one radius per axis"));
    } else {
      const toml::table* radii = (*t)["radii"].as_table();
      FRDP_THROW_UNLESS(radii,
                        Str(At(n), ": ", what, " needs radii = { <state> = <number>, ... }"));
      for (size_t k = 0; k < c->axes.size(); ++k) {
        const std::string& name = d_->states[c->axes[k]].name;
        const auto r = (*radii)[name];
        FRDP_THROW_UNLESS(r, Str(At(n), ": ", what, " radii has no entry for '", name, "'"));
        c->b.push_back(ScalarOf(*r.node(), what + " radius " + name));
      }
      FRDP_THROW_UNLESS(radii->size() == c->axes.size(),
                        Str(At(n), ": ", what, " radii and center name different states"));
    }
  }

  // The default legend of an entry: "h <= 0" for an expression, the line as written for
  // a shape ("outside_box = { x = [2, 2.6], y = [0, 6] }").
  std::string DefaultName(const Condition& c, const toml::table& t) const {
    if (c.kind == CondKind::kExpr)
      return c.key.ends_with(" h") ? c.expr.text + " <= 0" : c.expr.text;
    const std::string key = c.key.substr(c.key.find(' ') + 1);
    const auto line = t[key].node()->source().begin.line;
    size_t pos = 0;
    for (unsigned l = 1; l < line && pos != std::string::npos; ++l) {
      pos = d_->text.find('\n', pos);
      if (pos != std::string::npos) ++pos;
    }
    if (pos == std::string::npos) return key;
    std::string s = d_->text.substr(pos, d_->text.find('\n', pos) - pos);
    if (const size_t hash = s.find('#'); hash != std::string::npos) s.resize(hash);
    const size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r");
    s = b == std::string::npos ? key : s.substr(b, e - b + 1);
    return s.starts_with(key) ? s : key;
  }

  std::vector<Condition> Conditions(const toml::table& root, const char* table,
                                    const char* expr_key) const {
    std::vector<Condition> out;
    const auto node = root[table];
    if (!node) return out;
    std::vector<const toml::node*> entries;
    if (const toml::array* a = node.as_array()) {
      for (const toml::node& e : *a) entries.push_back(&e);
    } else {
      entries.push_back(node.node());
    }
    const std::vector<std::string> shapes = {"inside_box",     "outside_box",    "inside_circle",
                                             "outside_circle", "inside_ellipse", "outside_ellipse"};
    std::vector<std::string> allowed = shapes;
    allowed.insert(allowed.begin(), {"name", expr_key});
    for (const toml::node* e : entries) {
      const toml::table* t = e->as_table();
      FRDP_THROW_UNLESS(t, Str(At(*e), ": each [[", table, "]] entry must be a table"));
      CheckKeys(*t, Str("[[", table, "]]"), allowed);
      Condition c;
      c.where = At(*e);
      int given = 0;
      for (const auto& [k, v] : *t) {
        const std::string key(k.str());
        if (key == "name") continue;
        ++given;
        c.key = Str("[[", table, "]] ", key);
        if (key == expr_key) {
          c.kind = CondKind::kExpr;
          c.expr = ExprOf(v, c.key);
        } else {
          Shape(v, key, &c);
        }
      }
      FRDP_THROW_UNLESS(given == 1, Str(c.where, ": each [[", table, "]] needs exactly one of ",
                                        expr_key, ", ", Join(shapes), "; got ", given));
      c.name = String(*t, "name", c.key, DefaultName(c, *t));
      out.push_back(std::move(c));
    }
    return out;
  }

 private:
  ModelFileDef* d_;
};

Symbols SymbolsOf(const ModelFileDef& d) {
  Symbols s;
  for (const auto& st : d.states) s.states.push_back(st.name);
  for (const auto& in : d.inputs) s.inputs.push_back(in.name);
  for (const Param& p : d.defaults.all()) s.params.push_back(p.name);
  return s;
}

void CheckNames(const ModelFileDef& d) {
  std::map<std::string, std::string> seen;  // name → what
  const auto add = [&](const std::string& name, const std::string& what, const std::string& where) {
    FRDP_THROW_UNLESS(IsIdentifier(name),
                      Str(where, ": ", what, " '", name, "' is not a name (letters, digits, _)"));
    FRDP_THROW_UNLESS(name != "pi" || what == "parameter",
                      Str(where, ": ", what, " '", name, "' hides the constant pi"));
    const auto it = seen.find(name);
    FRDP_THROW_UNLESS(it == seen.end(), Str(where, ": '", name, "' is both a ",
                                            it == seen.end() ? "" : it->second, " and a ", what));
    seen[name] = what;
  };
  for (const Param& p : d.defaults.all()) add(p.name, "parameter", d.path);
  for (const auto& s : d.states) add(s.name, "state", s.where);
  for (const auto& in : d.inputs) add(in.name, "input", in.where);
}

// Every expression of the file, compiled once against the symbols its context allows.
void CheckExpressions(ModelFileDef& d, const toml::table& root) {
  const Symbols sym = SymbolsOf(d);
  const auto scalar = [&](const Scalar& s) {
    if (s.is_expr) CheckExpr(s.expr, sym, Context::kParams);
  };
  for (const auto& s : d.states) {
    scalar(s.lo);
    scalar(s.hi);
  }
  for (const auto& in : d.inputs) {
    scalar(in.lo);
    scalar(in.hi);
    scalar(in.levels);
    for (const auto& v : in.values) scalar(v);
  }
  std::vector<std::vector<std::string>> used(d.rhs.size());
  for (size_t i = 0; i < d.rhs.size(); ++i)
    used[i] = CheckExpr(d.rhs[i], sym, Context::kStateInput);
  for (auto* conds : {&d.constraints, &d.goal})
    for (const Condition& c : *conds) {
      if (c.kind == CondKind::kExpr) CheckExpr(c.expr, sym, Context::kState);
      for (const auto& s : c.a) scalar(s);
      for (const auto& s : c.b) scalar(s);
    }
  CheckExpr(d.reward, sym, Context::kStateInput);
  CheckExpr(d.reward_in_goal, sym, Context::kStateInput);

  // Drift-free axes: the states no equation uses (the flow then commutes with translations
  // along them). A declaration is checked against the equations.
  const auto uses = [&](const std::string& state) -> int {
    for (size_t i = 0; i < used.size(); ++i)
      if (Contains(used[i], state)) return static_cast<int>(i);
    return -1;
  };
  if (const auto df = root["drift_free"]) {
    Reader r(&d);
    const toml::array* a = df.as_array();
    FRDP_THROW_UNLESS(a, Str(r.At(df), ": drift_free must be a list of state names"));
    std::set<int> axes;
    for (const toml::node& e : *a) {
      FRDP_THROW_UNLESS(e.is_string(), Str(r.At(e), ": drift_free must be a list of state names"));
      const std::string name = *e.value<std::string>();
      const int k = r.StateIndex(name, e, "drift_free");
      const int eq = uses(name);
      FRDP_THROW_UNLESS(eq < 0, Str(r.At(e), ": drift_free declares '", name, "', but ",
                                    Quote(d.rhs[eq]), " uses it"));
      axes.insert(k);
    }
    d.drift_free.assign(axes.begin(), axes.end());
  } else {
    for (size_t k = 0; k < d.states.size(); ++k)
      if (uses(d.states[k].name) < 0) d.drift_free.push_back(static_cast<int>(k));
  }
}

// ------------------------------------------------------------------ the model

// Copies n doubles; the few of a state or an action inline (a memmove call would cost more
// than the copy, and these run several times per (node, action) pair).
[[gnu::always_inline]] inline void CopyShort(const double* from, int n, double* to) {
  switch (n) {
    case 4:
      to[3] = from[3];
      [[fallthrough]];
    case 3:
      to[2] = from[2];
      [[fallthrough]];
    case 2:
      to[1] = from[1];
      [[fallthrough]];
    case 1:
      to[0] = from[0];
      [[fallthrough]];
    case 0:
      return;
    default:
      std::copy(from, from + n, to);
  }
}

// x[0..n) and y[0..n) have the same bits (the memo's key: a pure function of the same
// bits gives the same value; == would confuse -0 with 0).
[[gnu::always_inline]] inline bool EqualShort(const double* x, int n, const double* y) {
  const auto same = [&](int k) {
    return std::bit_cast<std::uint64_t>(x[k]) == std::bit_cast<std::uint64_t>(y[k]);
  };
  switch (n) {
    case 1:
      return same(0);
    case 2:
      return same(0) && same(1);
    case 3:
      return same(0) && same(1) && same(2);
    default:
      for (int k = 0; k < n; ++k)
        if (!same(k)) return false;
      return true;
  }
}

// Parameters as muparser constants.
using Constants = std::vector<std::pair<std::string, double>>;

Constants ConstantsOf(const ParamSet& p) {
  Constants c;
  for (const Param& q : p.all()) {
    if (const double* v = std::get_if<double>(&q.value)) c.emplace_back(q.name, *v);
    if (const std::int64_t* v = std::get_if<std::int64_t>(&q.value))
      c.emplace_back(q.name, static_cast<double>(*v));
  }
  return c;
}

void Define(mu::Parser& p, const Constants& constants) {
  bool has_pi = false;
  for (const auto& [name, v] : constants) {
    p.DefineConst(name, v);
    has_pi |= name == "pi";
  }
  if (!has_pi) p.DefineConst("pi", M_PI);
}

std::atomic<std::uint64_t> g_next_model_id{1};

class FileModel final : public ContinuousModel {
 public:
  FileModel(std::shared_ptr<const ModelFile> file, const ParamSet& params)
      : ContinuousModel(file->name(), params),
        file_(std::move(file)),
        id_(g_next_model_id++),
        constants_(ConstantsOf(params)) {
    const ModelFileDef& d = file_->def();
    n_ = static_cast<int>(d.states.size());
    m_ = static_cast<int>(d.inputs.size());
    FRDP_THROW_UNLESS(dt() > 0 && std::isfinite(dt()),
                      Str(d.path, ": dt must be > 0 (seconds), got ", dt()));
    FRDP_THROW_UNLESS(gamma() > 0 && gamma() < 1,
                      Str(d.path, ": gamma must be in (0, 1), got ", gamma()));
    for (const StateDef& s : d.states) {
      StateAxis a{s.name, s.unit, Value(s.lo), Value(s.hi), s.periodic};
      FRDP_THROW_UNLESS(a.lo < a.hi, Str(s.where, ": state '", s.name, "' has an empty box: lo = ",
                                         a.lo, " is not below hi = ", a.hi));
      state_.push_back(a);
    }
    // The action set: the product of the inputs' grids, the first input slowest.
    std::vector<std::vector<double>> levels;
    std::int64_t total = 1;
    for (const InputDef& in : d.inputs) {
      input_names_.push_back(in.name);
      std::vector<double> v;
      if (!in.values.empty()) {
        for (const Scalar& s : in.values) v.push_back(Value(s));
      } else {
        const double lo = Value(in.lo), hi = Value(in.hi), nl = Value(in.levels);
        FRDP_THROW_UNLESS(
            lo <= hi, Str(in.where, ": input '", in.name, "' has lo = ", lo, " above hi = ", hi));
        FRDP_THROW_UNLESS(
            nl == std::floor(nl) && nl >= 2 && nl <= kMaxActions,
            Str(in.levels.is_expr ? in.levels.expr.where : in.where, ": input '", in.name,
                "' levels must be an integer in [2, ", kMaxActions, "], got ", nl));
        const int L = static_cast<int>(nl);
        // u_a = (lo (L-1-a) + hi a) / (L-1), the bounds exactly at both ends.
        for (int a = 0; a < L; ++a)
          v.push_back(a == 0 ? lo : a == L - 1 ? hi : (lo * (L - 1 - a) + hi * a) / (L - 1));
      }
      total *= static_cast<std::int64_t>(v.size());
      FRDP_THROW_UNLESS(total <= kMaxActions,
                        Str(in.where, ": more than ", kMaxActions, " actions"));
      levels.push_back(std::move(v));
    }
    actions_.assign(1, {});
    for (const auto& v : levels) {
      std::vector<std::vector<double>> next;
      for (const auto& a : actions_)
        for (double x : v) {
          next.push_back(a);
          next.back().push_back(x);
        }
      actions_ = std::move(next);
    }
    // Constraints and the goal: expressions go to one muparser program each, shapes are
    // evaluated here.
    FRDP_THROW_UNLESS(
        static_cast<int>(d.constraints.size()) <= kMaxConstraints,
        Str(d.path, ": ", d.constraints.size(), " constraints; at most ", kMaxConstraints));
    // h and g expressions form one program, evaluated once per point: the successor
    // builder asks Violates(x') and then InGoal(x') of the same successor.
    std::vector<Expr> state_exprs;
    constraints_ = Prepare(d.constraints, false, &state_exprs);
    goal_ = Prepare(d.goal, true, &state_exprs);
    state_program_ = Program(state_exprs);
    num_state_results_ = static_cast<int>(state_exprs.size());
    rhs_program_ = Program(d.rhs);
    reward_program_ = d.reward.text;
    reward_goal_program_ = d.reward_in_goal.text;
  }

  std::string description() const override {
    const std::string& desc = file_->def().description;
    return desc.empty() ? "model file " + file_->path() : desc;
  }
  std::vector<StateAxis> state() const override { return state_; }
  std::vector<std::string> action_names() const override { return input_names_; }
  std::vector<double> default_levels() const override { return file_->def().fr_levels; }
  std::string default_grid() const override { return file_->def().default_grid; }
  std::vector<int> drift_free_axes() const override { return file_->def().drift_free; }
  int num_constraints() const override { return static_cast<int>(constraints_.size()); }
  std::vector<std::string> constraint_names() const override {
    std::vector<std::string> names;
    for (const Condition& c : file_->def().constraints) names.push_back(c.name);
    return names;
  }

  void Rhs(const double* x, const double* u, double* xdot) const override {
    Evaluator& ev = Local();
    Load(ev, x, u);
    int k = 0;
    const double* r = ev.rhs.Eval(k);
    CopyShort(r, n_, xdot);
  }

  void Constraints(const double* x, double* h) const override {
    const double* r = num_state_results_ ? StateValues(Local(), x) : nullptr;
    for (size_t i = 0; i < constraints_.size(); ++i) {
      const Native& c = constraints_[i];
      h[i] = c.slot >= 0 ? r[c.slot] : (c.inside ? Shape(c, x) : -Shape(c, x));
    }
  }

  bool InGoal(const double* x) const override {
    if (goal_.empty()) return false;
    for (const Native& c : goal_)
      if (c.slot < 0 && !(c.inside ? Shape(c, x) <= 0 : Shape(c, x) >= 0)) return false;
    if (!goal_has_expr_) return true;
    const double* r = StateValues(Local(), x);
    for (const Native& c : goal_)
      if (c.slot >= 0 && !(r[c.slot] != 0 && !std::isnan(r[c.slot]))) return false;
    return true;
  }

  double Reward(const double* x, const double* u) const override {
    const bool goal = InGoal(x);
    Evaluator& ev = Local();
    Load(ev, x, u);
    return goal ? ev.reward_goal.Eval() : ev.reward.Eval();
  }

  const ModelFile& file() const { return *file_; }
  void CheckAtNodes(const Grid& grid) const;

 private:
  // A constraint or goal entry ready to evaluate: an expression's slot in its program's
  // results, or a shape's axes and numbers.
  struct Native {
    int slot = -1;
    bool inside = true;
    bool box = true;
    std::vector<int> axes;
    std::vector<double> a, b;  // box lo/hi, or ellipse center/radius
  };

  // s(x) ≤ 0 ⇔ x in the closed shape (see the file comment).
  static double Shape(const Native& c, const double* x) {
    double s = c.box ? -std::numeric_limits<double>::infinity() : -1.0;
    for (size_t k = 0; k < c.axes.size(); ++k) {
      const double v = x[c.axes[k]];
      if (c.box) {
        s = std::max(s, std::max(c.a[k] - v, v - c.b[k]));
      } else {
        const double z = (v - c.a[k]) / c.b[k];
        s += z * z;
      }
    }
    return s;
  }

  static std::string Program(const std::vector<Expr>& exprs) {
    std::string p;
    for (const Expr& e : exprs) p += (p.empty() ? "(" : ",(") + e.text + ")";
    return p;
  }

  // Shapes with their numbers; expressions appended to `exprs`, their slot in its results.
  std::vector<Native> Prepare(const std::vector<Condition>& conds, bool goal,
                              std::vector<Expr>* exprs) {
    std::vector<Native> out;
    for (const Condition& c : conds) {
      Native n;
      n.inside = c.inside;
      if (c.kind == CondKind::kExpr) {
        n.slot = static_cast<int>(exprs->size());
        exprs->push_back(c.expr);
        if (goal) goal_has_expr_ = true;
      } else {
        n.box = c.kind == CondKind::kBox;
        n.axes = c.axes;
        for (size_t k = 0; k < c.axes.size(); ++k) {
          const StateAxis& s = state_[c.axes[k]];
          const double a = Value(c.a[k]), b = Value(c.b[k]);
          if (n.box) {
            FRDP_THROW_UNLESS(a <= b, Str(c.where, ": inconsistent box: ", c.key, " ", s.name,
                                          " = [", a, ", ", b, "] has lo above hi"));
            // A goal box that misses the state box can never be reached.
            FRDP_THROW_UNLESS(
                !goal || !c.inside || (a <= s.hi && b >= s.lo),
                Str(c.where, ": inconsistent box: ", c.key, " ", s.name, " = [", a, ", ", b,
                    "] lies outside the state box [", s.lo, ", ", s.hi, "]"));
          } else {
            FRDP_THROW_UNLESS(b > 0, Str(c.where, ": ", c.key, " radius along ", s.name,
                                         " must be > 0, got ", b));
          }
          n.a.push_back(a);
          n.b.push_back(b);
        }
      }
      out.push_back(n);
    }
    return out;
  }

  // The value of a number or a parameter expression under this model's parameters.
  double Value(const Scalar& s) const {
    if (!s.is_expr) return s.number;
    mu::Parser p;
    Define(p, constants_);
    p.SetExpr(s.expr.text);
    const double v = p.Eval();
    FRDP_THROW_UNLESS(std::isfinite(v),
                      Str(Quote(s.expr), " evaluates to ", v, " with the parameters given"));
    return v;
  }

  // One thread's compiled programs; variables are bound to `vars` = [x, u].
  struct Evaluator {
    explicit Evaluator(const FileModel& m) : vars(m.n_ + m.m_, 0.0) {
      const ModelFileDef& d = m.file_->def();
      const auto setup = [&](mu::Parser& p, const std::string& program) {
        for (int k = 0; k < m.n_; ++k) p.DefineVar(d.states[k].name, &vars[k]);
        for (int k = 0; k < m.m_; ++k) p.DefineVar(d.inputs[k].name, &vars[m.n_ + k]);
        Define(p, m.constants_);
        p.SetExpr(program);
        int results = 0;
        p.Eval(results);  // compiles to bytecode
      };
      setup(rhs, m.rhs_program_);
      if (m.num_state_results_) setup(state, m.state_program_);
      for (Memo& s : memo) s.r.resize(m.num_state_results_);
      setup(reward, m.reward_program_);
      setup(reward_goal, m.reward_goal_program_);
    }
    Evaluator(const Evaluator&) = delete;
    Evaluator& operator=(const Evaluator&) = delete;
    std::vector<double> vars;
    mu::Parser rhs, state, reward, reward_goal;
    // The last two points the state program ran at, and its results there: the successor
    // builder alternates r(x, u_a) (which asks g(x)) with h(x'_a) and g(x'_a).
    struct Memo {
      std::array<double, kMaxStates> x{};
      std::vector<double> r;
      bool valid = false;
    };
    std::array<Memo, 2> memo;
    int recent = 0;  // the slot used last
  };

  // The h and g expressions' values at x, from the memo if x is one of the last two points.
  const double* StateValues(Evaluator& ev, const double* x) const {
    for (int s = 0; s < 2; ++s) {
      Evaluator::Memo& m = ev.memo[s];
      if (m.valid && EqualShort(x, n_, m.x.data())) {
        ev.recent = s;
        return m.r.data();
      }
    }
    ev.recent = 1 - ev.recent;
    Evaluator::Memo& m = ev.memo[ev.recent];
    Load(ev, x, nullptr);
    int k = 0;
    const double* r = ev.state.Eval(k);
    CopyShort(r, num_state_results_, m.r.data());
    CopyShort(x, n_, m.x.data());
    m.valid = true;
    return m.r.data();
  }

  void Load(Evaluator& ev, const double* x, const double* u) const {
    CopyShort(x, n_, ev.vars.data());
    if (u) CopyShort(u, m_, ev.vars.data() + n_);
  }

  // This thread's evaluator for this model, built on first use. Keyed by a model id, not
  // the address, so a new model at a freed address never sees an old model's programs.
  Evaluator& Local() const {
    // The fast path is a trivially constructible thread_local (no TLS guard); the owning
    // list is touched only when a thread switches models.
    struct Last {
      std::uint64_t id;
      Evaluator* ev;
    };
    thread_local Last last{0, nullptr};
    if (last.id == id_) return *last.ev;
    thread_local std::vector<std::pair<std::uint64_t, std::unique_ptr<Evaluator>>> all;
    Evaluator* e = nullptr;
    for (auto& [id, ev] : all)
      if (id == id_) e = ev.get();
    if (!e) {
      // Bounded: evicting a live model's evaluator only costs a rebuild on its next use.
      if (all.size() >= 8) all.erase(all.begin());
      all.emplace_back(id_, std::make_unique<Evaluator>(*this));
      e = all.back().second.get();
    }
    last = {id_, e};
    return *e;
  }

  std::shared_ptr<const ModelFile> file_;
  std::uint64_t id_;
  Constants constants_;
  int n_ = 0, m_ = 0;
  std::vector<StateAxis> state_;
  std::vector<std::string> input_names_;
  std::vector<Native> constraints_, goal_;
  std::string rhs_program_, state_program_, reward_program_, reward_goal_program_;
  int num_state_results_ = 0;
  bool goal_has_expr_ = false;
};

// The value of one expression at (x, u), for diagnosing a non-finite value.
double EvalOne(const Expr& e, const ModelFileDef& d, const Constants& c, const double* x,
               const double* u) {
  std::vector<double> vars(d.states.size() + d.inputs.size(), 0.0);
  std::copy(x, x + d.states.size(), vars.begin());
  if (u) std::copy(u, u + d.inputs.size(), vars.begin() + d.states.size());
  mu::Parser p;
  for (size_t k = 0; k < d.states.size(); ++k) p.DefineVar(d.states[k].name, &vars[k]);
  for (size_t k = 0; k < d.inputs.size(); ++k)
    p.DefineVar(d.inputs[k].name, &vars[d.states.size() + k]);
  Define(p, c);
  p.SetExpr(e.text);
  return p.Eval();
}

void FileModel::CheckAtNodes(const Grid& grid) const {
  const ModelFileDef& d = file_->def();
  const std::int64_t N = grid.size();
  const int A = num_actions();
  std::vector<bool> drift_free(n_, false);
  for (int k : d.drift_free) drift_free[k] = true;
  std::int64_t bad = N;  // first node with a non-finite value
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::int64_t i = 0; i < N; ++i) {
    std::array<double, kMaxStates> x, f;
    std::array<double, kMaxConstraints> h;
    std::array<int, kMaxStates> multi;
    grid.Point(i, x.data());
    grid.Multi(i, multi.data());
    bool ok = true;
    Constraints(x.data(), h.data());
    for (int c = 0; c < num_constraints(); ++c) ok &= std::isfinite(h[c]);
    if (num_state_results_) {
      const double* r = StateValues(Local(), x.data());
      for (int j = 0; j < num_state_results_; ++j) ok &= std::isfinite(r[j]);
    }
    bool sub = true;  // f is integrated on the nodes whose drift-free coordinates are first
    for (int k = 0; k < n_; ++k) sub &= !drift_free[k] || multi[k] == 0;
    for (int a = 0; a < A && ok; ++a) {
      if (sub) {
        Rhs(x.data(), actions_[a].data(), f.data());
        for (int k = 0; k < n_; ++k) ok &= std::isfinite(f[k]);
      }
      ok &= std::isfinite(Reward(x.data(), actions_[a].data()));
    }
    if (!ok) bad = std::min(bad, i);
  }
  if (bad == N) return;

  // Name the expression, the node and the action.
  std::array<double, kMaxStates> x;
  grid.Point(bad, x.data());
  std::string node;
  for (int k = 0; k < n_; ++k) node += Str(k ? ", " : "", state_[k].name, " = ", Short(x[k], 10));
  const auto fail = [&](const Expr& e, double v, const double* u) {
    std::string action;
    if (u)
      for (int k = 0; k < m_; ++k)
        action += Str(k ? ", " : "", input_names_[k], " = ", Short(u[k], 10));
    throw UserError(Str(Quote(e), " is ", std::isnan(v) ? "NaN" : Str(v), " at the grid node (",
                        node, ")", u ? " with action (" + action + ")" : std::string(),
                        ": expressions must be finite on the whole grid '", grid.name(), "'"));
  };
  for (const auto* conds : {&d.constraints, &d.goal})
    for (const Condition& c : *conds)
      if (c.kind == CondKind::kExpr) {
        const double v = EvalOne(c.expr, d, constants_, x.data(), nullptr);
        if (!std::isfinite(v)) fail(c.expr, v, nullptr);
      }
  const bool goal = InGoal(x.data());
  for (const auto& u : actions_) {
    for (const Expr& e : d.rhs) {
      const double v = EvalOne(e, d, constants_, x.data(), u.data());
      if (!std::isfinite(v)) fail(e, v, u.data());
    }
    const Expr& r = goal ? d.reward_in_goal : d.reward;
    const double v = EvalOne(r, d, constants_, x.data(), u.data());
    if (!std::isfinite(v)) fail(r, v, u.data());
  }
  FRDP_ASSERT(false);  // the parallel pass saw a non-finite value at this node
}

}  // namespace

// ------------------------------------------------------------------ public API

ModelFile::ModelFile(std::unique_ptr<ModelFileDef> def) : def_(std::move(def)) {}
ModelFile::~ModelFile() = default;
const std::string& ModelFile::path() const { return def_->path; }
const std::string& ModelFile::text() const { return def_->text; }
const std::string& ModelFile::name() const { return def_->name; }
const toml::table* ModelFile::grid() const { return def_->grid.get(); }

ModelEntry ModelFile::entry() const {
  std::shared_ptr<const ModelFile> self = shared_from_this();
  return {def_->name, def_->description.empty() ? "model file " + def_->path : def_->description,
          [self]() { return self->def().defaults; },
          [self](const ParamSet& p) -> std::unique_ptr<Model> {
            return std::make_unique<FileModel>(self, p);
          }};
}

bool IsModelFile(const toml::table& t) { return t.contains("state"); }

std::shared_ptr<const ModelFile> ReadModelFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  FRDP_THROW_UNLESS(in.good(), Str("model file '", path, "' not found"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseModelFile(ss.str(), path);
}

std::shared_ptr<const ModelFile> ParseModelFile(const std::string& text, const std::string& path) {
  auto d = std::make_unique<ModelFileDef>();
  d->path = path;
  d->text = text;
  toml::table root;
  try {
    root = toml::parse(d->text, d->path);
  } catch (const toml::parse_error& e) {
    throw UserError(Str(path, ":", e.source().begin.line, ":", e.source().begin.column,
                        ": malformed TOML: ", e.description()));
  }
  Reader r(d.get());
  FRDP_THROW_UNLESS(!root.contains("model"), Str(r.At(root["model"]),
                                                 ": a model file has [[state]] tables and no "
                                                 "model = \"...\" key (that is a config file's)"));
  r.CheckKeys(
      root, "the model file",
      {"name", "description", "dt", "gamma", "params", "state", "action", "dynamics", "drift_free",
       "constraint", "goal", "reward", "reward_in_goal", "fr_levels", "default_grid", "grid"});
  std::string stem = path.substr(path.find_last_of('/') + 1);
  if (stem.ends_with(".toml")) stem.resize(stem.size() - 5);
  d->name = r.String(root, "name", "the model file", stem);
  FRDP_THROW_UNLESS(
      !d->name.empty() && std::all_of(d->name.begin(), d->name.end(),
                                      [](char c) {
                                        return std::isalnum(static_cast<unsigned char>(c)) ||
                                               c == '-' || c == '_';
                                      }),
      Str(r.At(root["name"]), ": model name '", d->name, "' must be letters, digits, '-' and '_'"));
  d->description = r.String(root, "description", "the model file", "");
  d->default_grid = r.String(root, "default_grid", "the model file", "");
  r.Params(root);
  r.States(root);
  r.Inputs(root);
  CheckNames(*d);
  r.Dynamics(root);
  d->constraints = r.Conditions(root, "constraint", "h");
  d->goal = r.Conditions(root, "goal", "where");
  d->reward = root["reward"] ? r.ExprOf(*root["reward"].node(), "reward")
                             : Expr{"0", path, "reward (default)"};
  d->reward_in_goal = root["reward_in_goal"]
                          ? r.ExprOf(*root["reward_in_goal"].node(), "reward_in_goal")
                          : Expr{"1", path, "reward_in_goal (default)"};
  if (const auto lv = root["fr_levels"]) {
    const toml::array* a = lv.as_array();
    FRDP_THROW_UNLESS(a, Str(r.At(lv), ": fr_levels must be a list of numbers in (0, 1)"));
    for (const toml::node& e : *a) {
      const double v = r.Number(e, "fr_levels entry");
      FRDP_THROW_UNLESS(v > 0 && v < 1, Str(r.At(e), ": fr_levels entry ", v, " is not in (0, 1)"));
      d->fr_levels.push_back(v);
    }
  }
  if (const auto g = root["grid"]) {
    const toml::table* gt = g.as_table();
    FRDP_THROW_UNLESS(gt, Str(r.At(g), ": [grid] must be a table (the format of grids/*.toml)"));
    d->grid = std::make_unique<toml::table>(*gt);
  }
  CheckExpressions(*d, root);
  return std::make_shared<const ModelFile>(std::move(d));
}

const ModelFile* FileOf(const Model& model) {
  const auto* f = dynamic_cast<const FileModel*>(&model);
  return f ? &f->file() : nullptr;
}

void CheckFileModelAtNodes(const Model& model, const Grid& grid) {
  if (const auto* f = dynamic_cast<const FileModel*>(&model)) f->CheckAtNodes(grid);
}

}  // namespace frdp::models
