#include "verify/witness.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "common/error.h"
#include "control/controller.h"

namespace frdp::verify {

std::string WitnessOptions::Invalid() const {
  if (beam < 1) return Str("witness beam must be >= 1, got ", beam);
  if (horizon < 1) return Str("witness horizon must be >= 1 step, got ", horizon);
  if (budget < 1) return Str("witness budget must be >= 1 integration, got ", budget);
  if (!(explore >= 0 && explore <= 1))
    return Str("witness exploration share must be in [0, 1], got ", explore);
  if (!(search_rtol == 0 || (search_rtol > 0 && std::isfinite(search_rtol))))
    return Str("witness search tolerance must be 0 or a finite number > 0, got ", search_rtol);
  return "";
}

IntegratorOptions WitnessOptions::SearchIntegrator() const {
  IntegratorOptions loose = integrator;
  const double scale = search_rtol / integrator.rtol;
  if (scale > 1) {
    loose.rtol *= scale;
    loose.atol *= scale;
  }
  return loose;
}

IntegratorOptions WitnessOptions::ReplayIntegrator() const {
  IntegratorOptions tight = integrator;
  tight.rtol /= 100;
  tight.atol /= 100;
  return tight;
}

void WitnessOptions::Describe(nlohmann::json& d) const {
  d["beam"] = beam;
  d["horizon_steps"] = horizon;
  d["budget_integrations"] = budget;
  d["revisit_cells"] = revisit;
  d["search_rtol"] = SearchIntegrator().rtol;
  d["replay_rtol"] = ReplayIntegrator().rtol;
}

Witness SearchWitness(const ContinuousModel& model, const Grid& grid, const double* F,
                      const double* x0, const WitnessOptions& o, std::uint64_t seed,
                      FlowIntegrator& flow, ModelWorkspace* ws) {
  const int n = grid.dim(), A = model.num_actions();
  const int K = o.integrator.samples;  // held actions: samples per step
  std::vector<double> held(K > 1 ? K * n : 0);
  Witness w;
  w.x0.assign(x0, x0 + n);
  std::mt19937_64 rng(seed);
  // Every state the search keeps, with its parent and the action that led to it, so a
  // witness is read back from its last state.
  struct Node {
    std::int64_t parent;
    int action;
  };
  std::vector<Node> tree = {{-1, -1}};
  std::vector<double> beam(x0, x0 + n);  // states of the current beam, n each
  std::vector<std::int64_t> beam_id = {0};
  struct Candidate {
    double score;
    std::int64_t parent;
    int action;
    std::size_t at;  // offset of its state in `next`
  };
  std::vector<double> next;
  std::vector<Candidate> cand;
  std::unordered_map<std::int64_t, std::size_t> best_in_cell;
  // Cells occupied by some beam so far, and each current beam state's cell.
  std::vector<std::int64_t> beam_cell = {control::NearestNode(grid, x0)};
  std::unordered_set<std::int64_t> visited(beam_cell.begin(), beam_cell.end());
  for (int step = 0; step < o.horizon; ++step) {
    if (beam_id.empty()) {
      w.end = SearchEnd::kBeamEmpty;
      return w;
    }
    w.steps = step + 1;
    next.clear();
    cand.clear();
    best_in_cell.clear();
    std::vector<double> x1(n);
    for (std::size_t b = 0; b < beam_id.size(); ++b) {
      for (int a = 0; a < A; ++a) {
        if (w.integrations >= o.budget) break;
        // A step meeting h > 0 between samples is cut; a held sample before the end decides.
        control::Outcome fate = control::StepBeforeItsEnd(
            model, ws, grid, flow, &beam[b * n], model.actions()[a].data(), K, held.data(),
            x1.data());
        ++w.integrations;
        if (fate == control::Outcome::kViolationBetween) continue;
        double score = fate == control::Outcome::kGoal ? 1.0 : -1.0;
        if (fate == control::kNotTerminal)
          score = control::SuccessorValue(model, ws, grid, F, x1.data(), &fate);
        if (fate == control::Outcome::kViolation || fate == control::Outcome::kLeftBox) continue;
        if (fate == control::Outcome::kGoal) {
          w.actions = {a};
          for (std::int64_t k = beam_id[b]; tree[k].parent >= 0; k = tree[k].parent)
            w.actions.push_back(tree[k].action);
          std::reverse(w.actions.begin(), w.actions.end());
          w.x_goal = x1;
          w.found = true;
          w.end = SearchEnd::kGoal;
          return w;
        }
        const std::int64_t key = control::NearestNode(grid, x1.data());
        if (!o.revisit && key != beam_cell[b] && visited.count(key)) continue;
        auto [it, fresh] = best_in_cell.try_emplace(key, cand.size());
        if (!fresh) {
          if (cand[it->second].score >= score) continue;
          Candidate& c = cand[it->second];  // replace the cell's candidate in place
          c.score = score;
          c.parent = beam_id[b];
          c.action = a;
          std::copy(x1.begin(), x1.end(), next.begin() + c.at);
          continue;
        }
        cand.push_back({score, beam_id[b], a, next.size()});
        next.insert(next.end(), x1.begin(), x1.end());
      }
    }
    if (w.integrations >= o.budget) {
      w.end = SearchEnd::kBudget;
      return w;
    }
    // The best by F, then a random share of the others.
    const std::size_t keep = std::min<std::size_t>(o.beam, cand.size());
    const std::size_t greedy =
        keep - std::min<std::size_t>(keep, static_cast<std::size_t>(o.explore * o.beam));
    std::vector<std::size_t> order(cand.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t i, std::size_t j) { return cand[i].score > cand[j].score; });
    std::shuffle(order.begin() + greedy, order.end(), rng);
    std::vector<double> kept(keep * n);
    beam_id.assign(keep, 0);
    beam_cell.assign(keep, 0);
    for (std::size_t k = 0; k < keep; ++k) {
      const Candidate& c = cand[order[k]];
      std::copy(next.begin() + c.at, next.begin() + c.at + n, kept.begin() + k * n);
      beam_id[k] = static_cast<std::int64_t>(tree.size());
      tree.push_back({c.parent, c.action});
      beam_cell[k] = control::NearestNode(grid, &kept[k * n]);
      visited.insert(beam_cell[k]);
    }
    beam.swap(kept);
  }
  w.end = beam_id.empty() ? SearchEnd::kBeamEmpty : SearchEnd::kHorizon;
  return w;
}

