// A state-feedback controller from a run's F (SPEC §2, §6): the grid's greedy rule
// re-evaluated at an arbitrary state x.
//
//   Controller c(model, grid, F.data(), policy.data(), ControllerKind::kLookahead, {});
//   const ControlStep s = c.Act(x, x_next);  // s.action; x_next = Φ(x, u_a), wrapped
//
// Kinds:
//   lookahead  a(x) = argmax_a V(Φ(x, u_a)) (the risky Bellman rule, paper eq. 9, at x),
//              V(x') = +1 if x' is in the goal, -1 if x' violates or leaves the box, else
//              the interpolated F(x'); g and c at the exact successor as in the solver, ties
//              to the first action as in the solver. A integrations per call; the chosen
//              successor is returned, so a closed loop never integrates a step twice.
//   table      the lookup-table fallback: policy.npy at the node nearest x (one
//              integration per call). Terminal nodes carry -1 and play action 0.
// With the integrator options' between-sample check on, a step that meets a constraint
// before dt has V = -1 and ends there (Outcome::kViolationBetween, `next` the state where
// it was found), for both kinds. With held actions (IntegratorOptions::samples = K > 1) the
// step's K samples are classified in order and the first terminal one ends it (`next` that
// sample), as in the successor table.
//
// One Controller per thread: it owns its integrator and model workspace.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/enum_names.h"
#include "dynamics/integrator.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp::control {

enum class ControllerKind { kLookahead, kTable };

/// What a successor is: terminal (goal, violation, left the box) or not (kNotTerminal).
/// kViolationBetween: with IntegratorOptions::between on, the step met a constraint before
/// dt (dynamics/integrator.h); a violation, named apart. The values are outcome.npy's.
enum class Outcome { kGoal, kViolation, kLeftBox, kTimeout, kViolationBetween };
inline constexpr Outcome kNotTerminal = Outcome::kTimeout;

}  // namespace frdp::control
namespace frdp {
template <>
struct EnumNames<control::ControllerKind> {
  static constexpr std::string_view kWhat = "controller";
  static constexpr EnumName<control::ControllerKind> kTable[] = {
      {control::ControllerKind::kLookahead, "lookahead"},
      {control::ControllerKind::kTable, "table"},
      {control::ControllerKind::kTable, "nearest"}};
};
template <>
struct EnumNames<control::Outcome> {
  static constexpr std::string_view kWhat = "outcome";
  static constexpr EnumName<control::Outcome> kTable[] = {
      {control::Outcome::kGoal, "goal"},
      {control::Outcome::kViolation, "violation"},
      {control::Outcome::kLeftBox, "left_box"},
      {control::Outcome::kTimeout, "timeout"},
      {control::Outcome::kViolationBetween, "violation_between_samples"}};
};
}  // namespace frdp
namespace frdp::control {

/// What a successor is as the grid sees it (SPEC §2): left the box on a non-periodic axis,
/// violating, in the goal (violation wins), or not terminal. Wraps x in place.
Outcome SuccessorOutcome(const ContinuousModel& model, ModelWorkspace* ws, const Grid& grid,
                         double* x);
/// Value of a successor as the grid sees it: +1 in the goal, -1 violating or out of the box
/// (SuccessorOutcome), else the interpolated F(x'). Wraps x in place.
double SuccessorValue(const ContinuousModel& model, ModelWorkspace* ws, const Grid& grid,
                      const double* F, double* x, Outcome* terminal);

/// One step from x under u as the run's integrator options define it, up to classifying
/// its end: with the between-sample check on (the FlowIntegrator's options), a step that
/// meets a constraint before dt is kViolationBetween (`out` the state where it was found);
/// with held actions (IntegratorOptions::samples = K > 1) the samples before the end are
/// classified in order by SuccessorOutcome and the first terminal one is returned (`out`
/// that sample, wrapped). Otherwise kNotTerminal, with `out` = Φ(x, u), not yet classified.
/// `scratch` holds K · state_dim() values (unused when K = 1). The controller, the witness
/// search and its replay all step through this.
Outcome StepBeforeItsEnd(const ContinuousModel& model, ModelWorkspace* ws, const Grid& grid,
                         FlowIntegrator& flow, const double* x, const double* u, int samples,
                         double* scratch, double* out);

/// The node nearest x (clamped into the box; periodic axes wrap).
std::int64_t NearestNode(const Grid& grid, const double* x);

struct ControlStep {
  int action = 0;
  double value = 0;                 // V(x') of the chosen successor
  Outcome terminal = kNotTerminal;  // what the successor is
};

class Controller {
 public:
  /// F has grid.size() (or + 2) entries, policy grid.size() (may be null for lookahead).
  Controller(const ContinuousModel& model, const Grid& grid, const double* F,
             const std::int32_t* policy, ControllerKind kind, const IntegratorOptions& options);

  /// The action at x and its successor `next` (state_dim() entries, wrapped).
  ControlStep Act(const double* x, double* next);
  /// V(Φ(x, u_a)) for every action a (A integrations).
  void ActionValues(const double* x, double* values);

  ControllerKind kind() const { return kind_; }
  /// Whether steps are checked between samples (the options' BetweenSamples::on).
  bool between_samples() const { return between_; }
  std::int64_t integrations() const { return integrations_; }

 private:
  const ContinuousModel& model_;
  const Grid& grid_;
  const double* F_;
  const std::int32_t* policy_;
  ControllerKind kind_;
  FlowIntegrator flow_;
  std::unique_ptr<ModelWorkspace> ws_;
  std::vector<double> trial_;
  std::int64_t integrations_ = 0;
  bool between_;
  int samples_;               // held actions: samples checked per step (integrator.h)
  std::vector<double> held_;  // their states

  // V(Φ(x, u_a)) into *terminal and `out`, with the between-sample check.
  double StepValue(const double* x, int a, double* out, Outcome* terminal);
};

}  // namespace frdp::control
