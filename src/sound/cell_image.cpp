#include "sound/cell_image.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "common/error.h"
#include "dynamics/table_layout.h"

namespace frdp::sound {
namespace {

constexpr double kRounding = 1e-9;  // relative widening of derived boxes, of the axis' extent
constexpr double kTight = 100;      // the tight integration's tolerances are this much smaller
constexpr double kErrorSafety = 10;

// One Picard step over [0, tau] from the box S: a box E ⊇ S + [0, tau]·f(E, u).
bool PicardStep(const IntervalBounds& b, int n, const double* slo, const double* shi,
                const double* u, double tau, double* elo, double* ehi) {
  double flo[kMaxDim], fhi[kMaxDim], clo[kMaxDim], chi[kMaxDim];
  std::copy(slo, slo + n, elo);
  std::copy(shi, shi + n, ehi);
  for (int it = 0; it < 40; ++it) {
    b.RhsEnclosure(elo, ehi, u, flo, fhi);
    bool inside = true;
    for (int d = 0; d < n; ++d) {
      if (!std::isfinite(flo[d]) || !std::isfinite(fhi[d])) return false;
      clo[d] = slo[d] + std::min(0.0, tau * flo[d]);
      chi[d] = shi[d] + std::max(0.0, tau * fhi[d]);
      inside = inside && elo[d] <= clo[d] && chi[d] <= ehi[d];
    }
    if (inside) {  // C + [0,τ] f(E) ⊆ E: E encloses the solutions, and so does the smaller cand
      std::copy(clo, clo + n, elo);
      std::copy(chi, chi + n, ehi);
      return true;
    }
    for (int d = 0; d < n; ++d) {  // inflate the candidate by a tenth of its growth
      const double grow = 0.1 * ((chi[d] - shi[d]) + (slo[d] - clo[d])) + 1e-12 * (shi[d] - slo[d]);
      elo[d] = std::min(elo[d], clo[d] - grow);
      ehi[d] = std::max(ehi[d], chi[d] + grow);
    }
  }
  return false;
}

}  // namespace

void CellBox(const Grid& grid, std::int64_t index, double* lo, double* hi) {
  int m[kMaxDim];
  grid.Multi(index, m);
  for (int d = 0; d < grid.dim(); ++d) {
    const Axis& ax = grid.axis(d);
    const double x = ax.node(m[d]), h = ax.spacing();
    lo[d] = ax.periodic ? x - h / 2 : std::max(ax.lo, x - h / 2);
    hi[d] = ax.periodic ? x + h / 2 : std::min(ax.hi, x + h / 2);
  }
}

double CellVolume(const Grid& grid, std::int64_t index) {
  double lo[kMaxDim], hi[kMaxDim];
  CellBox(grid, index, lo, hi);
  double v = 1;
  for (int d = 0; d < grid.dim(); ++d) v *= hi[d] - lo[d];
  return v;
}

bool TubeEnclosure(const IntervalBounds& b, int n, const double* lo, const double* hi,
                   const double* u, double dt, double* elo, double* ehi) {
  std::vector<double> slo(n), shi(n), klo(n), khi(n);
  for (int m = 1; m <= 64; m *= 2) {
    std::copy(lo, lo + n, slo.begin());
    std::copy(hi, hi + n, shi.begin());
    std::copy(lo, lo + n, elo);
    std::copy(hi, hi + n, ehi);
    bool ok = true;
    for (int k = 0; k < m && ok; ++k) {
      ok = PicardStep(b, n, slo.data(), shi.data(), u, dt / m, klo.data(), khi.data());
      for (int d = 0; d < n && ok; ++d) {
        elo[d] = std::min(elo[d], klo[d]);
        ehi[d] = std::max(ehi[d], khi[d]);
      }
      slo = klo;  // the set at the sub-step's end lies in its enclosure
      shi = khi;
    }
    if (ok) return true;
  }
  return false;
}

bool SteppedTubes(const IntervalBounds& b, int n, const double* lo, const double* hi,
                  const double* u, double dt, int steps, int substeps, const double* const* anchor,
                  double* tubes) {
  double slo[kMaxDim], shi[kMaxDim], clo[kMaxDim], chi[kMaxDim], flo[kMaxDim], fhi[kMaxDim];
  std::copy(lo, lo + n, slo);
  std::copy(hi, hi + n, shi);
  const double tau = dt / substeps;
  for (int j = 0; j < steps; ++j) {
    if (j > 0 && anchor[j]) {
      const double *alo = anchor[j], *ahi = anchor[j] + n;
      for (int d = 0; d < n; ++d) {
        // Both enclose the set at j·dt; an empty intersection (rounding only) keeps the anchor.
        const double a = std::max(slo[d], alo[d]), z = std::min(shi[d], ahi[d]);
        slo[d] = a <= z ? a : alo[d];
        shi[d] = a <= z ? z : ahi[d];
      }
    }
    double* tlo = tubes + static_cast<std::size_t>(j) * 2 * n;
    double* thi = tlo + n;
    std::copy(slo, slo + n, tlo);
    std::copy(shi, shi + n, thi);
    for (int k = 0; k < substeps; ++k) {
      if (!PicardStep(b, n, slo, shi, u, tau, clo, chi)) return false;
      b.RhsEnclosure(clo, chi, u, flo, fhi);
      for (int d = 0; d < n; ++d) {
        if (!std::isfinite(flo[d]) || !std::isfinite(fhi[d])) return false;
        tlo[d] = std::min(tlo[d], clo[d]);
        thi[d] = std::max(thi[d], chi[d]);
        slo[d] = std::max(slo[d] + tau * flo[d], clo[d]);
        shi[d] = std::min(shi[d] + tau * fhi[d], chi[d]);
      }
    }
  }
  return true;
}

void GrowthRadius(int n, const double* L, double dt, const double* r0, double* r) {
  // e^{L dt} = e^{−s dt} e^{M dt} with M = L + s I ≥ 0 entrywise, so the series of e^{M dt} r0
  // has non-negative terms; its tail after term k is ≤ term_k · q/(1 − q), q = ‖M dt‖/(k+1).
  // An unbounded entry (a model whose f may jump inside the tube, model/interval_bounds.h)
  // bounds nothing: the radius is infinite and the image is the tube.
  for (int k = 0; k < n * n; ++k)
    if (!(std::abs(L[k]) < std::numeric_limits<double>::infinity())) {
      std::fill(r, r + n, std::numeric_limits<double>::infinity());
      return;
    }
  double s = 0;
  for (int i = 0; i < n; ++i) s = std::max(s, -L[i * n + i]);
  std::vector<double> M(n * n), term(r0, r0 + n), next(n), sum(r0, r0 + n);
  double norm = 0;
  for (int i = 0; i < n; ++i) {
    double row = 0;
    for (int j = 0; j < n; ++j) {
      M[i * n + j] = (L[i * n + j] + (i == j ? s : 0.0)) * dt;
      row += M[i * n + j];
    }
    norm = std::max(norm, row);
  }
  for (int k = 1; k < 200; ++k) {
    double tmax = 0, smax = 0;
    for (int i = 0; i < n; ++i) {
      double v = 0;
      for (int j = 0; j < n; ++j) v += M[i * n + j] * term[j];
      next[i] = v / k;
    }
    term = next;
    for (int i = 0; i < n; ++i) {
      sum[i] += term[i];
      tmax = std::max(tmax, term[i]);
      smax = std::max(smax, sum[i]);
    }
    const double q = norm / (k + 1);
    if (q < 0.5 && tmax <= 1e-17 * smax) {
      for (int i = 0; i < n; ++i) sum[i] += tmax * q / (1 - q);
      break;
    }
  }
  const double decay = std::exp(-s * dt);
  for (int i = 0; i < n; ++i) r[i] = sum[i] * decay * (1 + 1e-12);
}

double CellImages::EstimateBytes(const ContinuousModel& model, const Grid& grid, int max_hold) {
  const std::vector<int> free = UniformDriftFreeAxes(model, grid);
  double keys = 1;
  for (int d = 0; d < grid.dim(); ++d)
    if (std::find(free.begin(), free.end(), d) == free.end()) keys *= grid.axis(d).n;
  int holds = 0;
  for (int k = 1; k <= max_hold; k *= 2) ++holds;
  return keys * model.num_actions() * holds * 4.0 * grid.dim() * sizeof(double);
}

CellImages::CellImages(const ContinuousModel& model, const Grid& grid,
                       const IntegratorOptions& options, int max_hold, Progress& progress)
    : grid_(grid), dim_(grid.dim()) {
  FRDP_THROW_UNLESS(max_hold >= 1 && max_hold <= 1024,
                    Str("--sound-hold must be in [1, 1024] steps, got ", max_hold));
  for (int k = 1; k <= max_hold; k *= 2) holds_.push_back(k);
  num_moves_ = model.num_actions() * static_cast<int>(holds_.size());
  const auto start = std::chrono::steady_clock::now();
  const IntervalBounds* bounds = model.interval_bounds();
  FRDP_THROW_UNLESS(bounds != nullptr,
                    Str("model '", model.name(),
                        "' gives no interval bounds (f, its Jacobian, h and g over a box: "
                        "ContinuousModel::interval_bounds), which --semantics sound needs"));
  const std::vector<int> free = UniformDriftFreeAxes(model, grid);
  key_stride_.assign(dim_, 0);
  std::int64_t keys = 1;
  for (int d = dim_ - 1; d >= 0; --d) {
    if (std::find(free.begin(), free.end(), d) != free.end()) continue;
    key_stride_[d] = keys;
    keys *= grid.axis(d).n;
  }
  num_keys_ = keys;
  const int n = dim_, A = num_moves_, H = static_cast<int>(holds_.size());
  rel_.assign(static_cast<std::size_t>(keys) * A * 4 * n, 0.0);
  max_error_.assign(n, 0.0);
  std::vector<double> margin(n);
  for (int d = 0; d < n; ++d) margin[d] = kRounding * (grid.axis(d).hi - grid.axis(d).lo);
  IntegratorOptions tight = options;
  tight.rtol /= kTight;
  tight.atol /= kTight;
  const double dt = model.dt();
  progress.Begin("cell images", keys);
  std::int64_t done = 0;
  std::string failure;
#pragma omp parallel
  {
    FlowIntegrator flow(model, options), flow_tight(model, tight);
    std::vector<double> c(n), lo(n), hi(n), elo(n), ehi(n), L(n * n), r0(n), r(n), x1(n), x2(n);
    std::vector<double> err(n, 0.0);
    std::vector<int> m(n);
    // Per hold of the current action: whether it has an enclosure, its absolute image and
    // E (lo, hi); the stepped tubes over the longest hold and their anchors.
    std::vector<char> ok(H, 0);
    std::vector<std::vector<double>> image(H, std::vector<double>(2 * n)), coarse = image;
    std::vector<double> stepped(static_cast<std::size_t>(holds_[H - 1]) * 2 * n);
    std::vector<const double*> anchor(holds_[H - 1], nullptr);
#pragma omp for schedule(dynamic, 16)
    for (std::int64_t key = 0; key < keys; ++key) {
      std::int64_t rest = key;
      for (int d = 0; d < n; ++d) {
        m[d] = key_stride_[d] ? static_cast<int>(rest / key_stride_[d]) : 0;
        if (key_stride_[d]) rest %= key_stride_[d];
        const Axis& ax = grid.axis(d);
        c[d] = ax.node(m[d]);
        r0[d] = ax.spacing() / 2;
        lo[d] = c[d] - r0[d];
        hi[d] = c[d] + r0[d];
      }
      for (int action = 0; action < A / H; ++action) {
        const double* u = model.actions()[action].data();
        for (int a = action * H; a < (action + 1) * H; ++a) {
          const double span = dt * holds_[a % H];
          ok[a % H] = false;
          if (!TubeEnclosure(*bounds, n, lo.data(), hi.data(), u, span, elo.data(), ehi.data())) {
            if (a % H != 0) {  // a long hold without an enclosure is simply not offered
              constexpr double kInf = std::numeric_limits<double>::infinity();
              double* out = &rel_[(static_cast<std::size_t>(key) * A + a) * 4 * n];
              for (int d = 0; d < n; ++d) {
                out[d] = out[2 * n + d] = -kInf;
                out[n + d] = out[3 * n + d] = kInf;
              }
              continue;
            }
            std::string where;
            for (int d = 0; d < n; ++d) where += Str(d ? ", " : "", c[d]);
            bounds->RhsEnclosure(lo.data(), hi.data(), u, x1.data(), x2.data());
            bool finite = true;
            for (int d = 0; d < n; ++d)
              finite = finite && std::isfinite(x1[d]) && std::isfinite(x2[d]);
#pragma omp critical
            failure = Str("the cell of node (", where, ") under action ", a / H,
                          finite ? ""
                                 : " (f has no finite enclosure over the cell itself: an "
                                   "expression undefined or unbounded on it)");
            continue;
          }
          bounds->JacobianBound(elo.data(), ehi.data(), u, L.data());
          GrowthRadius(n, L.data(), span, r0.data(), r.data());
          flow.Step(c.data(), u, span, x1.data());
          flow_tight.Step(c.data(), u, span, x2.data());
          double* out = &rel_[(static_cast<std::size_t>(key) * A + a) * 4 * n];
          for (int d = 0; d < n; ++d) {
            const double eps = kErrorSafety * (std::abs(x1[d] - x2[d]) +
                                               options.rtol * std::abs(x1[d]) + options.atol);
            err[d] = std::max(err[d], eps);
            const double w = r[d] + eps + margin[d];
            out[d] = std::max(x1[d] - w, elo[d] - margin[d]) - c[d];      // image lo
            out[n + d] = std::min(x1[d] + w, ehi[d] + margin[d]) - c[d];  // image hi
            out[2 * n + d] = elo[d] - margin[d] - c[d];                   // tube lo
            out[3 * n + d] = ehi[d] + margin[d] - c[d];                   // tube hi
            // The absolute image (an anchor of the stepped tubes) and E, for step 5.
            image[a % H][d] = out[d] + c[d];
            image[a % H][n + d] = out[n + d] + c[d];
            coarse[a % H][d] = elo[d];
            coarse[a % H][n + d] = ehi[d];
          }
          ok[a % H] = true;
        }
        // Step 5, once the action's every hold is done: the stepped tubes over the longest
        // hold, anchored at the shorter holds' images, give each hold's tube as the hull of
        // its first steps' tubes, within E (which stays the bound where they fail).
        const int steps = holds_[H - 1];
        std::fill(anchor.begin(), anchor.end(), nullptr);
        for (int q = 0; q + 1 < H; ++q)
          if (ok[q]) anchor[holds_[q]] = image[q].data();
        if (!SteppedTubes(*bounds, n, lo.data(), hi.data(), u, dt, steps, kTubeSubsteps,
                          anchor.data(), stepped.data()))
          continue;
        for (int q = 0; q < H; ++q) {
          if (!ok[q]) continue;
          double* box = &rel_[(static_cast<std::size_t>(key) * A + action * H + q) * 4 * n];
          for (int d = 0; d < n; ++d) {
            double tlo = stepped[d], thi = stepped[n + d];
            for (int j = 1; j < holds_[q]; ++j) {
              tlo = std::min(tlo, stepped[static_cast<std::size_t>(j) * 2 * n + d]);
              thi = std::max(thi, stepped[static_cast<std::size_t>(j) * 2 * n + n + d]);
            }
            box[2 * n + d] = std::max(tlo, coarse[q][d]) - margin[d] - c[d];
            box[3 * n + d] = std::min(thi, coarse[q][n + d]) + margin[d] - c[d];
          }
        }
      }
#pragma omp atomic
      ++done;
      if (omp_get_thread_num() == 0) progress.Update(done);
    }
#pragma omp critical
    for (int d = 0; d < n; ++d) max_error_[d] = std::max(max_error_[d], err[d]);
  }
  FRDP_THROW_UNLESS(
      failure.empty(),
      Str("model '", model.name(), "': no a-priori tube enclosure for ", failure, " over dt = ", dt,
          " s even with 64 Picard sub-steps; --semantics sound needs a smaller dt"));
  integrations_ = 2 * keys * A;
  // Upper bound of the cells one image meets: per axis, the widest image in cells plus 2
  // (CellsMet's count is at most width/h + 1 + 2·1e-9 + 1; 1e-6 covers the rounding).
  max_cells_met_ = 1;
  for (int d = 0; d < n; ++d) {
    double widest = 0;
    for (std::size_t p = 0; p < rel_.size(); p += 4 * n)
      if (std::isfinite(rel_[p + d])) widest = std::max(widest, rel_[p + n + d] - rel_[p + d]);
    const Axis& ax = grid.axis(d);
    max_cells_met_ *=
        std::min<std::int64_t>(ax.n, static_cast<std::int64_t>(widest / ax.spacing() + 2 + 1e-6));
  }
  seconds_ = SecondsSince(start);
  progress.End();
}

std::int64_t CellImages::Key(std::int64_t index) const {
  std::int64_t key = 0;
  for (int d = 0; d < dim_; ++d)
    if (key_stride_[d]) key += (index / grid_.stride(d)) % grid_.axis(d).n * key_stride_[d];
  return key;
}

void CellImages::RelativeBox(std::int64_t index, int a, int part, double* lo, double* hi) const {
  const double* rel =
      &rel_[(static_cast<std::size_t>(Key(index)) * num_moves_ + a) * 4 * dim_ + part * 2 * dim_];
  for (int d = 0; d < dim_; ++d) {
    const Axis& ax = grid_.axis(d);
    const double x = ax.node(static_cast<int>((index / grid_.stride(d)) % ax.n));
    lo[d] = x + rel[d];
    hi[d] = x + rel[dim_ + d];
  }
}

}  // namespace frdp::sound
