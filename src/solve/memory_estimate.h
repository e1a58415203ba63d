// What one solve needs at peak, for refusing grids before anything is allocated: the
// successor table (dynamics/table_layout.h, EstimateTableBytes), the column sweep's plan
// where it applies (ColumnSweep::PlanBytes), and the solver's arrays per node (F, its next
// and previous sweep, the policy). An upper bound of the peak resident memory of
// `frdp solve`.
#pragma once

#include <cstdint>

#include "dynamics/table_layout.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp {

/// Bytes one solve on a table of this layout needs at peak.
double EstimateSolveBytes(const TableLayout& layout);
/// The same for the layout BuildSuccessors will choose (PlanTableLayout).
double EstimateSolveBytes(const ContinuousModel& model, const Grid& grid,
                          const SuccessorOptions& options);
/// Throws UserError (naming the grid, the estimate and the limit) when the solve would not
/// fit in `memory_limit` bytes (0 = MemAvailable).
void RequireSolveMemory(const Grid& grid, const TableLayout& layout, std::uint64_t memory_limit);

}  // namespace frdp
