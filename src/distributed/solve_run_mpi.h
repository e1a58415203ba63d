// `mpirun -np N frdp-mpi solve` as a pipeline: the problem of `frdp solve` resolved on every
// rank, the grid cut into slabs (distributed/slab.h), each rank building and sweeping its
// own slab (distributed/slab_solve.h), rank 0 gathering F and the policy and writing the run
// directory atomically through analysis::WriteSolveRun, so that verify, check, plot and the
// Python package read it like any other run. The result is `frdp solve --blocks B` bitwise
// (B = --blocks, default 16), with a "distributed" section added to result.json.
//
// Refused on every rank alike, before anything large is allocated (UserError): models or
// tables the column sweep does not take (tabular, explicit, a periodic drift-free axis),
// fewer blocks than ranks, and a rank whose memory estimate does not fit (the ranks of one
// host together against its MemAvailable, or each rank against --max-memory).
//
//   DistributedSolveReport r = RunSolveDistributed(args, {}, MPI_COMM_WORLD);
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "analysis/solve_run.h"

namespace frdp {

struct DistributedSolveReport {
  analysis::SolveReport report;  // complete on rank 0; elsewhere summary and nodes only
  int ranks = 1, blocks = 1, halo_planes = 0;
  std::string slab_axis;
  // Of the sub-node axes, the one a cut across would give the least halo (HaloByAxis), and
  // the halo per exchange of an inner slab across it and across the slab axis.
  std::string least_halo_axis;
  std::int64_t least_halo_bytes = 0, slab_axis_halo_bytes = 0;
  std::int64_t halo_bytes_per_exchange = 0;  // all ranks' receives
  std::int64_t exchanges = 0;
  // Per rank, on rank 0 only: the memory estimate (revised, as on one process, by the row
  // runs its slab holds beyond the estimate's budget, `beyond_budget_bytes`), the resident
  // size before the table build (the process's fixed size) and the peak resident size
  // (VmHWM; rank 0's before the write). The estimate bounds peak - before.
  std::vector<double> estimate_bytes, beyond_budget_bytes, rss_before_bytes, peak_rss_bytes;
};

/// Collective over `comm`; throws UserError on every rank alike.
DistributedSolveReport RunSolveDistributed(const analysis::ProblemArgs& args,
                                           const analysis::SolveRunOptions& options, MPI_Comm comm);

}  // namespace frdp
