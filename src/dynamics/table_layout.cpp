#include "dynamics/table_layout.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace frdp {

std::vector<int> UniformDriftFreeAxes(const ContinuousModel& model, const Grid& grid) {
  std::vector<int> d = model.drift_free_axes();
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  for (int k : d) FRDP_ASSERT(k >= 0 && k < grid.dim());
  std::erase_if(d, [&](int k) { return !grid.axis(k).uniform(); });
  return d;
}

namespace {

void CheckGridMatchesModel(const ContinuousModel& model, const Grid& grid) {
  const auto state = model.state();
  FRDP_THROW_UNLESS(grid.dim() == static_cast<int>(state.size()),
                    Str("grid '", grid.name(), "' has ", grid.dim(), " axes but model '",
                        model.name(), "' has ", state.size(), " states"));
  for (int d = 0; d < grid.dim(); ++d) {
    FRDP_THROW_UNLESS(grid.axis(d).name == state[d].name,
                      Str("grid '", grid.name(), "' axis ", d, " is '", grid.axis(d).name,
                          "' but model '", model.name(), "' expects '", state[d].name, "'"));
  }
}

}  // namespace

bool InvariantStorageApplies(const ContinuousModel& model, const Grid& grid) {
  return !UniformDriftFreeAxes(model, grid).empty();
}

TableLayout PlanTableLayout(const ContinuousModel& model, const Grid& grid,
                            const SuccessorOptions& options) {
  CheckGridMatchesModel(model, grid);
  FRDP_THROW_UNLESS(model.num_actions() >= 1, Str("model '", model.name(), "' has no actions"));
  TableLayout l;
  l.num_nodes = grid.size();
  l.num_actions = model.num_actions();
  l.K = grid.stencil_size();
  l.rewards = options.rewards;
  l.samples = options.integrator.samples;
  l.drift_free_axes = UniformDriftFreeAxes(model, grid);
  FRDP_THROW_UNLESS(options.storage != TableStorage::kInvariant || !l.drift_free_axes.empty(),
                    Str("model '", model.name(), "' on grid '", grid.name(),
                        "' does not admit invariant storage (it has no uniform drift-free "
                        "axes); use --table explicit or auto"));
  l.storage = options.storage != TableStorage::kExplicit && !l.drift_free_axes.empty()
                  ? TableStorage::kInvariant
                  : TableStorage::kExplicit;
  l.sub_size = 1;
  for (int d = 0; d < grid.dim(); ++d) {
    if (std::binary_search(l.drift_free_axes.begin(), l.drift_free_axes.end(), d)) continue;
    l.sub_node_axes.push_back(d);
    l.sub_size *= grid.axis(d).n;
  }
  const BetweenSamples& between = options.integrator.between;
  l.between = between.on && model.num_constraints() > 0;
  if (l.between && !l.drift_free_axes.empty()) {
    l.between_path_doubles = static_cast<std::int64_t>(between.substeps + 1) * grid.dim();
    l.between_shifts = 1;
    for (int d : l.drift_free_axes) l.between_shifts *= grid.axis(d).n;
  }
  FRDP_THROW_UNLESS(l.invariant() || options.columns.whole(),
                    Str("grid '", grid.name(), "': a slab of the table needs invariant storage"));
  if (!l.invariant()) return l;
  const std::vector<int>& other = l.sub_node_axes;
  bool contiguous = true;
  for (size_t k = 1; k < other.size(); ++k) contiguous &= other[k] == other[k - 1] + 1;
  l.sub_div = other.empty() ? 1 : contiguous ? grid.stride(other.back()) : 0;
  if (l.sub_div == 0) {
    std::int64_t ss = 1;
    for (int k = static_cast<int>(other.size()) - 1; k >= 0; --k) {
      l.sub_axes.insert(l.sub_axes.begin(), {grid.stride(other[k]), grid.axis(other[k]).n, ss});
      ss *= grid.axis(other[k]).n;
    }
  }
  for (int d : l.drift_free_axes) {
    if (grid.axis(d).periodic) {
      l.wrap_axes.push_back({grid.stride(d), grid.axis(d).n});
    } else {
      l.last_row_axis_nodes = grid.axis(d).n;
    }
  }
  l.grid_sub_size = l.sub_size;
  const ColumnRange& c = options.columns;
  if (!c.whole()) {
    FRDP_THROW_UNLESS(l.sub_div == 1 && l.wrap_axes.empty(),
                      Str("grid '", grid.name(),
                          "': a slab of the table needs the drift-free "
                          "axes leading and none periodic"));
    const std::vector<int> all = model.drift_free_axes();
    FRDP_THROW_UNLESS(
        std::all_of(all.begin(), all.end(), [&](int d) { return grid.axis(d).uniform(); }),
        Str("grid '", grid.name(),
            "': a slab of the table (frdp-mpi) needs uniform drift-free axes"));
    FRDP_THROW_UNLESS(!l.between,
                      "a slab of the table (frdp-mpi) does not check safety between samples yet; "
                      "give --between-samples false or solve on one process");
    FRDP_THROW_UNLESS(0 <= c.lo && c.lo <= c.own_lo && c.own_lo < c.own_hi && c.own_hi <= c.hi &&
                          c.hi <= l.sub_size,
                      Str("grid '", grid.name(), "': bad column range [", c.lo, ", ", c.hi,
                          ") owning [", c.own_lo, ", ", c.own_hi, ") of ", l.sub_size));
    l.columns = c;
    l.num_nodes = grid.size() / l.sub_size * (c.hi - c.lo);
    l.sub_size = c.hi - c.lo;
  }
  return l;
}

