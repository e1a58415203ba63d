#include "check/check.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "common/error.h"
#include "io/csv.h"
#include "io/npy.h"
#include "model/grid_spec.h"
#include "model/model.h"
#include "plots/contour.h"

namespace frdp::check {
namespace fs = std::filesystem;

namespace {

std::string ShapeString(const std::vector<std::int64_t>& s) {
  std::string out = "(";
  for (size_t d = 0; d < s.size(); ++d) out += (d ? ", " : "") + std::to_string(s[d]);
  return out + (s.size() == 1 ? ",)" : ")");
}

std::vector<std::int64_t> NodeShape(const Grid& g) {
  std::vector<std::int64_t> s;
  for (const Axis& a : g.axes()) s.push_back(a.n);
  return s;
}

std::string MultiString(const Grid& g, std::int64_t index) {
  std::vector<int> m(g.dim());
  g.Multi(index, m.data());
  std::string out = "[";
  for (int d = 0; d < g.dim(); ++d) out += (d ? ", " : "") + std::to_string(m[d]);
  return out + "]";
}

std::string PointString(const Grid& g, const double* x) {
  std::string out = "(";
  for (int d = 0; d < g.dim(); ++d) out += Str(d ? ", " : "", g.axis(d).name, "=", Short(x[d]));
  return out + ")";
}

// Every value finite, else a UserError naming the file and the first bad entry.
void RequireFinite(const std::string& path, const Grid& g, const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i)
    FRDP_THROW_UNLESS(std::isfinite(v[i]),
                      Str(path, ": value ", v[i], " at index ", MultiString(g, i),
                          " is not finite (NaN or infinite values cannot be classified)"));
}

nlohmann::json GridJson(const Grid& g) {
  nlohmann::json axes = nlohmann::json::array();
  for (const Axis& a : g.axes())
    axes.push_back({{"name", a.name},
                    {"unit", a.unit},
                    {"lo", a.lo},
                    {"hi", a.hi},
                    {"n", a.n},
                    {"periodic", a.periodic}});
  return {{"axes", axes}, {"interpolation", ToString(g.interpolation())}};
}

}  // namespace

std::string Truth::Describe() const {
  return set == TruthSet::kFr ? Str("{F > ", Short(zero_tol), "}")
                              : Str("{F >= ", Short(-zero_tol), "}");
}

std::string LearnedRule::Describe() const {
  return convention == Convention::kFr ? Str("{value > ", Short(level), "}")
                                       : Str("{value <= ", Short(level), "}");
}

// ---------------------------------------------------------------------------------------------
// Loading learned values.

LearnedField LearnedOnTruthGrid(std::vector<double> values, const std::vector<std::int64_t>& shape,
                                const Truth& truth, const std::string& source) {
  const auto want = NodeShape(truth.grid);
  const bool flat_table = truth.tabular && shape.size() == 1 &&
                          static_cast<std::int64_t>(values.size()) == truth.grid.size();
  FRDP_THROW_UNLESS(
      shape == want || flat_table,
      Str(source, ": shape ", ShapeString(shape), " (", shape.size(),
          " dimensions) does not match the truth grid's nodes ", ShapeString(want), " (",
          want.size(), " dimensions",
          truth.tabular ? Str(", or a flat table of ", truth.grid.size(), " states") : "",
          "); a learned array on its own grid needs --learned-grid"));
  RequireFinite(source, truth.grid, values);
  LearnedField f;
  f.values = std::move(values);
  f.info = {{"source", source}, {"kind", "array on the truth grid"}, {"shape", shape}};
  return f;
}

LearnedField LoadLearnedOnTruthGrid(const std::string& path, const Truth& truth) {
  NpyArray a = ReadNpy(path);
  LearnedField f = LearnedOnTruthGrid(std::move(a.data), a.shape, truth, path);
  f.info = {
      {"file", path}, {"kind", "npy on the truth grid"}, {"dtype", a.descr}, {"shape", a.shape}};
  return f;
}

