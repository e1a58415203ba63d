// The successor table's storage: explicit tables from their parts, the free nodes, node
// kinds and pair classes as runs (dynamics/row_runs.h), stencils read back. The builders are
// in successors.cpp.
#include <algorithm>
#include <array>

#include "common/error.h"
#include "common/memory.h"
#include "dynamics/successors.h"

namespace frdp {

SuccessorTable SuccessorTable::Explicit(std::vector<NodeKind> kind, int num_actions, int K,
                                        std::vector<std::int32_t> idx, std::vector<double> w,
                                        std::vector<double> reward) {
  SuccessorTable t;
  t.layout_.num_nodes = static_cast<std::int64_t>(kind.size());
  t.layout_.num_actions = num_actions;
  t.layout_.K = K;
  t.layout_.rewards = !reward.empty();
  const std::int64_t entries = t.layout_.pairs() * K;
  FRDP_ASSERT(static_cast<std::int64_t>(idx.size()) == entries &&
              static_cast<std::int64_t>(w.size()) == entries);
  FRDP_ASSERT(reward.empty() || static_cast<std::int64_t>(reward.size()) == t.layout_.pairs());
  t.kind_ = std::move(kind);
  t.ListFreeNodes();
  t.idx_ = std::move(idx);
  t.w_ = std::move(w);
  t.reward_ = std::move(reward);
  return t;
}

void SuccessorTable::ListFreeNodes() {
  // A slab lists the nodes of its owned columns only (layout_.Owned).
  free_nodes_ = FreeNodes(
      num_nodes(), [&](std::int64_t i) { return kind_[i] == NodeKind::kFree && layout_.Owned(i); });
}

std::int64_t SuccessorTable::count(NodeKind k) const {
  std::int64_t n = 0;
  if (!runs_) {
    for (NodeKind ki : kind_) n += ki == k;
    return n;
  }
  std::int64_t terminal = 0;
  for (std::int64_t j = 0; j < kind_runs_.runs(); ++j) {
    const std::int64_t len = kind_runs_.end[j] - kind_runs_.begin[j];
    terminal += len;
    if (kind_runs_.code[j] == static_cast<std::uint8_t>(k)) n += len;
  }
  return k == NodeKind::kFree ? num_nodes() - terminal : n;
}

std::vector<double> SuccessorTable::InitialValues() const {
  std::vector<double> v(num_nodes() + 2, 0.0);
  if (runs_) {
    const std::int64_t S = layout_.sub_size;
    for (std::int64_t s = 0; s < S; ++s)
      for (std::int32_t j = kind_runs_.ptr[s]; j < kind_runs_.ptr[s + 1]; ++j)
        for (std::int64_t r = kind_runs_.begin[j]; r < kind_runs_.end[j]; ++r)
          v[r * S + s] =
              kind_runs_.code[j] == static_cast<std::uint8_t>(NodeKind::kGoal) ? 1.0 : -1.0;
  }
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(kind_.size()); ++i) {
    if (kind_[i] == NodeKind::kGoal) v[i] = 1.0;
    if (kind_[i] == NodeKind::kViolation) v[i] = -1.0;
  }
  v[goal_sink()] = 1.0;
  v[violation_sink()] = -1.0;
  return v;
}

void SuccessorTable::EncodeRuns() {
  FRDP_ASSERT(layout_.RowsLead() && !runs_);
  const std::int64_t S = layout_.sub_size, R = layout_.rows();
  const int A = num_actions();
  const double values = 16.0 * double(num_nodes());  // the solve's value arrays to come
  // Runs beyond the budget exceed the estimate printed before the table was built by 9
  // bytes each: that, and the value arrays still to come, must fit in what is left.
  // The excess is recorded, so that the run's memory estimate can be revised by it
  // (analysis/problem.cpp prints the revision; result.json's memory_estimate_bytes has it).
  auto within = [this, values](const char* what, double budget) {
    return [this, values, what, budget](std::int64_t runs) {
      const double excess = 9.0 * (double(runs) - budget);
      if (excess > 0) {
        RequireMemory(Str("the successor table's ", what, " (", runs,
                          " runs, beyond the budget of ", budget, ") and the value arrays"),
                      excess + values, 0);
        stats_.runs_beyond_budget_bytes += excess;
      }
    };
  };
  class_runs_ = ScanRowRuns(
      S, R, A,
      [&](std::int64_t s, std::int64_t r, std::uint8_t* c) {
        for (int a = 0; a < A; ++a) c[a] = static_cast<std::uint8_t>(StoredClass(r * S + s, a));
      },
      within("sink runs", layout_.SinkRunBudget() * double(S) * A));
  kind_runs_ = ScanRowRuns(
      S, R, 1,
      [&](std::int64_t s, std::int64_t r, std::uint8_t* c) {
        c[0] = static_cast<std::uint8_t>(kind_[r * S + s]);
      },
      within("terminal runs", layout_.TerminalRunBudget() * double(S)));
  runs_ = true;
  std::vector<std::uint8_t>().swap(pair_class_);
  std::vector<NodeKind>().swap(kind_);
}

void SuccessorTable::PairStencil(std::int64_t node, int a, std::int32_t* idx_out,
                                 double* w_out) const {
  const int K = stencil_size();
  const std::int64_t sub = SubNode(node);
  const StencilView v = View(node, sub, a);
  if (v.cls == PairClass::kGoal || v.cls == PairClass::kViolation) {
    std::fill(idx_out, idx_out + K, v.cls == PairClass::kGoal ? goal_sink() : violation_sink());
    std::fill(w_out, w_out + K, 0.0);
    w_out[0] = 1.0;
    return;
  }
  const StencilView s = v.cls == PairClass::kWraps ? SubStencil(sub, a) : v;
  if (v.cls == PairClass::kWraps) {
    WrappedIndices(node, sub, a, idx_out);
  } else {
    for (int k = 0; k < K; ++k) idx_out[k] = static_cast<std::int32_t>(v.base + v.idx[k]);
  }
  std::copy(s.w, s.w + K, w_out);
}

std::int64_t SuccessorTable::SubNodeScattered(std::int64_t node) const {
  std::int64_t s = 0;
  for (const TableLayout::SubAxis& ax : layout_.sub_axes)
    s += (node / ax.stride) % ax.n * ax.sub_stride;
  return s;
}

void SuccessorTable::WrappedIndices(std::int64_t node, std::int64_t sub, int a,
                                    std::int32_t* idx_out) const {
  const std::vector<TableLayout::WrapAxis>& wrap = layout_.wrap_axes;
  const int P = static_cast<int>(wrap.size());
  std::array<std::int32_t, kMaxDim> m;
  for (int p = 0; p < P; ++p) m[p] = static_cast<std::int32_t>(node / wrap[p].stride % wrap[p].n);
  const std::int64_t e = SubEntry(sub, a);
  const std::int32_t* step = &wrap_step_[e * P];
  for (int k = 0; k < stencil_size(); ++k) {
    std::int64_t j = node + idx_[e + k];
    for (int p = 0; p < P; ++p)
      if (m[p] + step[k * P + p] >= wrap[p].n) j -= wrap[p].stride * wrap[p].n;
    idx_out[k] = static_cast<std::int32_t>(j);
  }
}

}  // namespace frdp
