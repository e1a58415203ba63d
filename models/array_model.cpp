#include "models/array_model.h"

#include <cmath>

#include "common/error.h"

namespace frdp::models {
namespace {

ParamSet ArrayParams(double gamma) {
  ParamSet p;
  p.Add("gamma", gamma, "", "discount factor");
  return p;
}

class ArrayModel final : public TabularModel {
 public:
  explicit ArrayModel(ArrayModelData d)
      : TabularModel(d.name, ArrayParams(d.gamma)), d_(std::move(d)) {
    for (int a = 0; a < d_.actions; ++a) actions_.push_back({double(a)});
  }
  std::string description() const override {
    return Str("tabular model from arrays: ", d_.states, " states, ", d_.actions, " actions");
  }
  std::vector<StateAxis> state() const override {
    std::vector<StateAxis> s;
    const Grid g = grid();
    for (const Axis& a : g.axes()) s.push_back({a.name, a.unit, a.lo, a.hi});
    return s;
  }
  std::vector<std::string> action_names() const override { return {"action"}; }
  const ArrayModelData& data() const { return d_; }
  std::string default_grid() const override { return ""; }
  Grid grid() const override {
    std::vector<Axis> axes;
    const int n = static_cast<int>(d_.shape.size());
    std::string name = "array";
    for (int k = 0; k < n; ++k) {
      const std::string axis = n == 1 ? "state" : n == 2 ? (k == 0 ? "row" : "col") : Str("s", k);
      axes.push_back({axis, "cell", 0, double(d_.shape[k] - 1), d_.shape[k], false});
      name += Str(k == 0 ? "-" : "x", d_.shape[k]);
    }
    return Grid(axes, Interpolation::kMultilinear, name);
  }
  std::int64_t num_states() const override { return d_.states; }
  std::vector<Outcome> Transitions(std::int64_t s, int a) const override {
    std::vector<Outcome> out;
    const std::int64_t pair = s * d_.actions + a;
    for (std::int64_t e = d_.offsets[pair]; e < d_.offsets[pair + 1]; ++e)
      if (d_.prob[e] > 0) out.push_back({d_.next[e], d_.prob[e], d_.reward[e]});
    return out;
  }
  bool InGoal(std::int64_t s) const override { return d_.goal[s] != 0; }
  bool Violates(std::int64_t s) const override { return d_.unsafe[s] != 0; }

 private:
  ArrayModelData d_;
};

}  // namespace

std::unique_ptr<Model> MakeArrayModel(ArrayModelData d) {
  FRDP_THROW_UNLESS(d.states >= 1, Str("tabular model: needs at least one state, got ", d.states));
  FRDP_THROW_UNLESS(d.actions >= 1,
                    Str("tabular model: needs at least one action, got ", d.actions));
  FRDP_THROW_UNLESS(d.gamma > 0 && d.gamma < 1,
                    Str("tabular model: gamma must be in (0, 1), got ", d.gamma));
  if (d.shape.empty()) d.shape = {static_cast<int>(d.states)};
  std::int64_t product = 1;
  for (int n : d.shape) {
    FRDP_THROW_UNLESS(n >= 1, Str("tabular model: shape entries must be >= 1, got ", n));
    product *= n;
  }
  FRDP_THROW_UNLESS(product == d.states, Str("tabular model: shape holds ", product,
                                             " states, the transitions ", d.states));
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(d.goal.size()) == d.states &&
                        static_cast<std::int64_t>(d.unsafe.size()) == d.states,
                    Str("tabular model: goal and unsafe need one entry per state (", d.states,
                        "), got ", d.goal.size(), " and ", d.unsafe.size()));
  const std::int64_t pairs = d.states * d.actions;
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(d.offsets.size()) == pairs + 1 && d.offsets[0] == 0,
                    "tabular model: offsets must start at 0 with one entry per pair plus one");
  const std::int64_t entries = d.offsets.back();
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(d.next.size()) == entries &&
                        static_cast<std::int64_t>(d.prob.size()) == entries &&
                        static_cast<std::int64_t>(d.reward.size()) == entries,
                    "tabular model: next, prob and reward need one entry per outcome");
  for (std::int64_t s = 0; s < d.states; ++s)
    for (int a = 0; a < d.actions; ++a) {
      const std::int64_t pair = s * d.actions + a;
      FRDP_THROW_UNLESS(d.offsets[pair + 1] >= d.offsets[pair],
                        "tabular model: offsets must not decrease");
      double sum = 0;
      for (std::int64_t e = d.offsets[pair]; e < d.offsets[pair + 1]; ++e) {
        FRDP_THROW_UNLESS(d.next[e] >= 0 && d.next[e] < d.states,
                          Str("tabular model: P[", s, "][", a, "] leads to state ", d.next[e],
                              ", not in [0, ", d.states - 1, "]"));
        FRDP_THROW_UNLESS(std::isfinite(d.prob[e]) && d.prob[e] >= 0,
                          Str("tabular model: P[", s, "][", a, "] has probability ", d.prob[e]));
        FRDP_THROW_UNLESS(std::isfinite(d.reward[e]),
                          Str("tabular model: P[", s, "][", a, "] has reward ", d.reward[e]));
        sum += d.prob[e];
      }
      // Goal and unsafe states are terminal (SPEC §1): their outcomes are never read.
      FRDP_THROW_UNLESS(
          d.goal[s] || d.unsafe[s] || std::abs(sum - 1) <= 1e-9,
          Str("tabular model: the probabilities of P[", s, "][", a, "] sum to ", sum, ", not 1"));
    }
  return std::make_unique<ArrayModel>(std::move(d));
}

const ArrayModelData* ArrayDataOf(const Model& model) {
  const auto* m = dynamic_cast<const ArrayModel*>(&model);
  return m ? &m->data() : nullptr;
}

}  // namespace frdp::models
