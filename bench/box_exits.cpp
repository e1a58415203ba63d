// How much of the FR region the box decides: solves a problem as SPEC §2 does (a successor
// leaving the box is a violation), then again with the exits through one face at a time
// (and through all of them) counted as reaching the goal (SuccessorOptions::
// exit_goal_faces). A state that some policy steers to the goal safely inside a larger box
// either stays in this box (FR here) or leaves it safely through a face first, so the
// region with that face's exits as goal contains it: the growth is an upper bound of what
// enlarging the box across that face could add (on the continuous system; on a grid, an
// estimate of it). Issue 13 asks the default boxes to keep it below 1 % of the FR volume.
//
//   build/bench/frdp_box_exits quad-hover --grid quad-hover-coarse [--set k=v] [--json F]
//
// Prints a table per face: pairs leaving through it, FR volume with its exits as goal, the
// growth and its share of the default FR volume. The bound can be loose (it credits every
// safe exit, also one from which the goal is out of reach); --extend AXIS=K then measures
// the growth itself: the same grid with K more nodes of the same spacing beyond each end of
// AXIS (repeatable), solved, its FR volume counted over the original box's nodes only.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "common/error.h"
#include "common/progress.h"
#include "solve/solver.h"

using namespace frdp;

namespace {

struct Solved {
  std::vector<std::int64_t> faces;  // pairs leaving the box per face
  std::int64_t fr_nodes = 0;
  double fr_volume = 0;
  std::int64_t sweeps = 0;
};

Solved Solve(const analysis::Problem& p) {
  Progress quiet(false);
  const SuccessorTable t = analysis::BuildTable(p, quiet);
  const FrSolution s = SolveRiskyBellman(t, p.model->gamma(), p.solver, quiet);
  const RegionReport r = analysis::ProblemRegions(p, s.F, s.summary.bound);
  return {t.stats().out_of_box_face, r.fr.count, r.fr.volume, s.summary.sweeps};
}

std::string FaceName(const Grid& g, int face) {
  return g.axis(face / 2).name + (face % 2 ? "+" : "-");
}

// FR volume over the nodes of `g` when the problem is solved on `g` with the axes extended
// by extend[d] nodes of the same spacing beyond both ends (equal nodes on the overlap).
SetStats ExtendedFr(analysis::Problem& p, const std::vector<int>& extend, std::int64_t* nodes) {
  const Grid g = p.grid;  // put back before returning
  std::vector<Axis> axes = g.axes();
  for (int d = 0; d < g.dim(); ++d) {
    if (extend[d] == 0) continue;
    Axis& a = axes[d];
    FRDP_THROW_UNLESS(a.uniform() && !a.periodic,
                      Str("--extend: axis '", a.name, "' is periodic or non-uniform"));
    const double h = a.spacing();
    a.lo -= extend[d] * h;
    a.hi += extend[d] * h;
    a.n += 2 * extend[d];
  }
  p.grid = Grid(axes, g.interpolation(), g.name() + "-extended");
  *nodes = p.grid.size();
  Progress quiet(false);
  const SuccessorTable t = analysis::BuildTable(p, quiet);
  const FrSolution s = SolveRiskyBellman(t, p.model->gamma(), p.solver, quiet);
  SetStats fr;
  std::vector<int> m(p.grid.dim());
  for (std::int64_t i = 0; i < p.grid.size(); ++i) {
    p.grid.Multi(i, m.data());
    bool inside = true;
    for (int d = 0; d < g.dim() && inside; ++d) {
      m[d] -= extend[d];
      inside = m[d] >= 0 && m[d] < g.axis(d).n;
    }
    if (!inside || s.F[i] <= s.summary.bound) continue;
    ++fr.count;
    fr.volume += g.NodeVolume(g.Index(m.data()));
  }
  p.grid = g;
  return fr;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FR volume decided by box exits, per face (bench/box_exits.cpp)"};
  analysis::ProblemArgs args;
  std::string json_path;
  std::vector<std::string> extends;
  bool skip_faces = false;
  app.add_option("model", args.model_or_config, "model name, model file or config")->required();
  app.add_option("--grid", args.grid, "grid name or file");
  app.add_option("--set", args.sets, "parameter override name=value");
  app.add_option("--json", json_path, "also write the table as JSON");
  app.add_flag("--skip-faces", skip_faces, "only the default solve and --extend's");
  app.add_option("--extend", extends,
                 "AXIS=K: also solve with K more nodes beyond each end of AXIS (repeatable)");
  CLI11_PARSE(app, argc, argv);
  try {
    args.quiet = true;
    analysis::Problem p = analysis::ResolveProblem(args);
    p.notes = false;
    p.successors.rewards = false;  // F* needs no rewards (8 B per pair otherwise)
    FRDP_THROW_UNLESS(p.continuous(), "frdp_box_exits: a tabular model has no box to leave");
    const Grid& g = p.grid;
    const Solved base = Solve(p);
    std::printf("%s on %s (%lld nodes): FR %lld nodes, volume %.6g, %lld sweeps\n",
                p.model->name().c_str(), g.name().c_str(), static_cast<long long>(g.size()),
                static_cast<long long>(base.fr_nodes), base.fr_volume,
                static_cast<long long>(base.sweeps));
    std::printf("| face | pairs leaving | FR nodes, exits as goal | FR volume | growth | share |\n");
    std::printf("| --- | ---: | ---: | ---: | ---: | ---: |\n");
    nlohmann::json out = {{"model", p.model->name()},   {"grid", g.name()},
                          {"nodes", g.size()},          {"fr_nodes", base.fr_nodes},
                          {"fr_volume", base.fr_volume}, {"faces", nlohmann::json::array()}};
    std::uint64_t all = 0;
    auto row = [&](const std::string& name, std::uint64_t mask, std::int64_t pairs) {
      p.successors.exit_goal_faces = mask;
      const Solved s = Solve(p);
      const double growth = s.fr_volume - base.fr_volume;
      const double share = base.fr_volume > 0 ? growth / base.fr_volume : 0;
      std::printf("| %s | %lld | %lld | %.6g | %.4g | %.2f %% |\n", name.c_str(),
                  static_cast<long long>(pairs), static_cast<long long>(s.fr_nodes), s.fr_volume,
                  growth, 100 * share);
      std::fflush(stdout);
      out["faces"].push_back({{"face", name},
                              {"pairs_leaving", pairs},
                              {"fr_nodes", s.fr_nodes},
                              {"fr_volume", s.fr_volume},
                              {"growth", growth},
                              {"share", share}});
    };
    std::int64_t total = 0;
    for (int f = 0; f < 2 * g.dim() && !skip_faces; ++f) {
      if (base.faces[f] == 0) continue;  // periodic axes and faces nothing reaches
      all |= std::uint64_t{1} << f;
      total += base.faces[f];
      row(FaceName(g, f), std::uint64_t{1} << f, base.faces[f]);
    }
    if (all != 0) row("all", all, total);
    if (!extends.empty()) {
      std::vector<int> extend(g.dim(), 0);
      std::string what;
      for (const std::string& e : extends) {
        const auto eq = e.find('=');
        FRDP_THROW_UNLESS(eq != std::string::npos, Str("--extend '", e, "': give AXIS=K"));
        int d = 0;
        while (d < g.dim() && g.axis(d).name != e.substr(0, eq)) ++d;
        FRDP_THROW_UNLESS(d < g.dim(), Str("--extend '", e, "': no axis of that name"));
        extend[d] = std::stoi(e.substr(eq + 1));
        FRDP_THROW_UNLESS(extend[d] > 0, Str("--extend '", e, "': K must be >= 1"));
        what += (what.empty() ? "" : ", ") + e;
      }
      std::int64_t nodes = 0;
      p.successors.exit_goal_faces = 0;
      const SetStats fr = ExtendedFr(p, extend, &nodes);
      const double growth = fr.volume - base.fr_volume;
      std::printf("extended (%s; %lld nodes): FR over the original box's nodes %lld, volume "
                  "%.6g, growth %.4g (%.2f %%)\n",
                  what.c_str(), static_cast<long long>(nodes), static_cast<long long>(fr.count),
                  fr.volume, growth, 100 * growth / base.fr_volume);
      out["extended"] = {{"extend", extends},          {"nodes", nodes},
                         {"fr_nodes", fr.count},       {"fr_volume", fr.volume},
                         {"growth", growth},           {"share", growth / base.fr_volume}};
    }
    if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  } catch (const UserError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