namespace {

// Bytes of the pair classes and node kinds as kept: 2 bits per pair and a byte per node, or
// where the rows lead the runs at their budgets (9 bytes each, an int32 per sequence).
double ClassAndKindBytes(const TableLayout& l) {
  const double n = static_cast<double>(l.num_nodes);
  if (!l.invariant()) return n;  // classes are entries of the explicit stencils
  if (!l.RowsLead()) return n * double(l.ClassBytesPerNode()) + n;
  const double SA = double(l.sub_size) * l.num_actions;
  return SA * (4.0 + 9.0 * l.SinkRunBudget()) +
         double(l.sub_size) * (4.0 + 9.0 * l.TerminalRunBudget());
}

}  // namespace

double EstimateHeldTableBytes(const TableLayout& l) {
  const double n = static_cast<double>(l.num_nodes);
  const double pairs = n * l.num_actions;
  const double entry = l.K * (4.0 + 8.0);  // int32 index, float64 weight
  const double wrap = l.K * 4.0 * static_cast<double>(l.wrap_axes.size());  // int32 steps
  const double table =
      l.invariant() ? double(l.sub_size) * l.num_actions * (entry + wrap) : pairs * entry;
  const double reward = l.rewards ? pairs * 8.0 : 0.0;
  const double free_list = 16.0 * std::ceil(n / 64) + 8.0;  // a bit per node, a count per word
  return table + reward + ClassAndKindBytes(l) + free_list;
}

double EstimateTableBytes(const TableLayout& l) {
  const double n = static_cast<double>(l.num_nodes);
  const double flows = double(l.sub_size) * l.num_actions;
  const double between = !l.between ? 0.0
                         : l.between_path_doubles > 0
                             ? flows * (8.0 * double(l.between_path_doubles) + 24.0 + 8.0 +
                                        double((l.between_shifts + 63) / 64 * 8))
                             : flows;  // a std::vector, its source and candidate bits per
                                       // flow, or one byte
  const double per_node = l.RowsLead() ? n * double(l.ClassBytesPerNode()) + n : 0.0;
  // The successor offsets (a double per axis) and, invariant, the drift-free cells (an int
  // and a double per drift-free axis) of every flow.
  const double dim = double(l.drift_free_axes.size() + l.sub_node_axes.size());
  const double offsets = flows * (8.0 * dim * double(l.samples) +
                                  (l.invariant() ? 12.0 * double(l.drift_free_axes.size()) : 0.0));
  return EstimateHeldTableBytes(l) + between + per_node + offsets;
}

std::string DescribeTableRequest(const Grid& grid, const TableLayout& l) {
  return Str("grid '", grid.name(), "' (", grid.size(), " nodes x ", l.num_actions, " actions, ",
             l.invariant() ? "invariant" : "explicit", " table)");
}

}  // namespace frdp
