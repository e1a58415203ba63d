#include "sound/bracket.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/memory.h"

namespace frdp::sound {
namespace {

enum CellFlag : std::uint8_t { kSafeAll = 1, kSafeMeets = 2, kGoalInside = 4, kGoalMeets = 8 };
enum PairFlag : std::uint8_t {
  kTubeSafe = 1,
  kImageInGoal = 2,
  kImageMeetsGoal = 4,
  kMayCover = 8
};
constexpr std::uint32_t kCoveredBit = 1u << 31;  // in a predecessor entry: I ∩ C_j ⊆ Goal

// The part of the image [lo, hi] in cell j lies in the goal (so j need not be won).
bool CoveredByGoal(const Grid& grid, const IntervalBounds& b, std::int64_t j, const double* lo,
                   const double* hi, double* jlo, double* jhi) {
  CellBox(grid, j, jlo, jhi);
  for (int d = 0; d < grid.dim(); ++d) {
    if (grid.axis(d).periodic) {  // the cell's copy nearest the image
      const double period = grid.axis(d).hi - grid.axis(d).lo;
      const double shift =
          period * std::round((0.5 * (lo[d] + hi[d]) - 0.5 * (jlo[d] + jhi[d])) / period);
      jlo[d] += shift;
      jhi[d] += shift;
    }
    jlo[d] = std::max(jlo[d], lo[d]);
    jhi[d] = std::min(jhi[d], hi[d]);
  }
  bool inside = false, meets = false;
  b.GoalEnclosure(jlo, jhi, &inside, &meets);
  return inside;
}

// Calls fn(cell) for every cell the box [lo, hi] meets; returns how many.
template <class Fn>
std::int64_t ForEachCellMet(const Grid& grid, const double* lo, const double* hi, Fn&& fn) {
  const int n = grid.dim();
  CellRange r[kMaxDim];
  int count[kMaxDim], k[kMaxDim];
  std::int64_t total = 1;
  for (int d = 0; d < n; ++d) {
    r[d] = CellsMet(grid.axis(d), lo[d], hi[d]);
    count[d] = r[d].count(grid.axis(d));
    if (count[d] == 0) return 0;
    total *= count[d];
    k[d] = 0;
  }
  for (std::int64_t t = 0; t < total; ++t) {
    std::int64_t cell = 0;
    for (int d = 0; d < n; ++d) {
      const int an = grid.axis(d).n;
      const int j = grid.axis(d).periodic ? (((r[d].j0 + k[d]) % an) + an) % an : r[d].j0 + k[d];
      cell += j * grid.stride(d);
    }
    fn(cell);
    for (int d = n - 1; d >= 0; --d) {  // odometer
      if (++k[d] < count[d]) break;
      k[d] = 0;
    }
  }
  return total;
}

bool AllAtMost(const std::vector<double>& v, double bound) {
  for (double x : v)
    if (!(x <= bound)) return false;
  return true;
}

// Layer-by-layer least fixed point: `frontier` holds the cells won at layer 0 and `next`
// those already won at layer 1; visit(j, layer, next) handles one won cell's predecessors.
template <class Visit>
int RunLayers(std::vector<std::int64_t> frontier, std::vector<std::int64_t> next, Visit&& visit) {
  int layer = 0;
  while (!frontier.empty()) {
    for (std::int64_t j : frontier) visit(j, layer, next);
    frontier.swap(next);
    next.clear();
    if (!frontier.empty()) ++layer;
  }
  return layer;
}

}  // namespace

double EstimateBracketBytes(const Grid& grid, int num_actions, std::int64_t max_cells_met) {
  const double cells = static_cast<double>(grid.size()), pairs = cells * num_actions;
  return cells * (3 * sizeof(std::int32_t) + 1 + sizeof(std::int64_t) * 2) +
         pairs * (2 * sizeof(std::uint32_t) + 1) +
         pairs * static_cast<double>(max_cells_met) * sizeof(std::uint32_t);
}

Bracket SolveBracket(const ContinuousModel& model, const Grid& grid, const CellImages& images,
                     std::uint64_t memory_limit, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const IntervalBounds& b = *model.interval_bounds();
  const int n = grid.dim(), A = images.num_moves();
  const int nh = model.num_constraints();
  const std::int64_t cells = grid.size(), pairs = cells * A;
  FRDP_THROW_UNLESS(pairs < kCoveredBit,
                    Str("grid '", grid.name(), "': ", cells, " cells x ", A,
                        " actions is too many (cell, action) pairs for --semantics sound "
                        "(at most 2^31 - 1)"));
  RequireMemory(Str("the sound bracket's cell and pair arrays on grid '", grid.name(), "'"),
                cells * (3 * 4.0 + 1 + 16) + pairs * 9.0, memory_limit);
  std::vector<std::uint8_t> cflag(cells, 0), pflag(pairs, 0);
  std::vector<std::uint32_t> remaining(pairs, 0);  // cells met by the image, not covered or won
  std::vector<std::uint32_t> met(pairs, 0);        // cells met by the image
  std::vector<std::int64_t> offset(cells + 1, 0);  // CSR offsets of the predecessor table
  Bracket out;

  progress.Begin("cell and tube checks", cells);
#pragma omp parallel
  {
    std::vector<double> lo(n), hi(n), hlo(nh), hhi(nh), jlo(n), jhi(n);
#pragma omp for schedule(static)
    for (std::int64_t c = 0; c < cells; ++c) {
      bool in = false, meets = false;
      CellBox(grid, c, lo.data(), hi.data());
      b.ConstraintEnclosure(lo.data(), hi.data(), hlo.data(), hhi.data());
      b.GoalEnclosure(lo.data(), hi.data(), &in, &meets);
      const bool safe_all = AllAtMost(hhi, 0), safe_meets = AllAtMost(hlo, 0);
      cflag[c] = (safe_all ? kSafeAll : 0) | (safe_meets ? kSafeMeets : 0) |
                 (in ? kGoalInside : 0) | (meets ? kGoalMeets : 0);
      for (int a = 0; a < A; ++a) {
        const std::int64_t p = c * A + a;
        std::uint8_t f = 0;
        images.Tube(c, a, lo.data(), hi.data());
        if (!std::isfinite(lo[0])) continue;  // a long hold without an enclosure: not offered
        bool tube_in_box = true;
        for (int d = 0; d < n; ++d) {
          const Axis& ax = grid.axis(d);
          tube_in_box = tube_in_box && (ax.periodic || (ax.lo <= lo[d] && hi[d] <= ax.hi));
        }
        b.ConstraintEnclosure(lo.data(), hi.data(), hlo.data(), hhi.data());
        if (tube_in_box && AllAtMost(hhi, 0)) f |= kTubeSafe;
        images.Image(c, a, lo.data(), hi.data());
        b.GoalEnclosure(lo.data(), hi.data(), &in, &meets);
        b.ConstraintEnclosure(lo.data(), hi.data(), hlo.data(), hhi.data());
        if ((f & kTubeSafe) && in) f |= kImageInGoal;
        if (meets && AllAtMost(hlo, 0)) f |= kImageMeetsGoal;
        if ((f & kTubeSafe) && meets) f |= kMayCover;
        pflag[p] = f;
        std::uint32_t uncovered = 0;
        met[p] = static_cast<std::uint32_t>(
            ForEachCellMet(grid, lo.data(), hi.data(), [&](std::int64_t j) {
#pragma omp atomic
              ++offset[j + 1];
              if (!((f & kMayCover) &&
                    CoveredByGoal(grid, b, j, lo.data(), hi.data(), jlo.data(), jhi.data())))
                ++uncovered;
            }));
        remaining[p] = uncovered;
      }
    }
  }
  progress.End();
  auto lap = [t = std::chrono::steady_clock::now()]() mutable {
    const double s = SecondsSince(t);
    t = std::chrono::steady_clock::now();
    return s;
  };
  out.checks_seconds = SecondsSince(start);

  // The predecessor table, CSR: pred[offset[j] .. offset[j+1]) are the pairs meeting cell j.
  double entries = 0;
  for (std::uint32_t r : met) entries += r;
  RequireMemory(Str("the sound bracket's predecessor table on grid '", grid.name(), "'"),
                entries * 4 + (cells + 1) * 8.0, memory_limit);
  out.predecessor_entries = static_cast<std::int64_t>(entries);
  std::vector<std::uint32_t> pred(static_cast<std::size_t>(entries));
  {
    for (std::int64_t j = 0; j < cells; ++j) offset[j + 1] += offset[j];
    std::vector<std::int64_t> fill(offset.begin(), offset.end() - 1);
    std::vector<double> lo(n), hi(n), jlo(n), jhi(n);
    for (std::int64_t p = 0; p < pairs; ++p) {  // serial, so every list is in pair order
      if (met[p] == 0) continue;
      images.Image(p / A, static_cast<int>(p % A), lo.data(), hi.data());
      ForEachCellMet(grid, lo.data(), hi.data(), [&](std::int64_t j) {
        const bool covered =
            (pflag[p] & kMayCover) &&
            CoveredByGoal(grid, b, j, lo.data(), hi.data(), jlo.data(), jhi.data());
        pred[fill[j]++] = static_cast<std::uint32_t>(p) | (covered ? kCoveredBit : 0);
      });
    }
  }

  out.table_seconds = lap();

  // Inner region, by increasing N (Dijkstra with a bucket per N): a move completes when its
  // last uncovered cell is won, with N = hold + that cell's N (the largest, as cells are won
  // in order); a cell keeps the first, least, N it is offered.
  out.inner_steps.assign(cells, -1);
  out.inner_action.assign(cells, -1);
  out.inner_hold.assign(cells, 0);
  std::vector<std::vector<std::pair<std::int64_t, int>>> bucket(1);
  auto offer = [&](std::int64_t c, int steps, int move) {
    if (bucket.size() <= static_cast<std::size_t>(steps)) bucket.resize(steps + 1);
    bucket[steps].push_back({c, move});
  };
  for (std::int64_t c = 0; c < cells; ++c) {
    if (!(cflag[c] & kSafeAll)) continue;
    if (cflag[c] & kGoalInside) {
      offer(c, 0, -1);
      continue;
    }
    for (int a = 0; a < A; ++a)
      if ((pflag[c * A + a] & kImageInGoal) ||
          ((pflag[c * A + a] & kTubeSafe) && remaining[c * A + a] == 0))
        offer(c, images.hold(a), a);
  }
  for (std::size_t steps = 0; steps < bucket.size(); ++steps) {
    for (std::size_t q = 0; q < bucket[steps].size(); ++q) {
      const auto [j, move] = bucket[steps][q];
      if (out.inner_steps[j] >= 0) continue;
      out.inner_steps[j] = static_cast<std::int32_t>(steps);
      out.inner_layers = static_cast<int>(steps);
      if (move >= 0) {
        out.inner_action[j] = images.action(move);
        out.inner_hold[j] = images.hold(move);
      }
      for (std::int64_t k = offset[j]; k < offset[j + 1]; ++k) {
        if (pred[k] & kCoveredBit) continue;
        const std::uint32_t p = pred[k];
        if (!(pflag[p] & kTubeSafe) || --remaining[p] != 0) continue;
        const std::int64_t c = p / A;
        if (out.inner_steps[c] < 0 && (cflag[c] & kSafeAll))
          offer(c, static_cast<int>(steps) + images.hold(static_cast<int>(p % A)), p % A);
      }
    }
    std::vector<std::pair<std::int64_t, int>>().swap(bucket[steps]);
  }

  out.inner_seconds = lap();

  // Outer region.
  out.outer_steps.assign(cells, -1);
  std::vector<std::int64_t> frontier, next;
  for (std::int64_t c = 0; c < cells; ++c) {
    if (!(cflag[c] & kSafeMeets)) continue;
    if (cflag[c] & kGoalMeets) {
      out.outer_steps[c] = 0;
      frontier.push_back(c);
      continue;
    }
    for (int a = 0; a < A; a += images.num_holds())
      if (pflag[c * A + a] & kImageMeetsGoal) {
        out.outer_steps[c] = 1;
        next.push_back(c);
        break;
      }
  }
  out.outer_layers = RunLayers(frontier, next, [&](std::int64_t j, int layer, auto& won) {
    for (std::int64_t k = offset[j]; k < offset[j + 1]; ++k) {
      const std::uint32_t p = pred[k] & ~kCoveredBit;
      if (images.hold(static_cast<int>(p % A)) != 1) continue;  // O is over single steps
      const std::int64_t c = p / A;
      if (out.outer_steps[c] >= 0 || !(cflag[c] & kSafeMeets)) continue;
      out.outer_steps[c] = layer + 1;
      won.push_back(c);
    }
  });

  out.outer_seconds = lap();
  for (std::int64_t c = 0; c < cells; ++c) {
    const double v = CellVolume(grid, c);
    if (out.inner_steps[c] >= 0) {
      ++out.inner_cells;
      out.inner_volume += v;
    }
    if (out.outer_steps[c] >= 0) {
      ++out.outer_cells;
      out.outer_volume += v;
    }
  }
  out.seconds = SecondsSince(start);
  return out;
}

}  // namespace frdp::sound
