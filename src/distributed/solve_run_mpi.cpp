#include "distributed/solve_run_mpi.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "analysis/run_record.h"
#include "analysis/solve_run.h"
#include "common/error.h"
#include "common/memory.h"
#include "distributed/halo.h"
#include "distributed/slab.h"
#include "distributed/slab_solve.h"
#include "io/run_dir.h"
#include "solve/memory_estimate.h"

namespace frdp {

namespace {

// The owned columns of every rank's local node-order array into rank 0's whole-grid array:
// per rank, `rows` runs of its width, strided by its slab's columns there and by the grid's
// columns here.
template <typename T>
void GatherOwned(const std::vector<T>& local, T* whole, MPI_Datatype type,
                 const std::vector<ColumnRange>& ranges, const SlabPlan& plan, MPI_Comm comm) {
  const int rows = static_cast<int>(plan.rows);
  auto strided = [&](std::int64_t width, std::int64_t stride) {
    MPI_Datatype t;
    MPI_Type_vector(rows, static_cast<int>(width), static_cast<int>(stride), type, &t);
    MPI_Type_commit(&t);
    return t;
  };
  std::vector<MPI_Request> req;
  std::vector<MPI_Datatype> types;
  req.reserve(ranges.size() + 1);
  if (plan.rank == 0) {
    for (int q = 0; q < plan.ranks; ++q) {
      const ColumnRange& c = ranges[q];
      types.push_back(strided(c.own_hi - c.own_lo, plan.columns));
      req.emplace_back();
      MPI_Irecv(whole + c.own_lo, 1, types.back(), q, 1, comm, &req.back());
    }
  }
  const ColumnRange& me = plan.range;
  types.push_back(strided(me.own_hi - me.own_lo, me.hi - me.lo));
  req.emplace_back();
  MPI_Isend(local.data() + (me.own_lo - me.lo), 1, types.back(), 0, 1, comm, &req.back());
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  for (MPI_Datatype& t : types) MPI_Type_free(&t);
}

// The slab table's summary over its owned nodes, added up over the ranks.
analysis::TableSummary SumOverRanks(const SuccessorTable& t, std::int64_t grid_nodes,
                                    MPI_Comm comm) {
  analysis::TableSummary s;
  std::vector<std::int64_t> n = {0, 0, static_cast<std::int64_t>(t.free_nodes().size())};
  for (std::int64_t i = 0; i < t.num_nodes(); ++i) {
    if (!t.layout().Owned(i)) continue;
    n[0] += t.kind(i) == NodeKind::kGoal;
    n[1] += t.kind(i) == NodeKind::kViolation;
  }
  const SuccessorStats& st = t.stats();
  for (std::int64_t v : {st.pairs_to_goal, st.pairs_to_violation, st.out_of_box, st.pairs_wrapping,
                         st.invariant_fallbacks, st.integrations})
    n.push_back(v);
  n.insert(n.end(), st.out_of_box_face.begin(), st.out_of_box_face.end());
  std::vector<std::int64_t> sum(n.size());
  MPI_Allreduce(n.data(), sum.data(), static_cast<int>(n.size()), MPI_INT64_T, MPI_SUM, comm);
  s.nodes = grid_nodes;
  s.goal = sum[0];
  s.violation = sum[1];
  s.free = sum[2];
  s.num_actions = t.num_actions();
  s.stencil_size = t.stencil_size();
  s.invariant = true;
  s.stats.pairs_to_goal = sum[3];
  s.stats.pairs_to_violation = sum[4];
  s.stats.out_of_box = sum[5];
  s.stats.pairs_wrapping = sum[6];
  s.stats.invariant_fallbacks = sum[7];
  s.stats.integrations = sum[8];
  s.stats.out_of_box_face.assign(sum.begin() + 9, sum.end());
  MPI_Allreduce(&st.seconds, &s.stats.seconds, 1, MPI_DOUBLE, MPI_MAX, comm);
  return s;
}

// Refuses (on every rank) a rank whose estimate does not fit: against --max-memory per
// rank, else the ranks sharing this host together against its MemAvailable.
void RequireRankMemory(const analysis::Problem& p, const TableLayout& local, double estimate,
                       MPI_Comm comm) {
  MPI_Comm host;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &host);
  double on_host = 0;
  int here = 1;
  MPI_Allreduce(&estimate, &on_host, 1, MPI_DOUBLE, MPI_SUM, host);
  MPI_Comm_size(host, &here);
  MPI_Comm_free(&host);
  Collectively(comm, [&] {
    const std::string what = DescribeTableRequest(p.grid, local);
    if (p.successors.memory_limit) {
      RequireMemory(Str("a slab of ", what), estimate, p.successors.memory_limit);
    } else {
      RequireMemory(Str(here, " slabs on this host of ", what), on_host, 0);
    }
  });
}

}  // namespace