Grid LoadLearnedGrid(const std::string& path, const Model& model, const Grid& truth_grid) {
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".json") {
    // A grid TOML or a named grid, validated against the truth's model like --grid.
    return LoadGrid(path, model);
  }
  std::ifstream in(path);
  FRDP_THROW_UNLESS(in.good(), Str(path, ": cannot open the learned grid file"));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str(path, ": malformed JSON: ", e.what()));
  }
  try {
    const nlohmann::json& axes = j.contains("grid") ? j.at("grid").at("axes") : j.at("axes");
    FRDP_THROW_UNLESS(axes.is_array() && static_cast<int>(axes.size()) == truth_grid.dim(),
                      Str(path, ": expected ", truth_grid.dim(), " axes (",
                          "the truth's dimension), got ", axes.is_array() ? axes.size() : 0));
    std::vector<Axis> out;
    for (int d = 0; d < truth_grid.dim(); ++d) {
      const Axis& t = truth_grid.axis(d);
      const auto& a = axes[d];
      const std::string name = a.at("name").get<std::string>();
      FRDP_THROW_UNLESS(name == t.name,
                        Str(path, ": axis ", d, " is '", name, "', the truth's axis ", d, " is '",
                            t.name, "' (axes follow the truth's order)"));
      Axis ax = t;  // unit and periodicity from the truth
      ax.lo = a.at("lo").get<double>();
      ax.hi = a.at("hi").get<double>();
      ax.n = a.at("n").get<int>();
      ax.nodes = a.value("nodes", std::vector<double>{});  // empty: uniform
      out.push_back(ax);
    }
    const std::string interp = j.contains("grid") && j["grid"].contains("interpolation")
                                   ? j["grid"]["interpolation"].get<std::string>()
                                   : j.value("interpolation", std::string("multilinear"));
    return Grid(std::move(out), ParseEnum<Interpolation>(interp), fs::path(path).stem().string());
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str(path, ": not a grid description (", e.what(),
                        "); expected {\"axes\": [{\"name\", \"lo\", \"hi\", \"n\"}, ...]}"));
  } catch (const UserError& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw UserError(Str(path, ": ", what));
  }
}

LearnedField LoadLearnedResampled(const std::string& path, const Grid& learned_grid,
                                  const Truth& truth) {
  FRDP_THROW_UNLESS(!truth.tabular,
                    Str(path,
                        ": the truth is a tabular model, whose states are cells; give the "
                        "learned table on the truth's cells without --learned-grid"));
  const NpyArray a = ReadNpy(path);
  const auto shape = NodeShape(learned_grid);
  FRDP_THROW_UNLESS(a.shape == shape,
                    Str(path, ": shape ", ShapeString(a.shape), " (", a.shape.size(),
                        " dimensions) does not match the learned grid's nodes ", ShapeString(shape),
                        " (", shape.size(), " dimensions)"));
  RequireFinite(path, learned_grid, a.data);
  const Grid& tg = truth.grid;
  const int n = tg.dim();
  LearnedField f;
  f.values.resize(tg.size());
  std::vector<double> x(n);
  for (std::int64_t i = 0; i < tg.size(); ++i) {
    tg.Point(i, x.data());
    // Nodes computed as lo + i·h may miss a shared bound by rounding: snap within 1e-9 h.
    for (int d = 0; d < n; ++d) {
      const Axis& la = learned_grid.axis(d);
      const double slack = 1e-9 * la.min_spacing();
      if (x[d] < la.lo && x[d] > la.lo - slack) x[d] = la.lo;
      if (x[d] > la.hi && x[d] < la.hi + slack) x[d] = la.hi;
    }
    learned_grid.Wrap(x.data());
    const int face = learned_grid.OutsideFace(x.data());
    if (face >= 0) {
      const Axis& la = learned_grid.axis(face / 2);
      tg.Point(i, x.data());
      throw UserError(Str(path, ": truth node ", MultiString(tg, i), " at ",
                          PointString(tg, x.data()), " is outside the learned grid's box (",
                          la.name, " in [", Short(la.lo), ", ", Short(la.hi),
                          "]); the learned grid must cover the truth's box"));
    }
    f.values[i] = learned_grid.Interpolate(x.data(), a.data.data());
  }
  f.info = {{"file", path},
            {"kind", "npy on its own grid, resampled onto the truth's nodes"},
            {"dtype", a.descr},
            {"shape", a.shape},
            {"learned_grid", GridJson(learned_grid)},
            {"resampling", ToString(learned_grid.interpolation())}};
  return f;
}