bool ReplayWitness(const ContinuousModel& model, const Grid& grid, const double* x0,
                   const std::vector<int>& actions, const IntegratorOptions& integrator,
                   std::vector<double>* x_end) {
  const int n = grid.dim();
  FlowIntegrator flow(model, integrator);
  const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
  std::vector<double> x(x0, x0 + n), x1(n);
  const int K = integrator.samples;  // held actions: samples per step
  std::vector<double> held(K > 1 ? K * n : 0);
  if (grid.OutsideFace(x.data()) >= 0 || model.Violates(x.data(), ws.get())) return false;
  for (std::size_t k = 0; k < actions.size(); ++k) {
    if (actions[k] < 0 || actions[k] >= model.num_actions()) return false;
    const double* u = model.actions()[actions[k]].data();
    control::Outcome fate =
        control::StepBeforeItsEnd(model, ws.get(), grid, flow, x.data(), u, K, held.data(), x1.data());
    if (fate == control::Outcome::kViolationBetween) return false;
    if (fate == control::kNotTerminal)
      fate = control::SuccessorOutcome(model, ws.get(), grid, x1.data());
    x.swap(x1);
    if (fate == control::Outcome::kViolation || fate == control::Outcome::kLeftBox) return false;
    if (fate == control::Outcome::kGoal) {
      if (x_end) *x_end = x;
      return k + 1 == actions.size();
    }
  }
  return false;
}

nlohmann::json WitnessSearch::ToJson(const std::vector<std::string>& axis_names, int listed) const {
  nlohmann::json list = nlohmann::json::array();
  for (const Witness& w : witnesses) {
    if (!w.found) continue;
    if (static_cast<int>(list.size()) >= listed) break;
    nlohmann::json x0, xg;
    for (std::size_t d = 0; d < axis_names.size(); ++d) {
      x0[axis_names[d]] = w.x0[d];
      xg[axis_names[d]] = w.x_goal[d];
    }
    list.push_back(
        {{"x0", x0}, {"steps", w.actions.size()}, {"actions", w.actions}, {"x_goal", xg}});
  }
  std::int64_t ends[4] = {0, 0, 0, 0};
  for (const Witness& w : witnesses) ++ends[static_cast<int>(w.end)];
  return {{"starts", witnesses.size()},
          {"found", found},
          {"search_ends",
           {{"goal", ends[0]}, {"beam_empty", ends[1]}, {"horizon", ends[2]}, {"budget", ends[3]}}},
          {"searched_again_at_the_run_tolerance", searched_again},
          {"fraction_found", fraction()},
          {"wilson95", {ci.lo, ci.hi}},
          {"integrations", integrations},
          {"seconds", seconds},
          {"witnesses", list}};
}

WitnessSearch SearchWitnesses(const ContinuousModel& model, const Grid& grid,
                              const std::vector<double>& F,
                              const std::vector<std::vector<double>>& starts,
                              const WitnessOptions& o) {
  const std::string invalid = o.Invalid();
  FRDP_THROW_UNLESS(invalid.empty(), invalid);
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(F.size()) >= grid.size(),
                    "witness search: F does not match the grid");
  const auto start = std::chrono::steady_clock::now();
  WitnessSearch s;
  s.witnesses.resize(starts.size());
  const IntegratorOptions tight = o.ReplayIntegrator();
  const IntegratorOptions loose = o.SearchIntegrator();
  const bool two = loose.rtol != o.integrator.rtol || loose.atol != o.integrator.atol;
  std::int64_t integrations = 0, found = 0, again = 0;
#pragma omp parallel reduction(+ : integrations, found, again)
  {
    FlowIntegrator flow(model, loose);
    std::unique_ptr<FlowIntegrator> strict;  // made on the first failed replay
    const std::unique_ptr<ModelWorkspace> ws = model.NewWorkspace();
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(starts.size()); ++i) {
      Witness w =
          SearchWitness(model, grid, F.data(), starts[i].data(), o, o.seed + i, flow, ws.get());
      // A witness counts only if a fresh integrator at 100x tighter tolerances reproduces it.
      bool replayed = w.found && ReplayWitness(model, grid, w.x0.data(), w.actions, tight);
      if (w.found && !replayed && two) {
        if (!strict) strict = std::make_unique<FlowIntegrator>(model, o.integrator);
        const std::int64_t spent = w.integrations;
        w = SearchWitness(model, grid, F.data(), starts[i].data(), o, o.seed + i, *strict,
                          ws.get());
        w.integrations += spent;
        w.searched_again = true;
        replayed = w.found && ReplayWitness(model, grid, w.x0.data(), w.actions, tight);
      }
      w.found = replayed;
      integrations += w.integrations;
      found += w.found;
      again += w.searched_again;
      s.witnesses[i] = std::move(w);
    }
  }
  s.integrations = integrations;
  s.found = found;
  s.searched_again = again;
  s.ci = WilsonInterval(found, static_cast<std::int64_t>(starts.size()));
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace frdp::verify
