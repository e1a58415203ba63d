#include "model/grid_spec.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "common/error.h"
#include "model/data_dirs.h"

namespace fs = std::filesystem;

namespace frdp {

std::vector<std::string> GridSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("FRDP_GRID_PATH")) {
    std::string s = env;
    size_t start = 0;
    while (start <= s.size()) {
      const size_t colon = s.find(':', start);
      const std::string d = s.substr(start, colon == std::string::npos ? colon : colon - start);
      if (!d.empty()) dirs.push_back(d);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  dirs.push_back(GridDataDir());
  return dirs;
}

namespace {

toml::table ParseTomlFile(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw UserError(Str(path, ":", e.source().begin.line, ":", e.source().begin.column,
                        ": malformed TOML: ", e.description()));
  }
}

// `nodes = [x0, x1, ...]`: an explicit node list; lo and hi, when given, must be its ends.
void ReadNodeList(const toml::array& list, const std::string& where, Axis* ax) {
  const std::string what = Str(where, ": axis '", ax->name, "' ");
  FRDP_THROW_UNLESS(!ax->periodic, what + "is periodic: node lists are for non-periodic axes");
  for (const auto& v : list) {
    FRDP_THROW_UNLESS(v.is_floating_point() || v.is_integer(),
                      what + "nodes must be an array of numbers");
    ax->nodes.push_back(*v.value<double>());
  }
  FRDP_THROW_UNLESS(ax->nodes.size() >= 2 && ax->nodes.size() <= 100000000,
                    Str(what, "needs 2 to 1e8 nodes, got ", ax->nodes.size()));
  ax->n = static_cast<int>(ax->nodes.size());
  ax->lo = ax->nodes.front();
  ax->hi = ax->nodes.back();
}

// `grade = {at = c, ratio = R}`: n nodes graded geometrically away from c (GradedNodes).
void ReadGrade(const toml::node_view<const toml::node> g, const std::string& where, Axis* ax) {
  const std::string what = Str(where, ": axis '", ax->name, "' grade ");
  const toml::table* t = g.as_table();
  FRDP_THROW_UNLESS(t, what + "must be a table {at = ..., ratio = ...}");
  FRDP_THROW_UNLESS(!ax->periodic, what + "is for non-periodic axes");
  for (const auto& [k, v] : *t)
    FRDP_THROW_UNLESS(k.str() == "at" || k.str() == "ratio",
                      Str(what, "has unknown key '", k.str(), "' (expected at, ratio)"));
  const auto at = (*t)["at"].value<double>();
  const auto ratio = (*t)["ratio"].value<double>();
  FRDP_THROW_UNLESS(at && ratio, what + "needs numbers at and ratio");
  try {
    ax->nodes = GradedNodes(ax->lo, ax->hi, ax->n, *at, *ratio);
  } catch (const UserError& e) {
    throw UserError(what + e.what());
  }
  if (*ratio == 1) ax->nodes.clear();  // the uniform axis itself
}

}  // namespace

std::vector<GridSpecInfo> ListGridSpecs() {
  std::vector<GridSpecInfo> out;
  for (const std::string& dir : GridSearchPath()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      GridSpecInfo info;
      info.name = f.stem().string();
      info.path = f.string();
      try {
        const toml::table t = ParseTomlFile(info.path);
        info.model = t["model"].value_or(std::string("?"));
        info.description = t["description"].value_or(std::string(""));
        std::int64_t n = 1;
        if (const toml::array* axes = t["axis"].as_array())
          for (const auto& a : *axes)
            if (const toml::table* at = a.as_table()) {
              const toml::array* list = (*at)["nodes"].as_array();
              n *= list ? static_cast<std::int64_t>(list->size())
                        : (*at)["n"].value_or(std::int64_t{0});
            }
        info.nodes = n;
      } catch (const UserError& e) {
        info.description = std::string("(unreadable: ") + e.what() + ")";
      }
      out.push_back(info);
    }
  }
  return out;
}