void AddLearnedPoint(const Truth& truth, std::vector<double> x, double v, const std::string& where,
                     LearnedPoints* p) {
  const Grid& g = truth.grid;
  FRDP_THROW_UNLESS(
      static_cast<int>(x.size()) == g.dim(),
      Str(where, ": a point has ", x.size(), " coordinates, the truth's grid ", g.dim(), " axes"));
  for (int d = 0; d < g.dim(); ++d)
    FRDP_THROW_UNLESS(std::isfinite(x[d]),
                      Str(where, ": ", g.axis(d).name, " = ", x[d], " is not finite"));
  FRDP_THROW_UNLESS(std::isfinite(v), Str(where, ": value ", v, " is not finite"));
  const std::vector<double> given = x;
  g.Wrap(x.data());
  const int face = g.OutsideFace(x.data());
  if (face >= 0) {
    const Axis& a = g.axis(face / 2);
    throw UserError(Str(where, ": point ", PointString(g, given.data()),
                        " is outside the truth's box (", a.name, " in [", Short(a.lo), ", ",
                        Short(a.hi), "])"));
  }
  if (truth.tabular) {
    for (int d = 0; d < g.dim(); ++d) {
      const double r = std::round(x[d]);
      FRDP_THROW_UNLESS(std::abs(x[d] - r) <= 1e-9,
                        Str(where, ": ", g.axis(d).name, " = ", Short(x[d]),
                            " is not a cell index (a tabular model's states are cells)"));
      x[d] = r;
    }
  }
  p->dim = g.dim();
  p->x.insert(p->x.end(), x.begin(), x.end());
  p->values.push_back(v);
}

LearnedPoints LoadLearnedCsv(const std::string& path, const Truth& truth,
                             const std::string& value_column) {
  std::ifstream in(path);
  FRDP_THROW_UNLESS(in.good(), Str(path, ": cannot open file"));
  const Grid& g = truth.grid;
  std::string line;
  int lineno = 0;
  // Header: the first line that is not blank.
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    if (!TrimCsvCell(line).empty()) {
      header = SplitCsvLine(line);
      break;
    }
  }
  std::string axis_names;
  for (const Axis& a : g.axes()) axis_names += (axis_names.empty() ? "" : ",") + a.name;
  FRDP_THROW_UNLESS(!header.empty(), Str(path, ": empty file; expected a header line '", axis_names,
                                         ",value' and one row per point"));
  std::map<std::string, int> col;
  for (size_t c = 0; c < header.size(); ++c) {
    FRDP_THROW_UNLESS(!header[c].empty(),
                      Str(path, ":", lineno, ": header column ", c + 1, " has no name"));
    FRDP_THROW_UNLESS(col.emplace(header[c], int(c)).second,
                      Str(path, ":", lineno, ": header names column '", header[c], "' twice"));
  }
  std::vector<int> axis_col(g.dim());
  for (int d = 0; d < g.dim(); ++d) {
    const auto it = col.find(g.axis(d).name);
    FRDP_THROW_UNLESS(it != col.end(), Str(path, ":", lineno, ": missing column '", g.axis(d).name,
                                           "' (the header must name the truth's axes ", axis_names,
                                           " and a value column; got '", line, "')"));
    axis_col[d] = it->second;
  }
  std::vector<std::string> others;
  for (const auto& h : header)
    if (std::find_if(g.axes().begin(), g.axes().end(),
                     [&](const Axis& a) { return a.name == h; }) == g.axes().end())
      others.push_back(h);
  std::string vname = value_column;
  if (vname.empty()) {
    if (col.count("value")) {
      vname = "value";
    } else {
      FRDP_THROW_UNLESS(
          others.size() == 1,
          Str(path, ":", lineno, ": ",
              others.empty() ? "missing the value column" : "cannot tell which column is the value",
              " (name it 'value' or pass --value-column; got '", line, "')"));
      vname = others[0];
    }
  }
  FRDP_THROW_UNLESS(col.count(vname), Str(path, ":", lineno, ": missing value column '", vname,
                                          "' (got '", line, "')"));
  const int vcol = col[vname];

  LearnedPoints p;
  p.dim = g.dim();
  std::vector<double> x(g.dim());
  while (std::getline(in, line)) {
    ++lineno;
    if (TrimCsvCell(line).empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    FRDP_THROW_UNLESS(
        cells.size() == header.size(),
        Str(path, ":", lineno, ": ", cells.size(), " fields, the header has ", header.size()));
    auto number = [&](int c) {
      const auto v = ParseCsvNumber(cells[c]);
      FRDP_THROW_UNLESS(v, Str(path, ":", lineno, ": column '", header[c], "' value '", cells[c],
                               "' is not a number"));
      FRDP_THROW_UNLESS(std::isfinite(*v), Str(path, ":", lineno, ": column '", header[c],
                                               "' value '", cells[c], "' is not finite"));
      return *v;
    };
    for (int d = 0; d < g.dim(); ++d) x[d] = number(axis_col[d]);
    const double v = number(vcol);
    AddLearnedPoint(truth, x, v, Str(path, ":", lineno), &p);
  }
  FRDP_THROW_UNLESS(!p.values.empty(),
                    Str(path, ": no data rows after the header (expected one row per point)"));
  p.info = {{"file", path},
            {"kind", "csv of scattered points"},
            {"points", p.values.size()},
            {"value_column", vname}};
  return p;
}

