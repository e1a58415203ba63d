#include "analysis/warm_start.h"

#include <cmath>
#include <filesystem>

#include "analysis/run_record.h"
#include "common/error.h"

namespace frdp::analysis {
namespace {

bool Same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }

void CheckSameBox(const Grid& fine, const Grid& coarse, const std::string& run) {
  FRDP_THROW_UNLESS(fine.dim() == coarse.dim(),
                    Str("--warm-start run '", run, "' has ", coarse.dim(),
                        " state axes, this grid has ", fine.dim()));
  for (int d = 0; d < fine.dim(); ++d) {
    const Axis& a = fine.axis(d);
    const Axis& b = coarse.axis(d);
    FRDP_THROW_UNLESS(
        a.name == b.name && Same(a.lo, b.lo) && Same(a.hi, b.hi) && a.periodic == b.periodic,
        Str("--warm-start run '", run, "' has another state box: its axis ", d, " is '", b.name,
            "' [", b.lo, ", ", b.hi, "]", b.periodic ? " periodic" : "", ", this grid's is '",
            a.name, "' [", a.lo, ", ", a.hi, "]", a.periodic ? " periodic" : ""));
  }
}

}  // namespace

WarmStart LoadWarmStart(const Problem& p, const std::string& run) {
  nlohmann::json result;
  const Problem coarse = LoadRunProblem(run, &result);
  FRDP_THROW_UNLESS(coarse.model->name() == p.model->name(),
                    Str("--warm-start run '", run, "' is of model '", coarse.model->name(),
                        "', this solve is of '", p.model->name(), "'"));
  FRDP_THROW_UNLESS(p.continuous() != nullptr, Str("--warm-start needs a continuous model; '",
                                                   p.model->name(), "' is tabular"));
  CheckSameBox(p.grid, coarse.grid, run);
  WarmStart w;
  w.grid = coarse.grid;
  w.F = ReadNodeArray(run, "F.npy", coarse.grid).data;
  nlohmann::json differ = nlohmann::json::array();
  const nlohmann::json mine = p.model->params().ToJson();
  const nlohmann::json& theirs = result["model"]["params"];
  for (auto it = mine.begin(); it != mine.end(); ++it)
    if (!theirs.contains(it.key()) || theirs[it.key()] != it.value()) differ.push_back(it.key());
  w.record = {{"run", run},
              {"grid", coarse.grid.name()},
              {"nodes", coarse.grid.size()},
              {"params_differ", differ}};
  return w;
}

double WarmStartBytes(const WarmStart& w, const Grid& fine) {
  return 8.0 * (static_cast<double>(w.F.size()) + static_cast<double>(fine.size()));
}

std::vector<double> WarmStart::OnNodes(const Grid& fine) const {
  const std::int64_t n = fine.size();
  std::vector<double> v(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    double x[kMaxDim];
    fine.Point(i, x);
    grid.Wrap(x);
    v[i] = grid.Interpolate(x, F.data());
  }
  return v;
}

}  // namespace frdp::analysis
