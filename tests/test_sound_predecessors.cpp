// The sound bracket's invariant predecessor lists (src/sound/predecessors.h): against a
// brute-force reference (every pair's image, its cells by CellsMet), and the bracket they
// give against the explicit tables' (all four arrays, so the inner region's tie-breaks too),
// on ACC, ACC with a periodic drift-free axis (the seam path), the unicycle and bicycle maze
// model files and the quadrotor; where no axis is drift-free the explicit tables are used.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "dynamics/integrator.h"
#include "file_model_util.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "sound/bracket.h"
#include "sound/cell_image.h"
#include "sound/predecessors.h"
#include "sound_case.h"

namespace frdp {
namespace {

sound::Bracket Bracket(const SoundCase& s, TableStorage storage) {
  Progress quiet(false);
  return sound::SolveBracket(s.cont(), s.grid, *s.images, 0, quiet, storage);
}

// For every cell j: the pairs whose image meets it, by CellsMet on every pair's absolute
// image, in increasing pair order, are the pairs ForEach enumerates; the cells with such a
// one-step pair are ForEachSingleStepSource's.
void ExpectListsEnumerateTheMeetingPairs(const SoundCase& s) {
  const Grid& g = s.grid;
  const sound::CellImages& im = *s.images;
  const int A = im.num_moves(), n = g.dim();
  std::vector<std::vector<std::int64_t>> want(g.size());
  double lo[kMaxDim], hi[kMaxDim];
  for (std::int64_t c = 0; c < g.size(); ++c)
    for (int a = 0; a < A; ++a) {
      im.Image(c, a, lo, hi);
      if (!std::isfinite(lo[0])) continue;
      std::vector<std::int64_t> cells{0};
      for (int d = 0; d < n; ++d) {
        const sound::CellRange r = sound::CellsMet(g.axis(d), lo[d], hi[d]);
        std::vector<std::int64_t> next;
        for (std::int64_t base : cells)
          for (int k = 0; k < r.count(g.axis(d)); ++k) {
            const int jd = g.axis(d).periodic
                               ? ((r.j0 + k) % g.axis(d).n + g.axis(d).n) % g.axis(d).n
                               : r.j0 + k;
            next.push_back(base + jd * g.stride(d));
          }
        cells.swap(next);
      }
      for (std::int64_t j : cells) want[j].push_back(c * A + a);
    }
  const sound::RangeCache cache(g, im);
  ASSERT_TRUE(cache.offsets_exact());
  const sound::InvariantPredecessors lists(g, im, cache, 0);
  sound::InvariantPredecessors::Scratch scratch;
  std::vector<std::int64_t> got;
  std::int64_t pairs_met = 0;
  for (std::int64_t j = 0; j < g.size(); ++j) {
    got.clear();
    lists.ForEach(j, scratch, [&](std::int64_t c, const std::uint64_t* bits) {
      for (int a = 0; a < A; ++a)
        if (bits[a / 64] >> (a % 64) & 1) got.push_back(c * A + a);
    });
    ASSERT_EQ(got, want[j]) << "cell " << j;
    pairs_met += static_cast<std::int64_t>(got.size());
    std::set<std::int64_t> single_want, single_got;
    for (std::int64_t p : want[j])
      if (im.hold(static_cast<int>(p % A)) == 1) single_want.insert(p / A);
    lists.ForEachSingleStepSource(j, [&](std::int64_t c) { single_got.insert(c); });
    ASSERT_EQ(single_got, single_want) << "cell " << j;
  }
  EXPECT_GT(pairs_met, g.size());  // not vacuous: most cells are met by several images
  EXPECT_LT(lists.entries(), pairs_met);
}

// ACC's box with Δs periodic (the wrap path: sources across the seam, sorted per cell).
Grid AccPeriodic(int n_ds, int n_dv) {
  return Grid({{"ds", "m", -10, 10, n_ds, true}, {"dv", "m/s", -5, 5, n_dv}});
}

TEST(SoundPredecessors, AccListsHoldExactlyThePairsMeetingEachCell) {
  const Grid g({{"ds", "m", -10, 10, 81}, {"dv", "m/s", -5, 5, 41}});
  ExpectListsEnumerateTheMeetingPairs(MakeSoundCase("acc", &g));
}

TEST(SoundPredecessors, ListsAcrossAPeriodicDriftFreeAxisHoldExactlyThePairs) {
  const Grid g = AccPeriodic(60, 21);
  ExpectListsEnumerateTheMeetingPairs(MakeSoundCase("acc", &g, "", {"u_max=4"}));
}

TEST(SoundPredecessors, UnicycleAndQuadrotorListsHoldExactlyThePairs) {
  // Two drift-free axes, the periodic θ a key axis; the quadrotor's x and z drift-free.
  const Grid u(
      {{"x", "m", 0, 10, 21}, {"y", "m", 0, 10, 21}, {"theta", "rad", -M_PI, M_PI, 12, true}});
  ExpectListsEnumerateTheMeetingPairs(MakeSoundCase(Example("unicycle.toml"), &u));
  const Grid q({{"x", "m", -0.8, 0.8, 9},
                {"z", "m", -0.5, 0.5, 7},
                {"xdot", "m/s", -1, 1, 3},
                {"zdot", "m/s", -1, 1, 3},
                {"theta", "rad", -0.25, 0.25, 3},
                {"thetadot", "rad/s", -1.5, 1.5, 3}});
  ExpectListsEnumerateTheMeetingPairs(
      MakeSoundCase("quad-hover", &q, "", {"dT_levels=-0.005,0,0.005"}, 2));
}

// The invariant lists and the explicit tables give the same bracket, bit for bit.
void ExpectTheExplicitBracket(const SoundCase& s, std::int64_t min_inner) {
  const sound::Bracket inv = Bracket(s, TableStorage::kAuto);
  const sound::Bracket exp = Bracket(s, TableStorage::kExplicit);
  EXPECT_TRUE(inv.invariant);
  EXPECT_FALSE(exp.invariant);
  EXPECT_GE(inv.inner_cells, min_inner);
  EXPECT_EQ(inv.inner_steps, exp.inner_steps);
  EXPECT_EQ(inv.inner_action, exp.inner_action);
  EXPECT_EQ(inv.inner_hold, exp.inner_hold);
  EXPECT_EQ(inv.outer_steps, exp.outer_steps);
  EXPECT_EQ(inv.inner_layers, exp.inner_layers);
  EXPECT_EQ(inv.outer_layers, exp.outer_layers);
  EXPECT_LT(inv.predecessor_entries, exp.predecessor_entries);
}

TEST(SoundPredecessors, AccInvariantBracketIsTheExplicitOne) {
  ExpectTheExplicitBracket(MakeSoundCase("acc", nullptr, "acc-medium"), 50000);
  // A larger goal: more moves complete in the same layer, more tie-breaks.
  ExpectTheExplicitBracket(
      MakeSoundCase("acc", nullptr, "acc-coarse", {"goal_ds=0.3", "goal_dv=0.3"}), 100);
  const Grid g = AccPeriodic(120, 61);
  ExpectTheExplicitBracket(MakeSoundCase("acc", &g, "", {"u_max=4", "goal_ds=0.5", "goal_dv=0.5"}),
                           100);
}

TEST(SoundPredecessors, ModelFileAndQuadrotorInvariantBracketIsTheExplicitOne) {
  const Grid u(
      {{"x", "m", 0, 10, 31}, {"y", "m", 0, 10, 31}, {"theta", "rad", -M_PI, M_PI, 16, true}});
  ExpectTheExplicitBracket(MakeSoundCase(Example("unicycle.toml"), &u), 100);
  const Grid m(
      {{"x", "m", 0, 10, 31}, {"y", "m", 0, 10, 31}, {"theta", "rad", -M_PI, M_PI, 16, true}});
  ExpectTheExplicitBracket(MakeSoundCase(Example("bicycle_maze.toml"), &m), 10);
  const Grid q({{"x", "m", -0.8, 0.8, 17},
                {"z", "m", -0.5, 0.5, 11},
                {"xdot", "m/s", -1, 1, 5},
                {"zdot", "m/s", -1, 1, 5},
                {"theta", "rad", -0.25, 0.25, 5},
                {"thetadot", "rad/s", -1.5, 1.5, 5}});
  ExpectTheExplicitBracket(
      MakeSoundCase("quad-hover", &q, "", {"goal_r2=0.04", "dT_levels=-0.005,0,0.005"}, 2), 1);
}

// kToy with a damped p (p' = q − p/2): no axis is drift-free, so auto storage builds the
// explicit tables and invariant storage is refused, naming the grid.
TEST(SoundPredecessors, WithoutADriftFreeAxisTheExplicitTablesAreUsed) {
  const std::string path = testing::TempDir() + "/damped_toy.toml";
  std::ofstream(path) << Edit("p = \"q\"", "p = \"q - 0.5*p\"");
  const Grid g({{"p", "m", -1, 1, 21}, {"q", "m/s", -1, 1, 21}});
  const SoundCase s = MakeSoundCase(path, &g);
  EXPECT_EQ(s.images->num_keys(), g.size());
  const sound::Bracket b = Bracket(s, TableStorage::kAuto);
  EXPECT_FALSE(b.invariant);
  EXPECT_GT(b.inner_cells, 0);
  try {
    Bracket(s, TableStorage::kInvariant);
    FAIL() << "invariant storage accepted without a drift-free axis";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("no uniform drift-free axis"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace frdp