// ---------------------------------------------------------------------------------------------
// Comparison.

Agreement ClassifyAgreement(bool truth_in, bool truth_infeasible, bool learned_in) {
  if (learned_in) {
    if (truth_in) return Agreement::kBothIn;
    return truth_infeasible ? Agreement::kUnsafe : Agreement::kOverclaim;
  }
  return truth_in ? Agreement::kMissed : Agreement::kBothOut;
}

void Counts::Add(Agreement a, bool truth_in, bool truth_infeasible, bool learned_in) {
  ++total;
  truth += truth_in;
  infeasible += truth_infeasible;
  learned += learned_in;
  intersection += truth_in && learned_in;
  unite += truth_in || learned_in;
  unsafe += a == Agreement::kUnsafe;
  missed += a == Agreement::kMissed;
  overclaim += a == Agreement::kOverclaim;
}

void Counts::AddWeighted(Agreement a, bool truth_in, bool truth_infeasible, bool learned_in,
                         double volume) {
  Add(a, truth_in, truth_infeasible, learned_in);
  weighted = true;
  if (truth_in) truth_volume += volume;
  if (learned_in) learned_volume += volume;
  if (truth_in && learned_in) intersection_volume += volume;
  if (truth_in || learned_in) union_volume += volume;
  if (a == Agreement::kUnsafe) unsafe_volume += volume;
  if (a == Agreement::kMissed) missed_volume += volume;
}

Counts CompareNodes(const Truth& truth, const std::vector<double>& learned, const LearnedRule& rule,
                    std::vector<Agreement>* classes) {
  FRDP_ASSERT(static_cast<std::int64_t>(learned.size()) == truth.grid.size());
  Counts c;
  const bool weighted = !truth.tabular && !truth.grid.uniform();
  if (classes) classes->resize(learned.size());
  for (size_t i = 0; i < learned.size(); ++i) {
    const bool t = truth.InRegion(truth.F[i]), inf = truth.Infeasible(truth.F[i]);
    const bool l = rule.Contains(learned[i]);
    const Agreement a = ClassifyAgreement(t, inf, l);
    if (weighted)
      c.AddWeighted(a, t, inf, l, truth.grid.NodeVolume(static_cast<std::int64_t>(i)));
    else
      c.Add(a, t, inf, l);
    if (classes) (*classes)[i] = a;
  }
  return c;
}

