// The expression checker of model files: every expression compiles with muparser against
// the symbols its context allows, with messages that name the file, the line and the
// offending token.
#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "models/file_model/model_file_def.h"

namespace frdp::models::file_model {
namespace {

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

Symbols SymbolsOf(const ModelFileDef& d) {
  Symbols s;
  for (const auto& st : d.states) s.states.push_back(st.name);
  for (const auto& in : d.inputs) s.inputs.push_back(in.name);
  for (const Param& p : d.defaults.all()) s.params.push_back(p.name);
  return s;
}

}  // namespace

void CheckNames(const ModelFileDef& d) {
  std::map<std::string, std::string> seen;  // name → what
  const auto add = [&](const std::string& name, const std::string& what, const std::string& where) {
    FRDP_THROW_UNLESS(IsIdentifier(name), Str(where, ": ", what, " '", name,
                                              "' is not a name (letters, digits, _; at most ",
                                              kMaxNameLength, " characters)"));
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
  for (const auto& df : d.definitions) add(df.name, "definition", df.expr.where);
}

std::string ExpandDefinitions(const std::string& text, const std::vector<Definition>& defs) {
  std::string out;
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {  // a number, 1.5e-3
      size_t j = i;
      while (j < text.size() &&
             (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.'))
        ++j;
      if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
        size_t k = j + 1;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
        if (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) {
          j = k;
          while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
        }
      }
      out.append(text, i, j - i);
      i = j;
      continue;
    }
    if (!word(c)) {
      out += c;
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && word(text[j])) ++j;
    const std::string name = text.substr(i, j - i);
    size_t k = j;
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    const auto it = std::find_if(defs.begin(), defs.end(),
                                 [&](const Definition& df) { return df.name == name; });
    if (it != defs.end() && (k == text.size() || text[k] != '('))
      out += "(" + it->expr.text + ")";
    else
      out += name;
    i = j;
  }
  return out;
}

void ExpandDefinitions(ModelFileDef& d) {
  if (d.definitions.empty()) return;
  const auto expand = [&](Expr& e) { e.text = ExpandDefinitions(e.text, d.definitions); };
  const auto scalar = [&](Scalar& s) {
    if (s.is_expr) expand(s.expr);
  };
  for (auto& s : d.states) {
    scalar(s.lo);
    scalar(s.hi);
  }
  for (auto& in : d.inputs) {
    scalar(in.lo);
    scalar(in.hi);
    scalar(in.levels);
    for (auto& v : in.values) scalar(v);
  }
  for (Expr& e : d.rhs) expand(e);
  for (auto* conds : {&d.constraints, &d.goal})
    for (Condition& c : *conds) {
      if (c.kind == CondKind::kExpr) expand(c.expr);
      for (auto& s : c.a) scalar(s);
      for (auto& s : c.b) scalar(s);
    }
  expand(d.reward);
  expand(d.reward_in_goal);
}

std::vector<std::vector<std::string>> CheckExpressions(const ModelFileDef& d) {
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
  // Definitions first, so that an error in one is reported at its own line.
  for (const Definition& df : d.definitions) CheckExpr(df.expr, sym, Context::kStateInput);
  std::vector<std::vector<std::string>> used(d.rhs.size());
  for (size_t i = 0; i < d.rhs.size(); ++i)
    used[i] = CheckExpr(d.rhs[i], sym, Context::kStateInput);
  for (auto* conds : {&d.constraints, &d.goal})
    for (const Condition& c : *conds) {
      if (c.kind == CondKind::kExpr) CheckExpr(c.expr, sym, Context::kState);
      for (const auto& s : c.a) scalar(s);
      for (const auto& s : c.b) scalar(s);
    }
  return used;
}

}  // namespace frdp::models::file_model
