#include "run_object.h"

#include <filesystem>
#include <fstream>

#include "analysis/contours.h"
#include "analysis/figures.h"
#include "analysis/run_record.h"
#include "common/error.h"
#include "io/npy.h"
#include "io/run_dir.h"
#include "regions/regions.h"

namespace frdp::python {
namespace fs = std::filesystem;

const void* NodeArray::data() const {
  if (external) return external;
  if (dtype == "float64") return f64.data();
  if (dtype == "int32") return i32.data();
  return i8.data();
}

const NodeArray& Run::Array(const std::string& name) const {
  const auto it = arrays.find(name);
  if (it != arrays.end()) return it->second;
  std::string known;
  for (const auto& [k, v] : arrays) known += (known.empty() ? "" : ", ") + k;
  throw UserError(Str("run has no array '", name, "' (arrays: ", known, ")"));
}

double Run::ZeroTol(const std::string& f_array) const {
  FRDP_THROW_UNLESS(f_array.rfind("F", 0) == 0 && arrays.count(f_array),
                    Str("run has no F array '", f_array, "'"));
  const std::string suffix = f_array.substr(1);
  try {
    const nlohmann::json& sets =
        suffix.empty() ? result.at("sets") : result.at("semantics" + suffix).at("sets");
    return sets.at("zero_tol").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str("run: result.json has no zero_tol for ", f_array, " (", e.what(), ")"));
  }
}

namespace {

void AddSolution(Run& r, const FrSolution& s, const RegionReport& regions,
                 const std::string& suffix) {
  const auto shape = analysis::NodeShape(r.grid());
  const std::int64_t n = r.grid().size();
  r.arrays["F" + suffix] = {"float64", shape, {}, {}, {}, s.F.data()};
  r.arrays["policy" + suffix] = {"int32", shape, {}, {}, {}, s.policy.data()};
  NodeArray labels{"int8", shape, {}, {}, std::vector<std::int8_t>(n), nullptr};
  for (std::int64_t i = 0; i < n; ++i)
    labels.i8[i] = static_cast<std::int8_t>(Classify(s.F[i], regions.zero_tol));
  r.arrays["region" + suffix] = std::move(labels);
}

}  // namespace

Run RunOfSolve(analysis::SolveOutcome outcome) {
  Run r;
  r.outcome = std::make_shared<analysis::SolveOutcome>(std::move(outcome));
  r.result = r.outcome->result;
  r.history = r.outcome->solution.summary.history;
  AddSolution(r, r.outcome->solution, r.outcome->regions, "");
  if (r.outcome->other)
    AddSolution(r, *r.outcome->other, r.outcome->other_regions, r.outcome->other_suffix);
  return r;
}

Run LoadRun(const std::string& dir) {
  Run r;
  nlohmann::json j;
  r.loaded = std::make_shared<analysis::Problem>(analysis::LoadRunProblem(dir, &j));
  r.result = std::move(j);
  r.dir = dir;
  const std::string rj = (fs::path(dir) / "result.json").string();
  FRDP_THROW_UNLESS(r.result.contains("arrays") && r.result["arrays"].is_object(),
                    Str(rj, ": no \"arrays\" object: not a frdp run"));
  for (const auto& [name, info] : r.result["arrays"].items()) {
    FRDP_THROW_UNLESS(info.is_object(), Str(rj, ": arrays.", name, " is not an object"));
    if (!info.contains("file")) continue;  // e.g. frpi's {"trace": {"csv", "json"}}
    FRDP_THROW_UNLESS(info["file"].is_string(),
                      Str(rj, ": arrays.", name, ".file is not a string"));
    const std::string file = info["file"].get<std::string>();
    FRDP_THROW_UNLESS(file.find('/') == std::string::npos && file.find("..") == std::string::npos,
                      Str(rj, ": arrays.", name, " names '", file, "' outside the run"));
    NpyArray a = ReadNpy((fs::path(dir) / file).string());
    NodeArray out;
    out.dtype = info.value("dtype", "float64");
    out.shape = a.shape;
    if (out.dtype == "int32") {
      out.i32.assign(a.data.begin(), a.data.end());
    } else if (out.dtype == "int8") {
      out.i8.assign(a.data.begin(), a.data.end());
    } else {
      out.dtype = "float64";
      out.f64 = std::move(a.data);
    }
    r.arrays[name] = std::move(out);
  }
  // F, policy and region, where the run has them, are node arrays of the grid.
  const auto shape = analysis::NodeShape(r.grid());
  for (const char* name : {"F", "policy", "region"})
    FRDP_THROW_UNLESS(!r.arrays.count(name) || r.arrays[name].shape == shape,
                      Str("run '", dir, "': ", name, ".npy is not on the run's grid"));
  const fs::path conv = fs::path(dir) / "convergence.csv";
  if (fs::is_regular_file(conv)) {
    std::ifstream in(conv);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      const size_t comma = line.find(',');
      if (comma != std::string::npos) r.history.push_back(std::stod(line.substr(comma + 1)));
    }
  }
  return r;
}

namespace {

// The F figure, convergence curve and contours of a loaded run.
void WriteRunFigures(const Run& r, const RunDir& out, const Slice& s) {
  const analysis::Problem& p = r.problem();
  const NodeArray& F = r.Array("F");
  const std::vector<double> values(static_cast<const double*>(F.data()),
                                   static_cast<const double*>(F.data()) + p.grid.size());
  std::vector<std::int32_t> policy(r.Array("policy").i32);
  const double bound = r.ZeroTol("F");
  analysis::FigureData d{&values, &policy, bound, r.history, "", std::nullopt};
  analysis::WriteFigures(out.Path("figures"), p, d, s, false);
  if (analysis::HasContours(p)) analysis::WriteContours(out.Path(""), p, values, bound, s, false);
}

}  // namespace

void SaveRun(Run& r, const std::string& dir, const std::vector<std::string>& slice) {
  if (r.outcome) {
    const double total = r.outcome->successors_s + r.outcome->solution.summary.seconds;
    analysis::WriteSolveRun(*r.outcome, {.figures = true, .slice = slice}, dir, total);
    r.dir = dir;
    return;
  }
  const analysis::Problem& p = r.problem();
  const Slice s = analysis::FigureSlice(p.grid, slice, std::nullopt);
  RunDir::ValidateTarget(dir);
  RunDir out(dir);
  // Every file of the run it was read from (trace, episodes, ...), then what is held here.
  if (r.dir && fs::is_directory(*r.dir))
    fs::copy(*r.dir, out.Path(""),
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  for (const auto& [name, a] : r.arrays) {
    const std::string path = out.Path(r.result["arrays"][name].value("file", name + ".npy"));
    if (a.dtype == "float64") WriteNpy(path, a.shape, static_cast<const double*>(a.data()));
    if (a.dtype == "int32") WriteNpy(path, a.shape, static_cast<const std::int32_t*>(a.data()));
    if (a.dtype == "int8") WriteNpy(path, a.shape, static_cast<const std::int8_t*>(a.data()));
  }
  if (r.arrays.count("F") && r.arrays.count("policy")) WriteRunFigures(r, out, s);
  analysis::WriteModelArrays(out, *p.model, r.result);
  analysis::WriteResultJson(out, r.result);
  out.Commit();
  r.dir = dir;
}

}  // namespace frdp::python
