// What one solve needs at peak, for refusing grids before anything is allocated: the larger
// of the table's build (dynamics/table_layout.h, EstimateTableBytes) and the solve — the
// table as held (EstimateHeldTableBytes), the column sweep's plan where the solve takes it
// (ColumnSweep::PlanBytes), and the solver's value arrays per node. An upper bound of the
// peak resident memory of `frdp solve` (less the process's fixed size, code and libraries),
// bench/README.md lists the arrays.
#pragma once

#include <cstdint>

#include "dynamics/table_layout.h"
#include "grid/grid.h"
#include "model/model.h"
#include "solve/solver.h"

namespace frdp {

/// Bytes one solve on a table of this layout with this sweep kernel and value precision
/// (float32 applies to the column kernel only) needs at peak.
double EstimateSolveBytes(const TableLayout& layout, SweepKernel kernel = SweepKernel::kAuto,
                          Precision precision = Precision::kFloat64);
/// The same for the layout BuildSuccessors will choose (PlanTableLayout).
double EstimateSolveBytes(const ContinuousModel& model, const Grid& grid,
                          const SuccessorOptions& options, SweepKernel kernel = SweepKernel::kAuto,
                          Precision precision = Precision::kFloat64);
/// Throws UserError (naming the grid, the estimate and the limit) when the solve would not
/// fit in `memory_limit` bytes (0 = MemAvailable); `held_bytes` are arrays the caller holds
/// beside the table and the solve (a warm start's), added to the estimate.
void RequireSolveMemory(const Grid& grid, const TableLayout& layout, std::uint64_t memory_limit,
                        SweepKernel kernel = SweepKernel::kAuto,
                        Precision precision = Precision::kFloat64, double held_bytes = 0);

}  // namespace frdp
