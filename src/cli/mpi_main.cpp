// frdp-mpi: `frdp solve` distributed over MPI ranks (src/distributed/). Built when CMake
// finds MPI (FRDP_MPI); the frdp binary itself never links MPI.
//
//   mpirun -np 4 frdp-mpi solve quad-hover --grid quad-hover-fine --threads 1
#include <mpi.h>

#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "common/error.h"
#include "distributed/solve_run_mpi.h"

namespace {

int rank = 0;

int RunDistributed(const frdp::analysis::ProblemArgs& args,
                   const frdp::analysis::SolveRunOptions& options) {
  const frdp::DistributedSolveReport r = frdp::RunSolveDistributed(args, options, MPI_COMM_WORLD);
  const int code = r.report.summary.termination == frdp::Termination::kConverged ? 0 : 3;
  if (rank != 0) return code;
  double most = 0;
  for (double e : r.estimate_bytes) most = std::max(most, e);
  frdp::cli::PrintSolveReport(r.report);
  std::printf(
      "  %d ranks, %d blocks, slabs along %s (halo %d planes): %.4g MB of halo per "
      "exchange, %lld exchanges, estimate %.4g MB on the largest rank\n",
      r.ranks, r.blocks, r.slab_axis.c_str(), r.halo_planes, r.halo_bytes_per_exchange / 1e6,
      static_cast<long long>(r.exchanges), most / 1e6);
  if (r.least_halo_axis != r.slab_axis)
    std::printf(
        "  note: slabs across %s would receive %.4g MB of halo per inner slab and exchange "
        "against %.4g MB across %s; frdp-mpi cuts across the outermost sub-node axis only "
        "(README, \"Beyond one machine\")\n",
        r.least_halo_axis.c_str(), r.least_halo_bytes / 1e6, r.slab_axis_halo_bytes / 1e6,
        r.slab_axis.c_str());
  // Per rank up to 8 ranks, else the rank using most of its estimate (result.json has all).
  int worst = 0;
  auto used = [&](int q) { return (r.peak_rss_bytes[q] - r.rss_before_bytes[q]) / r.estimate_bytes[q]; };
  for (int q = 1; q < r.ranks; ++q)
    if (used(q) > used(worst)) worst = q;
  for (int q = 0; q < r.ranks; ++q)
    if (r.ranks <= 8 || q == worst)
      std::printf("  rank %d: peak RSS %.4g MB, %.4g MB of it before the table; estimate %.4g MB\n",
                  q, r.peak_rss_bytes[q] / 1e6, r.rss_before_bytes[q] / 1e6,
                  r.estimate_bytes[q] / 1e6);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  CLI::App app{
      "frdp-mpi — frdp solve on a grid cut into slabs over MPI ranks: F bitwise equal to "
      "`frdp solve --blocks B` on one process; rank 0 writes the run directory"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "frdp-mpi 0.1.0");
  int exit_code = 0;
  frdp::cli::AddSolveCommand(app, &exit_code, RunDistributed);
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {  // help, version and bad flags alike, printed once
      exit_code = rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
      if (exit_code != 0) exit_code = 2;
    }
  } catch (const frdp::UserError& e) {  // thrown on every rank alike (distributed/halo.h)
    if (rank == 0) std::fprintf(stderr, "frdp-mpi: error: %s\n", e.what());
    exit_code = 2;
  } catch (const std::exception& e) {  // one rank's failure: the others cannot go on
    std::fprintf(stderr, "frdp-mpi: internal error on rank %d: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 70);
  }
  MPI_Finalize();
  return exit_code;
}