Counts ComparePoints(const Truth& truth, const LearnedPoints& points, const LearnedRule& rule) {
  Counts c;
  const Grid& g = truth.grid;
  std::vector<int> m(g.dim());
  for (size_t k = 0; k < points.values.size(); ++k) {
    const double* x = &points.x[k * points.dim];
    double f;
    if (truth.tabular) {
      for (int d = 0; d < g.dim(); ++d) m[d] = static_cast<int>(x[d]);
      f = truth.F[g.Index(m.data())];
    } else {
      f = g.Interpolate(x, truth.F.data());
    }
    const bool t = truth.InRegion(f), inf = truth.Infeasible(f);
    const bool l = rule.Contains(points.values[k]);
    c.Add(ClassifyAgreement(t, inf, l), t, inf, l);
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// Slices and boundaries.

namespace {

// A field whose 0-level curve bounds exactly the nodes marked inside: where the sign of φ
// agrees with membership the value is φ itself (so crossings sit where φ crosses 0); where
// it does not (|F| ≤ b for the truth, φ = 0 for the learned), it is pushed just across.
double CurveValue(bool inside, double phi) {
  constexpr double kTiny = 1e-300;
  return inside ? std::max(phi, kTiny) : std::min(phi, -kTiny);
}

}  // namespace

SliceResult CompareSlice(const Truth& truth, const std::vector<double>& learned,
                         const LearnedRule& rule, const Slice& s) {
  const Grid& g = truth.grid;
  const Axis &X = g.axis(s.ax), &Y = g.axis(s.ay);
  SliceResult r;
  r.slice = s;
  for (plots::Field2D* f : {&r.truth_field, &r.learned_field}) {
    f->x_name = X.name, f->x_unit = X.unit, f->y_name = Y.name, f->y_unit = Y.unit;
    f->x_lo = X.lo, f->x_hi = X.node(X.n - 1), f->y_lo = Y.lo, f->y_hi = Y.node(Y.n - 1);
    f->nx = X.n, f->ny = Y.n;
    f->xs = X.nodes, f->ys = Y.nodes;  // empty on a uniform axis
    f->v.resize(static_cast<size_t>(X.n) * Y.n);
  }
  r.classes.resize(static_cast<size_t>(X.n) * Y.n);
  std::vector<int> m = s.fixed;
  for (int ix = 0; ix < X.n; ++ix) {
    for (int iy = 0; iy < Y.n; ++iy) {
      m[s.ax] = ix, m[s.ay] = iy;
      const std::int64_t i = g.Index(m.data());
      const size_t k = static_cast<size_t>(ix) * Y.n + iy;
      const bool t = truth.InRegion(truth.F[i]), l = rule.Contains(learned[i]);
      r.truth_field.v[k] = CurveValue(t, truth.F[i]);
      r.learned_field.v[k] = CurveValue(l, rule.Margin(learned[i]));
      r.classes[k] = ClassifyAgreement(t, truth.Infeasible(truth.F[i]), l);
    }
  }
  r.truth_curves = plots::LevelCurves(r.truth_field, 0.0);
  r.learned_curves = plots::LevelCurves(r.learned_field, 0.0);
  // Samples every 1e-3 of the finer spacing: the result is at most step/2 below d_H.
  const double step = 1e-3 * std::min(X.min_spacing(), Y.min_spacing());
  // d_H(A, A) = 0 exactly; the sampled distance would leave rounding (~1e-16) behind.
  auto same = [](const auto& a, const auto& b) {
    if (a.size() != b.size()) return false;
    for (size_t c = 0; c < a.size(); ++c) {
      if (a[c].size() != b[c].size()) return false;
      for (size_t k = 0; k < a[c].size(); ++k)
        if (a[c][k].x != b[c][k].x || a[c][k].y != b[c][k].y) return false;
    }
    return true;
  };
  r.hausdorff = same(r.truth_curves, r.learned_curves)
                    ? 0.0
                    : plots::HausdorffDistance(r.truth_curves, r.learned_curves, step);
  r.sampling_error = step / 2;
  return r;
}

nlohmann::json SliceResult::ToJson(const Grid& g) const {
  nlohmann::json fx = nlohmann::json::object();
  for (int d = 0; d < g.dim(); ++d)
    if (d != slice.ax && d != slice.ay)
      fx[g.axis(d).name] = {{"node", slice.fixed[d]}, {"value", g.axis(d).node(slice.fixed[d])}};
  nlohmann::json j = {{"axes", {g.axis(slice.ax).name, g.axis(slice.ay).name}},
                      {"fixed", fx},
                      {"name", slice.Describe(g)}};
  size_t tp = 0, lp = 0;
  for (const auto& c : truth_curves) tp += c.size();
  for (const auto& c : learned_curves) lp += c.size();
  j["truth_curves"] = {{"count", truth_curves.size()}, {"vertices", tp}};
  j["learned_curves"] = {{"count", learned_curves.size()}, {"vertices", lp}};
  if (std::isfinite(hausdorff)) {
    j["hausdorff"] = hausdorff;
  } else {
    j["hausdorff"] = nullptr;
    j["hausdorff_note"] = truth_curves.empty()
                              ? "the truth region has no boundary on this slice, the learned has"
                              : "the learned region has no boundary on this slice, the truth has";
  }
  j["hausdorff_sampling_error"] = sampling_error;
  j["hausdorff_units"] = Str(g.axis(slice.ax).name, " [", g.axis(slice.ax).unit, "], ",
                             g.axis(slice.ay).name, " [", g.axis(slice.ay).unit, "]");
  return j;
}

}  // namespace frdp::check