std::string ResolveGridPath(const std::string& name) {
  std::error_code ec;
  if (name.find('/') != std::string::npos || name.ends_with(".toml")) {
    FRDP_THROW_UNLESS(fs::is_regular_file(name, ec), Str("grid file '", name, "' not found"));
    return name;
  }
  for (const std::string& dir : GridSearchPath()) {
    const fs::path p = fs::path(dir) / (name + ".toml");
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  std::string known;
  for (const auto& g : ListGridSpecs()) known += (known.empty() ? "" : ", ") + g.name;
  throw UserError(Str("unknown grid '", name, "' (known: ", known, "; or give a .toml path)"));
}

Grid GridFromToml(const toml::table& t, const Model& model, const std::string& name,
                  const std::string& where) {
  static const std::vector<std::string> allowed = {"model", "description", "interpolation", "axis",
                                                   "name"};
  for (const auto& [k, v] : t) {
    FRDP_THROW_UNLESS(
        std::find(allowed.begin(), allowed.end(), std::string(k.str())) != allowed.end(),
        Str(where, ": unknown key '", k.str(),
            "' (expected model, description, interpolation, axis)"));
  }
  if (auto m = t["model"].value<std::string>()) {
    FRDP_THROW_UNLESS(*m == model.name(),
                      Str(where, ": grid is for model '", *m, "', not '", model.name(), "'"));
  }
  const Interpolation interp =
      ParseEnum<Interpolation>(t["interpolation"].value_or(std::string("multilinear")));
  const toml::array* axes = t["axis"].as_array();
  const auto state = model.state();
  FRDP_THROW_UNLESS(axes && axes->size() == state.size(),
                    Str(where, ": expected ", state.size(), " [[axis]] tables for model '",
                        model.name(), "', got ", axes ? axes->size() : 0));
  std::vector<Axis> out;
  for (size_t d = 0; d < state.size(); ++d) {
    const toml::table* a = (*axes)[d].as_table();
    FRDP_THROW_UNLESS(a, Str(where, ": axis ", d, " is not a table"));
    const std::string aname = (*a)["name"].value_or(std::string(""));
    FRDP_THROW_UNLESS(aname == state[d].name,
                      Str(where, ": axis ", d, " is '", aname, "', model '", model.name(),
                          "' expects '", state[d].name, "' (axes follow the state order)"));
    for (const auto& [k, v] : *a) {
      const std::string key(k.str());
      FRDP_THROW_UNLESS(key == "name" || key == "lo" || key == "hi" || key == "n" ||
                            key == "nodes" || key == "grade",
                        Str(where, ": axis '", aname, "' has unknown key '", key,
                            "' (expected name, lo, hi, n, nodes, grade)"));
    }
    auto num = [&](const char* key, double def) {
      const auto node = (*a)[key];
      if (!node) return def;
      auto v = node.value<double>();
      FRDP_THROW_UNLESS(v && (node.is_floating_point() || node.is_integer()),
                        Str(where, ": axis '", aname, "' ", key, " must be a number"));
      return *v;
    };
    Axis ax;
    ax.name = aname;
    ax.unit = state[d].unit;
    ax.periodic = state[d].periodic;
    ax.lo = num("lo", state[d].lo);
    ax.hi = num("hi", state[d].hi);
    if (const toml::array* list = (*a)["nodes"].as_array()) {
      FRDP_THROW_UNLESS(!(*a)["grade"],
                        Str(where, ": axis '", aname, "' has both nodes and grade"));
      FRDP_THROW_UNLESS(!(*a)["lo"] && !(*a)["hi"],
                        Str(where, ": axis '", aname, "' has nodes: its ends are lo and hi"));
      ReadNodeList(*list, where, &ax);
      FRDP_THROW_UNLESS(!(*a)["n"] || (*a)["n"].value<std::int64_t>() == ax.n,
                        Str(where, ": axis '", aname, "' n disagrees with its ", ax.n, " nodes"));
      out.push_back(ax);
      continue;
    }
    FRDP_THROW_UNLESS(!(*a)["nodes"], Str(where, ": axis '", aname, "' nodes must be an array"));
    const auto nn = (*a)["n"];
    FRDP_THROW_UNLESS(nn.is_integer(), Str(where, ": axis '", aname, "' needs an integer n"));
    const std::int64_t n = *nn.value<std::int64_t>();
    FRDP_THROW_UNLESS(n >= 2 && n <= 100000000,
                      Str(where, ": axis '", aname, "' n = ", n, " is not in [2, 1e8]"));
    ax.n = static_cast<int>(n);
    if (ax.periodic) {
      FRDP_THROW_UNLESS(ax.lo == state[d].lo && ax.hi == state[d].hi,
                        Str(where, ": periodic axis '", aname, "' must keep the period [",
                            state[d].lo, ", ", state[d].hi, ")"));
    }
    if ((*a)["grade"]) ReadGrade((*a)["grade"], where, &ax);
    out.push_back(ax);
  }
  if (interp == Interpolation::kMultilinear)
    FRDP_THROW_UNLESS(out.size() <= 10, Str(where, ": multilinear interpolation in ", out.size(),
                                            " dimensions needs 2^", out.size(),
                                            " corners; use interpolation = \"simplex\""));
  try {
    return Grid(std::move(out), interp, name);
  } catch (const UserError& e) {
    throw UserError(Str(where, ": ", e.what()));
  }
}

Grid LoadGrid(const std::string& name_or_path, const Model& model) {
  const std::string path = ResolveGridPath(name_or_path);
  const toml::table t = ParseTomlFile(path);
  std::string name = fs::path(path).stem().string();
  return GridFromToml(t, model, name, path);
}

}  // namespace frdp
