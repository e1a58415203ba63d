#include "analysis/check_run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "analysis/bracket_check.h"
#include "analysis/problem.h"
#include "analysis/run_record.h"
#include "common/error.h"
#include "grid/slice.h"
#include "io/npy.h"
#include "io/run_dir.h"

namespace frdp::analysis {
namespace {
namespace fs = std::filesystem;

// The truth: the run's F array (F, or F_sure / F_expected of a tabular run) with the
// certified bound of the solve that produced it as the zero tolerance.
check::Truth LoadTruth(const CheckRunOptions& a, Problem* problem) {
  nlohmann::json j;
  *problem = LoadRunProblem(a.truth, &j);
  const std::string rj = (fs::path(a.truth) / "result.json").string();
  check::Truth t;
  t.grid = problem->grid;
  t.tabular = problem->tabular() != nullptr;
  t.set = ParseEnum<check::TruthSet>(a.truth_set);
  std::string known;
  if (j.contains("arrays") && j["arrays"].is_object())
    for (const auto& [k, v] : j["arrays"].items())
      if (k.rfind("F", 0) == 0) known += (known.empty() ? "" : ", ") + k;
  FRDP_THROW_UNLESS(a.truth_array.rfind("F", 0) == 0 && j.contains("arrays") &&
                        j["arrays"].contains(a.truth_array),
                    Str(rj, ": no array '", a.truth_array,
                        "' (F arrays of this run: ", known.empty() ? "none" : known, ")"));
  const std::string suffix = a.truth_array.substr(1);  // "" or "_sure" / "_expected"
  try {
    const std::string file = j["arrays"][a.truth_array].at("file").get<std::string>();
    const nlohmann::json& sets =
        suffix.empty() ? j.at("sets") : j.at("semantics" + suffix).at("sets");
    t.zero_tol = sets.at("zero_tol").get<double>();
    const std::string path = (fs::path(a.truth) / file).string();
    NpyArray F = ReadNpy(path);
    const auto shape = NodeShape(t.grid);
    FRDP_THROW_UNLESS(F.shape == shape, Str(path, ": shape does not match the grid axes of ", rj));
    for (double v : F.data)
      FRDP_THROW_UNLESS(std::isfinite(v), Str(path, ": non-finite F value: not a frdp result"));
    t.F = std::move(F.data);
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str(rj, ": not a frdp result (", e.what(), ")"));
  }
  FRDP_THROW_UNLESS(std::isfinite(t.zero_tol) && t.zero_tol >= 0,
                    Str(rj, ": zero_tol ", t.zero_tol, " is not a certified bound"));
  return t;
}

// A parent directory that exists, so a write after the computation cannot fail on it, and
// not inside the truth's run directory, which an output must never damage.
void RequireWritable(const std::optional<std::string>& file, const char* option,
                     const std::string& truth) {
  if (!file) return;
  const std::string& path = *file;
  FRDP_THROW_UNLESS(!path.empty(), Str(option, " is empty"));
  FRDP_THROW_UNLESS(!IsInsideDirectory(path, truth),
                    Str(option, " '", path, "' is inside the truth run '", truth,
                        "': outputs are never written into an input run"));
  const fs::path parent = fs::absolute(path).parent_path();
  FRDP_THROW_UNLESS(fs::is_directory(parent),
                    Str(option, " '", path, "': directory '", parent.string(), "' does not exist"));
  FRDP_THROW_UNLESS(!fs::is_directory(path), Str(option, " '", path, "' is a directory"));
}

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

void ValidateCheckOptions(const CheckRunOptions& a) {
  (void)ParseEnum<check::Convention>(a.convention);
  FRDP_THROW_UNLESS(std::isfinite(a.level), Str("--level ", a.level, " is not finite"));
  for (auto [v, name] : {std::pair{a.min_iou, "--min-iou"}, std::pair{a.max_unsafe, "--max-unsafe"},
                         std::pair{a.max_missed, "--max-missed"},
                         std::pair{a.max_certain_unsafe, "--max-certain-unsafe"},
                         std::pair{a.max_certain_missed, "--max-certain-missed"}})
    FRDP_THROW_UNLESS(!v || (*v >= 0 && *v <= 1),
                      Str(name, " ", v.value_or(0), " is not a fraction in [0, 1]"));
  FRDP_THROW_UNLESS(!a.max_hausdorff || *a.max_hausdorff >= 0,
                    Str("--max-hausdorff ", a.max_hausdorff.value_or(0), " is negative"));
}

CheckReport RunCheck(const CheckRunOptions& a) {
  // Options first, then the inputs; the caller writes the report and figure.
  ValidateCheckOptions(a);
  RequireWritable(a.report, "--report", a.truth);
  RequireWritable(a.figure, "--figure", a.truth);
  FRDP_THROW_UNLESS(!a.report || a.report != a.figure,
                    Str("--report and --figure name the same file '", *a.report, "'"));

  Problem problem;
  const check::Truth truth = LoadTruth(a, &problem);
  const bool csv = fs::path(a.learned).extension() == ".csv";
  LearnedInput in;
  in.name = fs::path(a.learned).filename().string();
  if (csv) {
    FRDP_THROW_UNLESS(!a.learned_grid, Str(a.learned,
                                           ": a CSV of points carries its own coordinates; drop "
                                           "--learned-grid"));
    in.points = check::LoadLearnedCsv(a.learned, truth, a.value_column.value_or(""));
  } else {
    FRDP_THROW_UNLESS(!a.value_column, "--value-column applies to CSV input only");
    (void)ParseSlices(truth.grid, a.slices);  // refused before the learned file is read
    in.field =
        !a.learned_grid
            ? check::LoadLearnedOnTruthGrid(a.learned, truth)
            : check::LoadLearnedResampled(
                  a.learned, check::LoadLearnedGrid(*a.learned_grid, *problem.model, truth.grid),
                  truth);
  }
  return CompareLearned(a, problem.model->name(), truth, in);
}

CheckReport CompareLearned(const CheckRunOptions& a, const std::string& model,
                           const check::Truth& truth, const LearnedInput& in) {
  ValidateCheckOptions(a);
  FRDP_THROW_UNLESS(in.points.has_value() != in.field.has_value(),
                    "check: give the learned values either on the grid or as points");
  const check::LearnedRule rule{ParseEnum<check::Convention>(a.convention), a.level};
  const bool csv = in.points.has_value();
  check::Counts counts;
  std::optional<BracketCounts> bracket;
  std::vector<check::SliceResult> slices;
  nlohmann::json learned_info;
  if (csv) {
    const char* gridded_only = !a.slices.empty()             ? "--slice"
                               : a.max_hausdorff.has_value() ? "--max-hausdorff"
                               : a.figure                    ? "--figure"
                                                             : nullptr;
    FRDP_THROW_UNLESS(!gridded_only,
                      Str(a.learned, ": ", gridded_only,
                          " needs a gridded learned input (boundary contours do not exist for "
                          "scattered points)"));
    counts = check::ComparePoints(truth, *in.points, rule);
    learned_info = in.points->info;
  } else {
    const std::vector<Slice> specs = ParseSlices(truth.grid, a.slices);
    counts = check::CompareNodes(truth, in.field->values, rule);
    if (!a.truth.empty() && HasBracketTruth(a.truth))
      bracket = CompareWithBracket(a.truth, truth.grid, in.field->values, rule);
    for (const Slice& s : specs)
      slices.push_back(check::CompareSlice(truth, in.field->values, rule, s));
    learned_info = in.field->info;
  }
  learned_info["convention"] = a.convention;
  learned_info["level"] = a.level;
  learned_info["region"] = rule.Describe();

  // Metrics and verdict.
  double hausdorff = 0;
  for (const auto& s : slices) hausdorff = std::max(hausdorff, s.hausdorff);
  const double iou = counts.Iou(), unsafe = counts.UnsafeInclusion(),
               missed = counts.MissedFraction();
  nlohmann::json checks = nlohmann::json::array();
  bool pass = true;
  auto check = [&](const char* metric, double value, const std::optional<double>& thr,
                   bool at_least) {
    if (!thr) return;
    const bool ok = at_least ? value >= *thr : value <= *thr;  // inf fails a maximum
    pass = pass && ok;
    checks.push_back({{"metric", metric},
                      {"value", Finite(value)},
                      {"op", at_least ? ">=" : "<="},
                      {"threshold", *thr},
                      {"pass", ok}});
  };
  check("iou", iou, a.min_iou, true);
  check("unsafe_inclusion", unsafe, a.max_unsafe, false);
  check("missed_fraction", missed, a.max_missed, false);
  if (!csv) check("hausdorff", hausdorff, a.max_hausdorff, false);
  FRDP_THROW_UNLESS(bracket || (!a.max_certain_unsafe && !a.max_certain_missed),
                    Str("--max-certain-unsafe and --max-certain-missed need a gridded learned "
                        "input and a truth run of frdp solve --semantics sound (no inner.npy and "
                        "outer.npy in '",
                        a.truth, "')"));
  if (bracket) {
    check("certain_unsafe", bracket->CertainUnsafe(), a.max_certain_unsafe, false);
    check("certain_missed", bracket->CertainMissed(), a.max_certain_missed, false);
  }

  const double cell = truth.tabular ? 1.0 : truth.grid.cell_volume();
  CheckReport r;
  r.unit = csv ? "points" : "nodes";
  nlohmann::json counts_j = {{"unit", r.unit},
                             {"total", counts.total},
                             {"truth_region", counts.truth},
                             {"truth_infeasible", counts.infeasible},
                             {"learned_region", counts.learned},
                             {"intersection", counts.intersection},
                             {"union", counts.unite},
                             {"unsafe", counts.unsafe},
                             {"missed", counts.missed},
                             {"overclaimed_not_infeasible", counts.overclaim}};
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  nlohmann::json report = {
      {"command", "check"},
      {"frdp_version", "0.1.0"},
      {"truth",
       {{"run", a.truth},
        {"model", model},
        {"grid", truth.grid.name()},
        {"array", a.truth_array},
        {"zero_tol", truth.zero_tol},
        {"set", a.truth_set},
        {"region", truth.Describe()},
        {"infeasible", Str("{F < ", -truth.zero_tol, "}")}}},
      {"learned", learned_info},
      {"counts", counts_j},
      {"metrics",
       {{"iou", iou},
        {"unsafe_inclusion", unsafe},
        {"missed_fraction", missed},
        {"hausdorff", csv ? nlohmann::json() : Finite(hausdorff)}}},
      {"definitions",
       {{"iou", "|L ∩ T| / |L ∪ T| (1 if both empty)"},
        {"unsafe_inclusion", "|L ∩ I| / |L|, I = {F < -zero_tol} (0 if L empty)"},
        {"missed_fraction", "|T \\ L| / |T| (0 if T empty)"},
        {"hausdorff", csv ? "not computed for scattered points"
                          : "max over slices of the Hausdorff distance between the boundary "
                            "curves, in the slice's state units"}}},
      {"thresholds",
       {{"min_iou", opt(a.min_iou)},
        {"max_unsafe", opt(a.max_unsafe)},
        {"max_missed", opt(a.max_missed)},
        {"max_hausdorff", opt(a.max_hausdorff)}}},
      {"checks", checks},
      {"verdict", pass ? "pass" : "fail"}};
  if (!csv) {
    if (counts.weighted)  // a non-uniform axis: the nodes' own volumes (Grid::NodeVolume)
      report["volumes"] = {{"cell_volume", nullptr},
                           {"weighted_by_node_volume", true},
                           {"truth_region", counts.truth_volume},
                           {"learned_region", counts.learned_volume},
                           {"intersection", counts.intersection_volume},
                           {"unsafe", counts.unsafe_volume},
                           {"missed", counts.missed_volume}};
    else
      report["volumes"] = {{"cell_volume", cell},
                           {"truth_region", counts.truth * cell},
                           {"learned_region", counts.learned * cell},
                           {"intersection", counts.intersection * cell},
                           {"unsafe", counts.unsafe * cell},
                           {"missed", counts.missed * cell}};
    nlohmann::json sj = nlohmann::json::array();
    for (const auto& s : slices) sj.push_back(s.ToJson(truth.grid));
    report["slices"] = sj;
  }
  if (bracket) {
    report["bracket"] = bracket->ToJson();
    report["thresholds"]["max_certain_unsafe"] = opt(a.max_certain_unsafe);
    report["thresholds"]["max_certain_missed"] = opt(a.max_certain_missed);
  }
  if (a.figure)
    r.figure_svg = check::OverlayFigure(
        truth.grid, slices, Str("frdp check: ", in.name, " vs ", model, " on ", truth.grid.name()));
  r.json = std::move(report);
  r.pass = pass;
  r.model = model;
  r.grid = truth.grid.name();
  r.truth_region = truth.Describe();
  r.learned_region = rule.Describe();
  r.counts = counts;
  r.iou = iou;
  r.unsafe = unsafe;
  r.missed = missed;
  for (const auto& s : slices) r.hausdorff.emplace_back(s.slice.Describe(truth.grid), s.hausdorff);
  return r;
}

}  // namespace frdp::analysis
