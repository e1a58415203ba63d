// verify's `stencils` check (verify/checks.cpp, CheckStencils): every stored successor of a
// free node is a distribution over the value array, which makes D* and D^π γ-contractions.
// A planted table with bad pairs of each kind is caught pair by pair; a built table (ACC,
// translation invariant) passes with rounding-level sums.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <vector>

#include "common/progress.h"
#include "dynamics/successors.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "verify/verify.h"

namespace frdp::verify {
namespace {

// Four free nodes, two actions, K = 2: node i, action a reaches i + 1 (node 3: the goal sink)
// with weight 1/2 and itself with 1/2, except the pairs planted below.
SuccessorTable Planted(bool bad) {
  const int n = 4, A = 2, K = 2;
  const std::int32_t goal = n;
  std::vector<std::int32_t> idx;
  std::vector<double> w;
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < A; ++a) {
      idx.insert(idx.end(), {i + 1 < n ? i + 1 : goal, i});
      w.insert(w.end(), {0.5, 0.5});
    }
  if (bad) {
    idx[(0 * A + 1) * K + 0] = n + 2;  // node 0, action 1: past the violation sink
    w[(1 * A + 0) * K + 1] = -0.25;    // node 1, action 0: a negative weight...
    w[(1 * A + 0) * K + 0] = 1.25;     // ...summing to 1
    w[(2 * A + 1) * K + 0] = 0.4;      // node 2, action 1: sums to 0.9
    w[(3 * A + 0) * K + 1] = std::numeric_limits<double>::quiet_NaN();  // node 3, action 0
  }
  return SuccessorTable::Explicit(std::vector<NodeKind>(n, NodeKind::kFree), A, K, std::move(idx),
                                  std::move(w));
}

TEST(CheckStencils, CountsEachKindOfBadPairOnAPlantedTable) {
  const StencilCheck good = CheckStencils(Planted(false));
  EXPECT_EQ(good.pairs, 8);
  EXPECT_EQ(good.bad_index + good.bad_weight + good.bad_sum, 0);
  EXPECT_EQ(good.max_sum_error, 0.0);
  EXPECT_EQ(good.worst_node, -1);

  const StencilCheck c = CheckStencils(Planted(true));
  EXPECT_EQ(c.pairs, 8);
  EXPECT_EQ(c.bad_index, 1);
  EXPECT_EQ(c.bad_weight, 2);  // the negative weight and the NaN
  EXPECT_EQ(c.bad_sum, 2);     // 0.9, and the NaN's sum
  EXPECT_EQ(c.worst_node, 0);
  EXPECT_GE(c.max_sum_error, 0.1 - 1e-15);
}

TEST(CheckStencils, PassesOnAccCoarsesInvariantTableWithinRounding) {
  const auto model = MakeModel("acc", FindModel("acc").defaults());
  const auto& acc = dynamic_cast<const ContinuousModel&>(*model);
  Progress quiet(false);
  const SuccessorTable t = BuildSuccessors(acc, LoadGrid("acc-coarse", *model), {}, quiet);
  ASSERT_TRUE(t.invariant());
  const StencilCheck c = CheckStencils(t);
  EXPECT_EQ(c.pairs, t.free_nodes().size() * t.num_actions());
  EXPECT_EQ(c.bad_index + c.bad_weight + c.bad_sum, 0);
  EXPECT_LE(c.max_sum_error, 4.0 * t.stencil_size() * DBL_EPSILON);
}

}  // namespace
}  // namespace frdp::verify
