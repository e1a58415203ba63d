#include "solve/memory_estimate.h"

#include <algorithm>

#include "common/memory.h"
#include "solve/column_sweep.h"

namespace frdp {

double EstimateSolveBytes(const TableLayout& layout, SweepKernel kernel, Precision precision) {
  const double n = static_cast<double>(layout.num_nodes);
  const bool columns = kernel == SweepKernel::kColumns ||
                       (kernel == SweepKernel::kAuto && ColumnSweep::PreferredByDefault(layout));
  // Value arrays alive together (float64, num_nodes each). Column sweep: F and one array
  // that takes the certifying Jacobi outputs and the Gauss–Seidel snapshots in turn (then F
  // in node order next to F in columns while transposing back). Scalar sweep: F, the Jacobi
  // output and the block Gauss–Seidel snapshot. The greedy policy (int32) and the region
  // labels (int8) come after the sweep arrays are freed and need less. Float32 column
  // solve: the float32 columns Y (4) with either their snapshot (4) or the float64
  // certification written in node order (8), which is the returned F; at the start Y next to
  // the node-order start values (8), at the end F (8) next to the policy (4).
  const bool f32 = columns && precision == Precision::kFloat32;
  const double arrays = f32 ? n * 12.0 : n * 8.0 * (columns ? 2 : 3);
  const double plan = columns ? ColumnSweep::PlanBytes(layout) : 0.0;
  // The build's transients (dynamics/table_layout.h) are freed before the solve begins.
  return std::max(EstimateTableBytes(layout), EstimateHeldTableBytes(layout) + arrays + plan);
}

double EstimateSolveBytes(const ContinuousModel& model, const Grid& grid,
                          const SuccessorOptions& options, SweepKernel kernel,
                          Precision precision) {
  return EstimateSolveBytes(PlanTableLayout(model, grid, options), kernel, precision);
}

void RequireSolveMemory(const Grid& grid, const TableLayout& layout, std::uint64_t memory_limit,
                        SweepKernel kernel, Precision precision, double held_bytes) {
  RequireMemory(DescribeTableRequest(grid, layout),
                EstimateSolveBytes(layout, kernel, precision) + held_bytes, memory_limit);
}

}  // namespace frdp
