#include "solve/memory_estimate.h"

#include "common/memory.h"
#include "solve/column_sweep.h"

namespace frdp {

double EstimateSolveBytes(const TableLayout& layout) {
  const double n = static_cast<double>(layout.num_nodes);
  const double arrays = n * (3 * 8 + 4);  // F, F_new and scratch (float64), policy (int32)
  return EstimateTableBytes(layout) + arrays + ColumnSweep::PlanBytes(layout);
}

double EstimateSolveBytes(const ContinuousModel& model, const Grid& grid,
                          const SuccessorOptions& options) {
  return EstimateSolveBytes(PlanTableLayout(model, grid, options));
}

void RequireSolveMemory(const Grid& grid, const TableLayout& layout, std::uint64_t memory_limit) {
  RequireMemory(DescribeTableRequest(grid, layout), EstimateSolveBytes(layout), memory_limit);
}

}  // namespace frdp
