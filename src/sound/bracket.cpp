#include "sound/bracket.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <memory>

#include "common/error.h"
#include "common/memory.h"
#include "sound/predecessors.h"

namespace frdp::sound {
namespace {

enum CellFlag : std::uint8_t {
  kSafeAll = 1,
  kSafeMeets = 2,
  kGoalInside = 4,
  kGoalMeets = 8,
  kAnyCover = 16  // the cell has an inner pair with kMayCover
};
enum PairFlag : std::uint8_t {
  kTubeSafe = 1,
  kImageInGoal = 2,
  kImageMeetsGoal = 4,
  kMayCover = 8,
  kInner = 16  // a pair whose completion can win its cell (see the inner table below)
};
constexpr std::int64_t kMaxPairs = std::int64_t{1} << 31;  // pairs are stored as uint32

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

// Contiguous chunks of cells (a few per thread, handed out dynamically), fixed before the
// first pass and kept for the fill passes: each chunk counts its entries per target cell,
// then writes them into its own slice of every list, so the lists come out in pair order
// (the order a serial fill gives) from a parallel fill.
constexpr int kChunksPerThread = 4;
struct Chunks {
  int count;
  std::int64_t cells;
  std::int64_t begin(int t) const { return cells * t / count; }
};

// A predecessor table in CSR form: entry[offset[j] .. offset[j+1]) are the pairs, in
// increasing order, whose image meets cell j (of those the table is built for).
struct PredecessorTable {
  std::vector<std::int64_t> offset;
  std::unique_ptr<std::uint32_t[]> entry;  // not zeroed: every slot is written
};

// Turns per-chunk counts (count[t * cells + j]) into the CSR offsets, and each count into
// the chunk's first slot in list j relative to offset[j]. Returns the number of entries.
std::int64_t PlanTable(const Chunks& chunks, std::vector<std::uint32_t>& count,
                       std::vector<std::int64_t>& offset) {
  const std::int64_t cells = chunks.cells;
  offset.assign(cells + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t j = 0; j < cells; ++j) {
    std::uint32_t run = 0;
    for (int t = 0; t < chunks.count; ++t) {
      const std::uint32_t k = count[static_cast<std::size_t>(t) * cells + j];
      count[static_cast<std::size_t>(t) * cells + j] = run;
      run += k;
    }
    offset[j + 1] = run;
  }
  for (std::int64_t j = 0; j < cells; ++j) offset[j + 1] += offset[j];
  return offset[cells];
}

// Per pair of one cell: the absolute image and tube boxes from the node's coordinates, and
// the cells the image meets.
struct CellBoxes {
  CellBoxes(const CellImages& images, const Grid& grid, const RangeCache& cache)
      : images(images), grid(grid), cache(cache), n(grid.dim()) {}
  const CellImages& images;
  const Grid& grid;
  const RangeCache& cache;
  int n;
  double x[kMaxDim] = {};
  int m[kMaxDim] = {};
  const double* rel = nullptr;
  std::int64_t key = 0;
  void Load(std::int64_t c) {
    grid.Multi(c, m);
    for (int d = 0; d < n; ++d) x[d] = grid.axis(d).node(m[d]);
    rel = images.RelativeBoxes(c);
    key = images.Key(c);
  }
  // part 0: image, part 1: tube (as CellImages::Image and Tube).
  void Box(int a, int part, double* lo, double* hi) const {
    const double* r = rel + static_cast<std::size_t>(a) * 4 * n + part * 2 * n;
    for (int d = 0; d < n; ++d) {
      lo[d] = x[d] + r[d];
      hi[d] = x[d] + r[n + d];
    }
  }
  // The cells the image [lo, hi] of move a meets on axis d: cached off the drift-free axes,
  // the node's offset range on them where the offsets are exact (the same range: checked).
  CellRange Range(const CellRange* cached, int d, const double* lo, const double* hi) const {
    if (!cached) return CellsMet(grid.axis(d), lo[d], hi[d]);
    if (!images.drift_free(d)) return cached[d];
    if (!cache.offsets_exact()) return CellsMet(grid.axis(d), lo[d], hi[d]);
    const Axis& ax = grid.axis(d);
    CellRange r{m[d] + cached[d].j0, m[d] + cached[d].j1};
    if (!ax.periodic) {
      r.j0 = std::max(r.j0, 0);
      r.j1 = std::min(r.j1, ax.n - 1);
    }
    return r;
  }
  // The number of cells ForEachCell visits.
  std::int64_t CountCells(int a, const double* lo, const double* hi) const {
    const CellRange* cached = cache.empty() ? nullptr : cache.Ranges(key, a);
    std::int64_t count = 1;
    for (int d = 0; d < n; ++d) count *= Range(cached, d, lo, hi).count(grid.axis(d));
    return count;
  }
  // Calls fn(cell) for every cell the image [lo, hi] of move a meets (odometer over the axes, the last fastest).
  template <class Fn>
  void ForEachCell(int a, const double* lo, const double* hi, Fn&& fn) const {
    CellRange r[kMaxDim];
    int count[kMaxDim], k[kMaxDim];
    const CellRange* cached = cache.empty() ? nullptr : cache.Ranges(key, a);
    for (int d = 0; d < n; ++d) {
      r[d] = Range(cached, d, lo, hi);
      count[d] = r[d].count(grid.axis(d));
      if (count[d] == 0) return;
      k[d] = 0;
    }
    auto offset = [&](int d, int kk) {
      const Axis& ax = grid.axis(d);
      const int j = ax.periodic ? ((r[d].j0 + kk) % ax.n + ax.n) % ax.n : r[d].j0 + kk;
      return j * grid.stride(d);
    };
    const int last = n - 1;
    std::int64_t part[kMaxDim + 1];  // part[d]: the offsets of axes < d
    part[0] = 0;
    for (int d = 0; d < last; ++d) part[d + 1] = part[d] + offset(d, 0);
    const bool plain = !grid.axis(last).periodic;
    const std::int64_t stride = grid.stride(last);
    while (true) {
      if (plain) {
        const std::int64_t b = part[last] + r[last].j0 * stride;
        for (int kk = 0; kk < count[last]; ++kk) fn(b + kk * stride);
      } else {
        for (int kk = 0; kk < count[last]; ++kk) fn(part[last] + offset(last, kk));
      }
      int d = last - 1;
      for (; d >= 0; --d) {
        if (++k[d] < count[d]) break;
        k[d] = 0;
      }
      if (d < 0) return;
      for (int e = d; e < last; ++e) part[e + 1] = part[e] + offset(e, k[e]);
    }
  }
};

// Bytes of a pair's counter of cells met: the narrowest unsigned type whose maximum exceeds
// max_cells_met (SolveBracket picks the same).
int CounterBytes(std::int64_t max_cells_met) {
  return max_cells_met < 0xff ? 1 : max_cells_met < 0xffff ? 2 : 4;
}

}  // namespace

double EstimateBracketBytes(const Grid& grid, const CellImages& images, bool invariant) {
  const double cells = static_cast<double>(grid.size()), pairs = cells * images.num_moves();
  const double chunks = kChunksPerThread * std::max(1, omp_get_max_threads());
  // Cell arrays (four results, flags, the least offer), pair arrays (counter, flags), the
  // inner region's offers (at most num_holds() per cell, 8 bytes, vectors at most twice
  // their size) and the outer region's two layers (8 bytes a cell, vectors at most twice their
  // size), the range cache.
  const double common = cells * (4 * 4 + 1 + 4) + pairs * (CounterBytes(images.max_cells_met()) + 1) +
                        cells * images.num_holds() * 16 + cells * 32 +
                        RangeCache::EstimateBytes(grid, images);
  if (invariant) return common + InvariantPredecessors::EstimateBytes(grid, images);
  // Explicit: the per-chunk counts of both tables, their offsets, and the tables (every pair
  // meeting max_cells_met() cells bounds the entries of both together).
  return common + 2 * chunks * cells * sizeof(std::uint32_t) + 2 * (cells + 1) * 8 +
         pairs * static_cast<double>(images.max_cells_met()) * sizeof(std::uint32_t);
}

namespace {

// SolveBracket with the pairs' counters of type Counter.
template <class Counter>
Bracket SolveBracketWith(const ContinuousModel& model, const Grid& grid, const CellImages& images,
                         std::uint64_t memory_limit, Progress& progress, TableStorage storage) {
  const auto start = std::chrono::steady_clock::now();
  Bracket out;
  // Wall seconds since the last lap; the process's CPU seconds (all threads) go to *cpu.
  auto lap = [t = start, c0 = std::clock()](double* cpu) mutable {
    const double s = SecondsSince(t);
    t = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    *cpu = static_cast<double>(c1 - c0) / CLOCKS_PER_SEC;
    c0 = c1;
    return s;
  };
  const IntervalBounds& b = *model.interval_bounds();
  const int n = grid.dim(), A = images.num_moves();
  const int nh = model.num_constraints();
  const std::int64_t cells = grid.size(), pairs = cells * A;
  FRDP_THROW_UNLESS(pairs < kMaxPairs,
                    Str("grid '", grid.name(), "': ", cells, " cells x ", A,
                        " actions is too many (cell, action) pairs for --semantics sound "
                        "(at most 2^31 - 1)"));
  const Chunks chunks{kChunksPerThread * std::max(1, omp_get_max_threads()), cells};
  RequireMemory(Str("the sound bracket's range cache on grid '", grid.name(), "'"),
                RangeCache::EstimateBytes(grid, images), memory_limit);
  const RangeCache cache(grid, images);
  const bool invariant = storage != TableStorage::kExplicit && cache.offsets_exact();
  FRDP_THROW_UNLESS(
      invariant || storage != TableStorage::kInvariant,
      Str("--table-storage invariant: the sound bracket on grid '", grid.name(), "' has ",
          cache.empty() ? "no uniform drift-free axis"
                        : "images whose cell ranges on a drift-free axis are not the same "
                          "offsets at every node (an image edge on a cell face)",
          "; use auto or explicit"));
  RequireMemory(Str("the sound bracket's cell and pair arrays on grid '", grid.name(), "'"),
                cells * (4 * 4 + 1 + 4) + pairs * (1.0 + sizeof(Counter)) + cells * images.num_holds() * 16.0 +
                    cells * 32.0 + (invariant ? 0.0 : 2.0 * chunks.count * cells * 4),
                memory_limit);
  std::vector<std::uint8_t> cflag(cells, 0), pflag(pairs, 0);
  // Cells met by an inner pair's image, not covered or won. In the invariant path every
  // pair meeting a won cell is decremented; the others start at kNever, which their at most
  // max_cells_met() < kNever decrements never bring to 0.
  constexpr Counter kNever = std::numeric_limits<Counter>::max();
  std::vector<Counter> remaining(pairs, invariant ? kNever : 0);
  // Entries per (chunk, target cell) of the two explicit tables. The inner table holds the
  // tube-safe pairs of wholly safe cells whose image is not inside the goal (kInner: the only
  // pairs whose completion can win a cell), with the cells they meet outside the goal. The
  // outer fixed point (single steps of the cells meeting the safe set and not won at M ≤ 1)
  // scans the inner table's single steps and a small extra table with the rest of them: the
  // single steps that are not inner pairs, and the inner pairs' cells inside the goal.
  // The invariant lists (sound/predecessors.h) hold every pair's cells; these checks are
  // made as they are enumerated.
  const std::size_t count_size = invariant ? 0 : static_cast<std::size_t>(chunks.count) * cells;
  std::vector<std::uint32_t> inner_count(count_size, 0), outer_count(count_size, 0);
  auto outer_base = [&](std::int64_t c) {  // meets the safe set and M ≤ 1, or not in O at all
    if (!(cflag[c] & kSafeMeets) || (cflag[c] & kGoalMeets)) return true;
    for (int a = 0; a < A; a += images.num_holds())
      if (pflag[c * A + a] & kImageMeetsGoal) return true;
    return false;
  };
  // The entries of cell c's pairs in increasing pair order: inner(j, p) for the inner
  // table, extra(j, p) for the outer one's extra table (the flags of c are set).
  auto entries_of = [&](std::int64_t c, CellBoxes& boxes, auto&& inner, auto&& extra) {
    double lo[kMaxDim], hi[kMaxDim], jlo[kMaxDim], jhi[kMaxDim];
    const bool outer = !outer_base(c);
    boxes.Load(c);
    for (int a = 0; a < A; ++a) {
      const std::int64_t p = c * A + a;
      const std::uint8_t f = pflag[p];
      const bool in_pair = f & kInner, single = outer && images.hold(a) == 1;
      if (!in_pair && !single) continue;
      boxes.Box(a, 0, lo, hi);
      if (!std::isfinite(lo[0])) continue;
      boxes.ForEachCell(a, lo, hi, [&](std::int64_t j) {
        if (in_pair && !((f & kMayCover) && CoveredByGoal(grid, b, j, lo, hi, jlo, jhi)))
          inner(j, p);
        else if (single)
          extra(j, p);
      });
    }
  };
  progress.Begin("cell and tube checks", cells);
#pragma omp parallel
  {
    std::vector<double> lo(n), hi(n), hlo(nh), hhi(nh);
    double jlo[kMaxDim], jhi[kMaxDim];
    CellBoxes boxes(images, grid, cache);
#pragma omp for schedule(dynamic, 1)
    for (int t = 0; t < chunks.count; ++t) {
      std::uint32_t* icount = invariant ? nullptr : &inner_count[static_cast<std::size_t>(t) * cells];
      std::uint32_t* ocount = invariant ? nullptr : &outer_count[static_cast<std::size_t>(t) * cells];
      for (std::int64_t c = chunks.begin(t); c < chunks.begin(t + 1); ++c) {
        bool in = false, meets = false;
        CellBox(grid, c, lo.data(), hi.data());
        b.ConstraintEnclosure(lo.data(), hi.data(), hlo.data(), hhi.data());
        b.GoalEnclosure(lo.data(), hi.data(), &in, &meets);
        const bool safe_all = AllAtMost(hhi, 0), safe_meets = AllAtMost(hlo, 0);
        cflag[c] = (safe_all ? kSafeAll : 0) | (safe_meets ? kSafeMeets : 0) |
                   (in ? kGoalInside : 0) | (meets ? kGoalMeets : 0);
        boxes.Load(c);
        for (int a = 0; a < A; ++a) {
          std::uint8_t f = 0;
          boxes.Box(a, 1, lo.data(), hi.data());
          if (!std::isfinite(lo[0])) continue;  // a long hold without an enclosure: not offered
          bool tube_in_box = true;
          for (int d = 0; d < n; ++d) {
            const Axis& ax = grid.axis(d);
            tube_in_box = tube_in_box && (ax.periodic || (ax.lo <= lo[d] && hi[d] <= ax.hi));
          }
          b.ConstraintEnclosure(lo.data(), hi.data(), hlo.data(), hhi.data());
          if (tube_in_box && AllAtMost(hhi, 0)) f |= kTubeSafe;
          boxes.Box(a, 0, lo.data(), hi.data());
          b.GoalEnclosure(lo.data(), hi.data(), &in, &meets);
          if ((f & kTubeSafe) && in) f |= kImageInGoal;
          if (meets && images.hold(a) == 1) {  // (read by outer_base, for one-step moves)
            b.ConstraintEnclosure(lo.data(), hi.data(), hlo.data(), hhi.data());
            if (AllAtMost(hlo, 0)) f |= kImageMeetsGoal;
          }
          if ((f & kTubeSafe) && meets) f |= kMayCover;
          if (safe_all && (f & kTubeSafe) && !(f & kImageInGoal)) f |= kInner;
          pflag[c * A + a] = f;
          if (!invariant || !(f & kInner)) continue;
          // The invariant path's counter: the cells the image meets outside the goal.
          const std::int64_t p = c * A + a;
          if (!(f & kMayCover)) {
            const std::int64_t met = boxes.CountCells(a, lo.data(), hi.data());
            FRDP_ASSERT(met <= images.max_cells_met());  // so that kNever is never reached
            remaining[p] = static_cast<Counter>(met);
            continue;
          }
          cflag[c] |= kAnyCover;
          remaining[p] = 0;
          boxes.ForEachCell(a, lo.data(), hi.data(), [&](std::int64_t j) {
            remaining[p] += !CoveredByGoal(grid, b, j, lo.data(), hi.data(), jlo, jhi);
          });
        }
        // remaining (read for inner pairs only): the cells met outside the goal.
        if (invariant) continue;
        entries_of(
            c, boxes,
            [&](std::int64_t j, std::int64_t p) {
              ++icount[j];
              ++remaining[p];
            },
            [&](std::int64_t j, std::int64_t) { ++ocount[j]; });
      }
    }
  }
  progress.End();
  out.invariant = invariant;
  out.checks_seconds = lap(&out.checks_cpu_seconds);

  // The predecessors: the invariant lists, or both explicit tables from the counts, each
  // chunk writing its own slices.
  std::unique_ptr<InvariantPredecessors> lists;
  PredecessorTable inner, extra;
  if (invariant) {
    lists = std::make_unique<InvariantPredecessors>(grid, images, cache, memory_limit);
    out.predecessor_entries = lists->entries();
  } else {
    const std::int64_t ni = PlanTable(chunks, inner_count, inner.offset);
    const std::int64_t no = PlanTable(chunks, outer_count, extra.offset);
    RequireMemory(Str("the sound bracket's predecessor tables on grid '", grid.name(), "'"),
                  (ni + no) * 4.0, memory_limit);
    inner.entry.reset(new std::uint32_t[static_cast<std::size_t>(ni)]);
    extra.entry.reset(new std::uint32_t[static_cast<std::size_t>(no)]);
#pragma omp parallel
    {
      CellBoxes boxes(images, grid, cache);
#pragma omp for schedule(dynamic, 1)
      for (int t = 0; t < chunks.count; ++t) {
        std::uint32_t* islot = &inner_count[static_cast<std::size_t>(t) * cells];
        std::uint32_t* oslot = &outer_count[static_cast<std::size_t>(t) * cells];
        for (std::int64_t c = chunks.begin(t); c < chunks.begin(t + 1); ++c)
          entries_of(
              c, boxes,
              [&](std::int64_t j, std::int64_t p) {
                inner.entry[inner.offset[j] + islot[j]++] = static_cast<std::uint32_t>(p);
              },
              [&](std::int64_t j, std::int64_t p) {
                extra.entry[extra.offset[j] + oslot[j]++] = static_cast<std::uint32_t>(p);
              });
      }
    }
    std::vector<std::uint32_t>().swap(inner_count);
    std::vector<std::uint32_t>().swap(outer_count);
    out.predecessor_entries = ni + no;
  }
  out.table_seconds = lap(&out.table_cpu_seconds);

  // Inner region, by increasing N (Dijkstra with a bucket per N): a move completes when its
  // last uncovered cell is won, with N = hold + that cell's N (the largest, as cells are won
  // in order); a cell keeps the first, least, N it is offered. An offer no less than one
  // the cell already has is dropped: that one comes first (an earlier bucket, or earlier in
  // the same), so the dropped one could never win; the N a cell is offered then strictly
  // decrease, hence so do their holds (N = won + hold with `won` non-decreasing), and a cell
  // gets at most num_holds() offers.
  out.inner_steps.assign(cells, -1);
  out.inner_action.assign(cells, -1);
  out.inner_hold.assign(cells, 0);
  struct Offer {
    std::uint32_t cell;
    std::int32_t move;
  };
  std::vector<std::int32_t> least(cells, std::numeric_limits<std::int32_t>::max());
  std::vector<std::vector<Offer>> bucket(1);
  auto offer = [&](std::int64_t c, int steps, int move) {
    if (steps >= least[c]) return;
    least[c] = steps;
    if (bucket.size() <= static_cast<std::size_t>(steps)) bucket.resize(steps + 1);
    bucket[steps].push_back({static_cast<std::uint32_t>(c), move});
  };
  for (std::int64_t c = 0; c < cells; ++c) {
    if (!(cflag[c] & kSafeAll)) continue;
    if (cflag[c] & kGoalInside) {
      offer(c, 0, -1);
      continue;
    }
    for (int a = 0; a < A; ++a)
      if ((pflag[c * A + a] & kImageInGoal) ||
          ((pflag[c * A + a] & kInner) && remaining[c * A + a] == 0))
        offer(c, images.hold(a), a);
  }
  InvariantPredecessors::Scratch scratch;
  CellBoxes boxes(images, grid, cache);
  const int W = (A + 63) / 64;
  for (std::size_t steps = 0; steps < bucket.size(); ++steps) {
    for (std::size_t q = 0; q < bucket[steps].size(); ++q) {
      const std::int64_t j = bucket[steps][q].cell;
      const int move = bucket[steps][q].move;
      if (out.inner_steps[j] >= 0) continue;
      out.inner_steps[j] = static_cast<std::int32_t>(steps);
      out.inner_layers = static_cast<int>(steps);
      if (move >= 0) {
        out.inner_action[j] = images.action(move);
        out.inner_hold[j] = images.hold(move);
      }
      auto won = [&](std::int64_t p) {  // j was one of p's cells
        if (--remaining[p] != 0) return;
        const std::int64_t c = p / A;
        if (out.inner_steps[c] < 0)
          offer(c, static_cast<int>(steps) + images.hold(static_cast<int>(p % A)),
                static_cast<int>(p % A));
      };
      if (!lists) {
        for (std::int64_t k = inner.offset[j]; k < inner.offset[j + 1]; ++k) won(inner.entry[k]);
        continue;
      }
      // The inner table's filter: c's inner pairs among the moves meeting j (the others'
      // counters start at kNever and never reach 0), those whose image may meet the goal
      // (kMayCover, only in kAnyCover cells) unless j's part of it lies there.
      lists->ForEach(j, scratch, [&](std::int64_t c, const std::uint64_t* moves) {
        const bool any_cover = cflag[c] & kAnyCover;
        for (int w = 0; w < W; ++w)
          for (std::uint64_t m = moves[w]; m; m &= m - 1) {
            const int a = 64 * w + std::countr_zero(m);
            if (any_cover && (pflag[c * A + a] & kMayCover)) {
              double lo[kMaxDim], hi[kMaxDim], jlo[kMaxDim], jhi[kMaxDim];
              boxes.Load(c);
              boxes.Box(a, 0, lo, hi);
              if (CoveredByGoal(grid, b, j, lo, hi, jlo, jhi)) continue;
            }
            won(c * A + a);
          }
      });
    }
    std::vector<Offer>().swap(bucket[steps]);
  }
  std::vector<std::int32_t>().swap(least);
  out.inner_seconds = lap(&out.inner_cpu_seconds);

  // Outer region, by layers over the single steps of the cells not won at M ≤ 1 (BFS
  // layers: M does not depend on the order a layer's cells are visited in).
  out.outer_steps.assign(cells, -1);
  std::vector<std::int64_t> frontier, next;
  for (std::int64_t c = 0; c < cells; ++c) {
    if (!(cflag[c] & kSafeMeets)) continue;
    if (cflag[c] & kGoalMeets) {
      out.outer_steps[c] = 0;
      frontier.push_back(c);
    } else if (outer_base(c)) {
      out.outer_steps[c] = 1;
      next.push_back(c);
    }
  }
  out.outer_layers = RunLayers(frontier, next, [&](std::int64_t j, int layer, auto& won) {
    auto reach = [&](std::int64_t c) {  // c has a one-step image meeting j
      if (out.outer_steps[c] >= 0 || !(cflag[c] & kSafeMeets)) return;
      out.outer_steps[c] = layer + 1;
      won.push_back(c);
    };
    if (lists) {
      lists->ForEachSingleStepSource(j, reach);
      return;
    }
    auto visit = [&](std::uint32_t p) {
      if (images.hold(static_cast<int>(p % A)) == 1) reach(p / A);
    };
    for (std::int64_t k = inner.offset[j]; k < inner.offset[j + 1]; ++k) visit(inner.entry[k]);
    for (std::int64_t k = extra.offset[j]; k < extra.offset[j + 1]; ++k) visit(extra.entry[k]);
  });
  out.outer_seconds = lap(&out.outer_cpu_seconds);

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

}  // namespace

Bracket SolveBracket(const ContinuousModel& model, const Grid& grid, const CellImages& images,
                     std::uint64_t memory_limit, Progress& progress, TableStorage storage) {
  // A pair's counter never exceeds the cells its image meets, at most max_cells_met().
  switch (CounterBytes(images.max_cells_met())) {
    case 1:
      return SolveBracketWith<std::uint8_t>(model, grid, images, memory_limit, progress, storage);
    case 2:
      return SolveBracketWith<std::uint16_t>(model, grid, images, memory_limit, progress, storage);
    default:
      return SolveBracketWith<std::uint32_t>(model, grid, images, memory_limit, progress, storage);
  }
}

}  // namespace frdp::sound