DistributedSolveReport RunSolveDistributed(const analysis::ProblemArgs& args,
                                           const analysis::SolveRunOptions& options,
                                           MPI_Comm comm) {
  const auto start = std::chrono::steady_clock::now();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  Progress progress(!args.quiet && rank == 0);
  std::optional<analysis::Problem> problem;
  TableLayout whole;
  SlabPlan own;
  Collectively(comm, [&] {
    FRDP_THROW_UNLESS(!options.warm_start,
                      "frdp-mpi does not take --warm-start yet; solve on one process");
    analysis::ProblemArgs slab_args = args;
    slab_args.whole_grid_memory = false;  // RequireRankMemory below
    problem = analysis::ResolveProblem(slab_args);
    if (rank == 0) RunDir::ValidateTarget(problem->out);
    const ContinuousModel* c = problem->continuous();
    const std::string one = "; it runs on one process: frdp solve";
    FRDP_THROW_UNLESS(problem->solver.precision == Precision::kFloat64,
                      Str("frdp-mpi sweeps float64 values only (precision float32", one, ")"));
    FRDP_THROW_UNLESS(c, Str("frdp-mpi solves continuous models, not tabular '",
                             problem->model->name(), "'", one));
    problem->successors.rewards = false;  // F* needs no rewards
    whole = PlanTableLayout(*c, problem->grid, problem->successors);
    FRDP_THROW_UNLESS(
        SlabsApply(whole) && problem->solver.kernel != SweepKernel::kScalar,
        Str("frdp-mpi distributes the column sweep: a translation-invariant table "
            "with the drift-free axes leading, none periodic, kernel auto or "
            "columns; grid '",
            problem->grid.name(), "' of model '", problem->model->name(), "' is not one", one));
    if (problem->solver.blocks == 0)
      problem->solver.blocks = static_cast<int>(std::min<std::int64_t>(16, whole.sub_size));
    own = PlanSlabs(whole, problem->grid, ranks, rank, problem->solver.blocks, 0);
  });
  analysis::Problem& p = *problem;
  const ContinuousModel& model = *p.continuous();

  // The halo: the stencils' reach along the slab axis, over all ranks' columns.
  std::vector<int> reach;
  Collectively(comm, [&] {
    reach = StencilReach(model, p.grid, whole, p.successors.integrator, own.range.own_lo,
                         own.range.own_hi);
  });
  MPI_Allreduce(MPI_IN_PLACE, reach.data(), static_cast<int>(reach.size()), MPI_INT, MPI_MAX, comm);
  const int H = reach[own.axis];
  std::vector<ColumnRange> ranges;
  for (int q = 0; q < ranks; ++q)
    ranges.push_back(PlanSlabs(whole, p.grid, ranks, q, p.solver.blocks, H).range);
  const SlabPlan plan = PlanSlabs(whole, p.grid, ranks, rank, p.solver.blocks, H);
  SuccessorOptions so = p.successors;
  so.columns = plan.range;
  const TableLayout local = PlanTableLayout(model, p.grid, so);
  // Rank 0 also holds the whole F, policy and region labels it writes. MPI packs the halo's
  // strided columns into buffers of its own: a receive of this slab's halo and sends of about
  // the same size (measured: without them a slab of a 955 k-node safe-box hover peaked 0.8 MB
  // above its estimate; tests/test_distributed.cpp).
  const double halo_columns =
      double(plan.range.hi - plan.range.lo) - double(plan.range.own_hi - plan.range.own_lo);
  const double halo_buffers = 2.0 * 8.0 * halo_columns * double(plan.rows);
  const double estimate =
      EstimateSolveBytes(local) + halo_buffers + (rank == 0 ? 13.0 * p.grid.size() : 0.0);
  RequireRankMemory(p, local, estimate, comm);

  // What the rank holds before anything the estimate counts: code, libraries, MPI's
  // buffers, the threads (StencilReach ran them).
  const double rss_before = ProcessStatusBytes("VmRSS");
  SuccessorTable table;
  Collectively(comm, [&] { table = BuildSuccessors(model, p.grid, so, progress); });
  // The estimate revised, as on one process, by the row runs this slab holds beyond its budget.
  const double beyond = table.stats().runs_beyond_budget_bytes;
  const double revised = estimate + beyond;
  SlabSolution s = SolveSlab(table, plan, ranges, model.gamma(), p.solver, progress, comm);
  const analysis::TableSummary summary = SumOverRanks(table, p.grid.size(), comm);
  table = {};

  DistributedSolveReport r;
  r.ranks = ranks;
  r.blocks = p.solver.blocks;
  r.halo_planes = H;
  r.slab_axis = p.grid.axis(plan.axis).name;
  // The halo of a cut across each sub-node axis; the first least one in axis order (the
  // slab axis, outermost, wins a tie).
  const std::vector<HaloCandidate> halo = HaloByAxis(whole, p.grid, reach);
  for (const HaloCandidate& c : halo) {
    if (c.axis == plan.axis) r.slab_axis_halo_bytes = c.inner_bytes;
    if (r.least_halo_axis.empty() || c.inner_bytes < r.least_halo_bytes) {
      r.least_halo_axis = p.grid.axis(c.axis).name;
      r.least_halo_bytes = c.inner_bytes;
    }
  }
  r.exchanges = s.exchanges;
  const std::int64_t halo_bytes = s.halo_values * 8;
  MPI_Allreduce(&halo_bytes, &r.halo_bytes_per_exchange, 1, MPI_INT64_T, MPI_SUM, comm);
  r.estimate_bytes.resize(ranks);
  MPI_Gather(&revised, 1, MPI_DOUBLE, r.estimate_bytes.data(), 1, MPI_DOUBLE, 0, comm);
  r.beyond_budget_bytes.resize(ranks);
  MPI_Gather(&beyond, 1, MPI_DOUBLE, r.beyond_budget_bytes.data(), 1, MPI_DOUBLE, 0, comm);
  double wait_max = 0;
  MPI_Reduce(&s.halo_wait_seconds, &wait_max, 1, MPI_DOUBLE, MPI_MAX, 0, comm);

  FrSolution sol;
  sol.summary = s.summary;
  if (rank == 0) {
    sol.F.resize(p.grid.size() + 2);
    sol.policy.resize(p.grid.size());
    sol.F[p.grid.size()] = 1.0;  // the sinks
    sol.F[p.grid.size() + 1] = -1.0;
  }
  GatherOwned(s.F, sol.F.data(), MPI_DOUBLE, ranges, plan, comm);
  GatherOwned(s.policy, sol.policy.data(), MPI_INT32_T, ranges, plan, comm);
  std::vector<double>().swap(s.F);
  std::vector<std::int32_t>().swap(s.policy);
  r.report.summary = s.summary;
  r.report.nodes = p.grid.size();
  // Peak resident size per rank: the other ranks' work ends with the gather, rank 0's with
  // the regions DescribeSolution labels (read below, before the write).
  r.rss_before_bytes.resize(ranks);
  r.peak_rss_bytes.resize(ranks);
  const double peak = ProcessStatusBytes("VmHWM");
  MPI_Gather(&rss_before, 1, MPI_DOUBLE, r.rss_before_bytes.data(), 1, MPI_DOUBLE, 0, comm);
  MPI_Gather(&peak, 1, MPI_DOUBLE, r.peak_rss_bytes.data(), 1, MPI_DOUBLE, 0, comm);
  Collectively(comm, [&] {
    if (rank != 0) return;
    analysis::SolveOutcome o = analysis::DescribeSolution(std::move(p), summary, std::move(sol));
    r.peak_rss_bytes[0] = ProcessStatusBytes("VmHWM");
    nlohmann::json reach_json, halo_json;
    for (const HaloCandidate& c : halo) {
      const std::string& name = o.problem.grid.axis(c.axis).name;
      reach_json[name] = c.reach;
      halo_json[name] = {{"reach_planes", c.reach},
                         {"plane_columns", c.plane},
                         {"inner_slab_halo_bytes", c.inner_bytes}};
    }
    const nlohmann::json extra = {
        {"distributed",
         {{"ranks", ranks},
          {"blocks", r.blocks},
          {"slab_axis", r.slab_axis},
          {"stencil_reach", reach_json},
          {"halo_by_axis", halo_json},
          {"least_halo_axis", r.least_halo_axis},
          {"halo_planes", H},
          {"halo_bytes_per_exchange", r.halo_bytes_per_exchange},
          {"exchanges", r.exchanges},
          {"halo_wait_s_max", wait_max},
          {"memory_estimate_bytes_per_rank", r.estimate_bytes},
          {"memory_estimate_runs_beyond_budget_bytes_per_rank", r.beyond_budget_bytes},
          {"rss_before_table_bytes_per_rank", r.rss_before_bytes},
          {"peak_rss_bytes_per_rank", r.peak_rss_bytes},
          {"note", "F bitwise equal to frdp solve --blocks <blocks> on one process"}}}};
    o.result.update(extra);
    r.report = analysis::WriteSolveRun(o, options, o.problem.out, SecondsSince(start));
  });
  return r;
}

}  // namespace frdp
