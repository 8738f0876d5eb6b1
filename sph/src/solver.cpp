#include "slidechain_sph/solver.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <sstream>

namespace slidechain::sph {

namespace {
constexpr size_t kBlock = 2048;
// Loops shorter than these run serially: waking the threads for a parallel region costs about
// 5 us (OMP_WAIT_POLICY=PASSIVE, measured on the 2-core machine), i.e. some 4000 elements of a
// streaming loop but only ~200 particles of a loop over neighbours.
constexpr size_t kParallelMin = 4096;
// Verlet skin as a fraction of the support radius R (measured: see README)
constexpr double kSkin = 0.2;

// The viscosity of a fluid pair in the viscous term, as the sum of the two (the Morris et al.
// 1997 form takes mu_i + mu_j): arithmetic mu_i + mu_j; harmonic 4 mu_i mu_j / (mu_i + mu_j),
// equal to it for equal viscosities and at most 4 min(mu_i, mu_j) (case key viscosity_mean).
inline double pair_mu(double a, double b, bool harmonic) {
  const double s = a + b;
  return harmonic ? (s > 0.0 ? 4.0 * a * b / s : 0.0) : s;
}

template <class T>
void permute(std::vector<T>& a, const std::vector<int32_t>& order, std::vector<T>& tmp) {
  const size_t n = order.size();
  tmp.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t k = 0; k < n; ++k) tmp[k] = a[order[k]];
  a.swap(tmp);
}

// F = (dW/dr) / r = cF (1 - q/2)^3 of the first cnt pairs of a list, from their r^2 parked in
// r2 (q = r / h, hinv2 = 1 / (2 h)): computed for the kept pairs only, after the filter.
inline void set_pair_F(PairF* p, const double* r2, int cnt, double cF, double hinv2) {
  for (int k = 0; k < cnt; ++k) {
    const double b = 1.0 - std::sqrt(r2[k]) * hinv2;
    p[k].F = static_cast<float>(cF * b * b * b);
  }
}
}  // namespace

double block_sum(size_t n, const double* a) {
  const size_t nb = (n + kBlock - 1) / kBlock;
  std::vector<double> part(nb, 0.0);
#pragma omp parallel for schedule(static) if (nb > kParallelMin)
  for (size_t b = 0; b < nb; ++b) {
    double s = 0;
    const size_t e = std::min(n, (b + 1) * kBlock);
    for (size_t i = b * kBlock; i < e; ++i) s += a[i];
    part[b] = s;
  }
  double s = 0;
  for (double p : part) s += p;
  return s;
}

Solver::Solver(const Case& c, const InputParticles& in)
    : c_(c), kernel_(c.h_factor * c.dx), dx_(c.dx), pool_(std::make_unique<WorkPool>()) {
  r2buf_.resize(pool_->threads());
  R_ = kernel_.support();
  eta2_ = 0.01 * kernel_.h * kernel_.h;
  const double g = std::hypot(c_.gx, c_.gy);
  // fluid particles
  const size_t n = in.x.size();
  f_.x = in.x; f_.y = in.y; f_.u = in.u; f_.v = in.v; f_.S = in.S;
  f_.rho.assign(n, 0); f_.p.assign(n, 0); f_.mu.assign(n, 0); f_.gd.assign(n, 0);
  f_.rho0.assign(n, c_.rho0); f_.m.assign(n, 0); f_.ax.assign(n, 0); f_.ay.assign(n, 0);
  f_.drho.assign(n, 0); f_.id.resize(n);
  for (size_t i = 0; i < n; ++i) {
    f_.id[i] = static_cast<int32_t>(i);
    if (c_.density_eq16) f_.rho0[i] = bulk_density(c_.porosity, c_.rho_p, c_.rho_water, f_.S[i]);
    f_.m[i] = f_.rho0[i] * dx_ * dx_;
  }
  double ymin = 1e300, ymax = -1e300;
  for (size_t i = 0; i < n; ++i) { ymin = std::min(ymin, f_.y[i]); ymax = std::max(ymax, f_.y[i]); }
  c0_ = c_.sound_speed;
  if (!(c0_ > 0)) {
    const double H = ymax - ymin + dx_;
    if (!(g * H > 0)) throw CaseError(c_.source + ": key 'sound_speed' is required when gravity is zero");
    c0_ = 10.0 * std::sqrt(2.0 * g * H);
  }
  // walls: given as particles and generated from polylines
  w_.x = in.wx; w_.y = in.wy; w_.nx = in.wnx; w_.ny = in.wny; w_.dist = in.wdist;
  walls_have_normals_ = in.wx.empty() || in.walls_have_normals;
  const int layers = c_.wall_layers > 0 ? c_.wall_layers : static_cast<int>(std::ceil(R_ / dx_ - 1e-9));
  generate_wall_particles(c_.polylines, dx_, layers, c_.periodic_x, c_.periodic_x0, c_.periodic_x1, w_.x, w_.y,
                          w_.nx, w_.ny, w_.dist);
  const size_t nw = w_.size();
  w_.p.assign(nw, 0); w_.pr.assign(nw, 0); w_.rho.assign(nw, c_.rho0); w_.ug.assign(nw, 0); w_.vg.assign(nw, 0);
  if (c_.periodic_x)
    for (size_t i = 0; i < n; ++i)
      if (f_.x[i] < c_.periodic_x0 || f_.x[i] >= c_.periodic_x1)
        throw CaseError(c_.source + ": fluid particle at x = " + std::to_string(f_.x[i]) + " lies outside 'periodic_x'");

  // initial pressure: given, or hydrostatic below the local free surface (columns of width dx)
  if (in.has_p) {
    f_.p = in.p;
  } else if (c_.init_hydrostatic && c_.gy < 0) {
    double xmin = 1e300;
    for (size_t i = 0; i < n; ++i) xmin = std::min(xmin, f_.x[i]);
    std::vector<double> top;
    std::vector<long> bin(n);
    for (size_t i = 0; i < n; ++i) {
      bin[i] = static_cast<long>(std::floor((f_.x[i] - xmin) / dx_ + 0.5));
      if (bin[i] >= static_cast<long>(top.size())) top.resize(bin[i] + 1, -1e300);
      top[bin[i]] = std::max(top[bin[i]], f_.y[i]);
    }
    for (size_t i = 0; i < n; ++i) f_.p[i] = f_.rho0[i] * (-c_.gy) * (top[bin[i]] + 0.5 * dx_ - f_.y[i]);
  }
  for (size_t i = 0; i < n; ++i) {
    const double B = c0_ * c0_ * f_.rho0[i] / c_.eos_gamma;
    f_.rho[i] = f_.rho0[i] * std::pow(std::max(1.0 + f_.p[i] / B, 1e-3), 1.0 / c_.eos_gamma);
    f_.p[i] = B * (std::pow(f_.rho[i] / f_.rho0[i], c_.eos_gamma) - 1.0);
  }
  f_.V.resize(n);
  f_.P.resize(n);
  f_.rr.resize(n);
  for (size_t i = 0; i < n; ++i) {
    f_.V[i] = f_.m[i] / f_.rho[i];
    f_.P[i] = f_.p[i] / (f_.rho[i] * f_.rho[i]);
    f_.rr[i] = f_.rho[i] / f_.rho0[i];
  }

  // domain and grid
  double dom[4] = {0.0, 0.0, 0.0, 0.0};
  if (c_.has_domain) {
    std::copy(c_.domain, c_.domain + 4, dom);
  } else {
    double b[4] = {1e300, -1e300, 1e300, -1e300};
    auto add = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
      for (size_t i = 0; i < xs.size(); ++i) {
        b[0] = std::min(b[0], xs[i]); b[1] = std::max(b[1], xs[i]);
        b[2] = std::min(b[2], ys[i]); b[3] = std::max(b[3], ys[i]);
      }
    };
    add(f_.x, f_.y);
    add(w_.x, w_.y);
    const double margin = 0.5 * std::max(b[1] - b[0], b[3] - b[2]) + 2 * R_;
    dom[0] = b[0] - margin; dom[1] = b[1] + margin; dom[2] = b[2] - margin; dom[3] = b[3] + margin;
  }
  double skin = kSkin * R_;
  if (c_.periodic_x) {
    dom[0] = c_.periodic_x0; dom[1] = c_.periodic_x1;
    // a short period limits the skin: the 5 x 5 block needs at least 5 cells of (R + skin) / 2
    skin = std::max(0.0, std::min(skin, 0.999 * 0.4 * (dom[1] - dom[0]) - R_));
  }
  verlet_.set_skin(skin);
  c_.domain[0] = dom[0]; c_.domain[1] = dom[1]; c_.domain[2] = dom[2]; c_.domain[3] = dom[3];
  // half-size cells (5 x 5 block) of the Verlet radius R + skin
  grid_ = Grid::make(dom[0], dom[1], dom[2], dom[3], R_ + skin, c_.periodic_x, 2);
  wall_cells_.build(grid_, w_.x.data(), w_.y.data(), nw);
  if (c_.wall_clearance > 0 && !c_.polylines.empty() && !c_.periodic_x)
    guard_.build(c_.polylines, R_, dom[0], dom[1], dom[2], dom[3]);
  // store walls in cell order for locality
  {
    const std::vector<int32_t> order = wall_cells_.order();
    std::vector<double> tmp;
    for (auto* a : {&w_.x, &w_.y, &w_.nx, &w_.ny, &w_.dist, &w_.p, &w_.pr, &w_.rho, &w_.ug, &w_.vg}) permute(*a, order, tmp);
    wall_cells_.build(grid_, w_.x.data(), w_.y.data(), nw);
  }
  remove_escaped();
}

void Solver::remove_escaped() {
  const size_t n = f_.size();
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool in = f_.x[i] >= c_.domain[0] && f_.x[i] <= c_.domain[1] && f_.y[i] >= c_.domain[2] &&
                    f_.y[i] <= c_.domain[3];
    if (!in) {
      removed_mass_ += f_.m[i];
      continue;
    }
    if (k != i) {
      for (auto* a : {&f_.x, &f_.y, &f_.u, &f_.v, &f_.rho, &f_.p, &f_.mu, &f_.gd, &f_.S, &f_.rho0, &f_.m, &f_.ax,
                      &f_.ay, &f_.drho, &f_.V, &f_.P, &f_.rr})
        (*a)[k] = (*a)[i];
      f_.id[k] = f_.id[i];
    }
    ++k;
  }
  if (k != n) {
    verlet_.invalidate();  // indices changed
    removed_ += static_cast<long>(n - k);
    for (auto* a : {&f_.x, &f_.y, &f_.u, &f_.v, &f_.rho, &f_.p, &f_.mu, &f_.gd, &f_.S, &f_.rho0, &f_.m, &f_.ax,
                    &f_.ay, &f_.drho, &f_.V, &f_.P, &f_.rr})
      a->resize(k);
    f_.id.resize(k);
  }
}

// A rebuild of the Verlet lists: the fluid is re-sorted by cell first (the pair loops then walk
// memory in order), then the lists are searched around the new positions.
void Solver::build_verlet() {
  const size_t n = f_.size();
  fluid_cells_.build(grid_, f_.x.data(), f_.y.data(), n);
  const std::vector<int32_t>& order = fluid_cells_.order();
  bool identity = true;
  for (size_t k = 0; k < n && identity; ++k) identity = order[k] == static_cast<int32_t>(k);
  if (!identity) {
    const std::vector<int32_t>& ord = order;
    std::vector<double>* arrays[] = {&f_.x, &f_.y, &f_.u, &f_.v, &f_.rho, &f_.p, &f_.mu, &f_.gd, &f_.S, &f_.rho0,
                                     &f_.m, &f_.ax, &f_.ay, &f_.drho, &f_.V, &f_.P, &f_.rr};
    constexpr int na = sizeof(arrays) / sizeof(arrays[0]);
    scratch_.resize(na);
    for (int a = 0; a < na; ++a) scratch_[a].resize(n);
    perm_tmp_.resize(n);
    pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t, int) {
      for (int a = 0; a < na; ++a) {
        const double* src = arrays[a]->data();
        double* dst = scratch_[a].data();
        for (size_t k = b_; k < e_; ++k) dst[k] = src[ord[k]];
      }
      for (size_t k = b_; k < e_; ++k) perm_tmp_[k] = f_.id[ord[k]];
    });
    for (int a = 0; a < na; ++a) arrays[a]->swap(scratch_[a]);
    f_.id.swap(perm_tmp_);
    fluid_cells_.points_sorted();  // same buckets, now in place
  }
  verlet_.build(grid_, fluid_cells_, f_.x.data(), f_.y.data(), n, wall_cells_, w_.x.data(), w_.y.data(), R_,
                *pool_);
  // the pair lists of a step are subsets of these: same capacity
  stride_ff_ = verlet_.fluid_stride();
  stride_fw_ = verlet_.wall_stride();
}

// The fluid pairs of particle i within R, from its Verlet candidates: branch-free filter (a kept
// one advances the write position; a list never outgrows its candidates), r^2 parked in r2b and
// F = (dW/dr) / r = cF (1 - q/2)^3 computed for the kept ones only. Run inside the continuity
// loop, so that the list is still in L1 when its sums read it.
inline int Solver::fluid_row(size_t i, double* r2b) {
  const double* fx = f_.x.data();
  const double* fy = f_.y.data();
  const double xi = fx[i], yi = fy[i], R2 = R_ * R_;
  const bool per = grid_.periodic_x;
  const int32_t* lf = verlet_.fluid(i);
  PairF* pf = &ff_[i * stride_ff_];
  int cf = 0;
  for (int k = 0, e = verlet_.fluid_count(i); k < e; ++k) {
    const int j = lf[k];
    const double ddx = per ? grid_.wrap_dx(xi - fx[j]) : xi - fx[j], ddy = yi - fy[j];
    const double r2 = ddx * ddx + ddy * ddy;
    pf[cf].j = j;
    pf[cf].dx = static_cast<float>(ddx);
    pf[cf].dy = static_cast<float>(ddy);
    r2b[cf] = r2;
    cf += r2 < R2;
  }
  set_pair_F(pf, r2b, cf, kernel_.cF, 0.5 * kernel_.inv_h);
  nff_[i] = cf;
  return cf;
}

// Wall pairs of the step from the Verlet candidates (the fluid pairs are filtered in
// continuity_and_shear()), and the wall -> fluid lists.
void Solver::build_neighbours() {
  if (verlet_.stale(grid_, f_.x.data(), f_.y.data(), f_.size(), *pool_)) build_verlet();
  const size_t n = f_.size();
  const double R2 = R_ * R_;
  const bool per = grid_.periodic_x;
  const bool normals = walls_have_normals_ && !w_.nx.empty();
  const double cF = kernel_.cF, hinv2 = 0.5 * kernel_.inv_h;
  const auto& K = kernel_;
  const double* fx = f_.x.data();
  const double* fy = f_.y.data();
  const double* wx = w_.x.data();
  const double* wy = w_.y.data();
  const double* wnx = normals ? w_.nx.data() : nullptr;
  const double* wny = normals ? w_.ny.data() : nullptr;
  // The stored candidates are filtered without branches (a kept one advances the write
  // position; a list never outgrows its candidates); r^2 is parked in a per-thread buffer and
  // F computed for the kept ones only (set_pair_F).
  const int sff = stride_ff_, sfw = stride_fw_;
  ff_.resize(n * sff);  // filled by continuity_and_shear() (fluid_row)
  fw_.resize(n * sfw);
  fw_W_.resize(n * sfw);
  nff_.resize(n);
  nfw_.resize(n);
  const size_t r2need = std::max(sff, sfw);
  for (auto& b : r2buf_) if (b.size() < r2need) b.resize(r2need);
  pool_->run(n, kChunk, [&](size_t b_, size_t e_, size_t, int tid) {
    double* r2b = r2buf_[tid].data();
    for (size_t i = b_; i < e_; ++i) {
      const double xi = fx[i], yi = fy[i];
      const int32_t* lw = verlet_.walls(i);
      PairF* pw = &fw_[i * sfw];
      int cw = 0;
      for (int k = 0, e = verlet_.wall_count(i); k < e; ++k) {
        const int j = lw[k];
        const double ddx = per ? grid_.wrap_dx(xi - wx[j]) : xi - wx[j], ddy = yi - wy[j];
        const double r2 = ddx * ddx + ddy * ddy;
        // a wall particle acts only on fluid in front of it (on the side its normal points
        // to): fluid that has run off the end of a terrain polyline falls past it freely
        const bool front = !normals || !(ddx * wnx[j] + ddy * wny[j] < 0.0);
        pw[cw].j = j;
        pw[cw].dx = static_cast<float>(ddx);
        pw[cw].dy = static_cast<float>(ddy);
        r2b[cw] = r2;
        cw += (r2 < R2) & front;
      }
      set_pair_F(pw, r2b, cw, cF, hinv2);
      float* pWw = &fw_W_[i * sfw];
      for (int k = 0; k < cw; ++k) pWw[k] = static_cast<float>(K.W(std::sqrt(r2b[k])));
      nfw_[i] = cw;
    }
  });
  // Active walls (those with a fluid neighbour) and their fluid lists: the transpose of the
  // fluid -> wall lists (the same pairs under the same one-sided rule, r_w - r_f = -(r_f - r_w)
  // exactly); visiting the fluid in index order gives each wall its neighbours in increasing
  // index order, the order a search around the wall would give.
  const size_t nwall = w_.size();
  wall_slot_.assign(nwall, -1);
  std::vector<int32_t>& cnt = perm_tmp_;  // free again here
  cnt.assign(nwall, 0);
  for (size_t i = 0; i < n; ++i) {
    const PairF* pw = &fw_[i * stride_fw_];
    for (int k = 0, e = nfw_[i]; k < e; ++k) ++cnt[pw[k].j];
  }
  active_walls_.clear();
  int maxwf = 0;
  for (size_t w = 0; w < nwall; ++w)
    if (cnt[w] > 0) {
      wall_slot_[w] = static_cast<int32_t>(active_walls_.size());
      active_walls_.push_back(static_cast<int32_t>(w));
      maxwf = std::max(maxwf, cnt[w]);
    }
  if (maxwf > cap_wf_) cap_wf_ = maxwf + 8;
  stride_wf_ = cap_wf_ + 1;
  const size_t na = active_walls_.size();
  wf_.resize(na * stride_wf_);
  wf_W_.resize(na * stride_wf_);
  nwf_.assign(na, 0);
  for (size_t i = 0; i < n; ++i) {
    const PairF* pw = &fw_[i * stride_fw_];
    const float* pW = &fw_W_[i * stride_fw_];
    for (int k = 0, e = nfw_[i]; k < e; ++k) {
      const int32_t a = wall_slot_[pw[k].j];
      const size_t at = a * static_cast<size_t>(stride_wf_) + nwf_[a]++;
      wf_[at] = {static_cast<int32_t>(i), -pw[k].dx, -pw[k].dy, 0.f};
      wf_W_[at] = pW[k];
    }
  }
}

std::vector<std::pair<int, int>> Solver::fluid_pairs() const {
  std::vector<std::pair<int, int>> out;
  for (size_t i = 0; i < f_.size(); ++i)
    for (int k = 0; k < nff_[i]; ++k) out.emplace_back(static_cast<int>(i), ff_[i * stride_ff_ + k].j);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<int, int>> Solver::wall_pairs() const {
  std::vector<std::pair<int, int>> out;
  for (size_t i = 0; i < f_.size(); ++i)
    for (int k = 0; k < nfw_[i]; ++k) out.emplace_back(static_cast<int>(i), fw_[i * stride_fw_ + k].j);
  std::sort(out.begin(), out.end());
  return out;
}

void Solver::wall_velocity(const std::vector<double>& u, const std::vector<double>& v) {
  const size_t na = active_walls_.size();
  const bool normals = walls_have_normals_;
  const WallBC bc = c_.wall_bc;
  const double ls = bc == WallBC::NavierSlip ? c_.slip_length : 0.0;
  pool_->run(na, kChunk, [&](size_t b_, size_t e_, size_t, int) {
    for (size_t a = b_; a < e_; ++a) {
      const int w = active_walls_[a];
      double sw = 0, su = 0, sv = 0, sn = 0;
      const double nxw = normals ? w_.nx[w] : 0.0, nyw = normals ? w_.ny[w] : 0.0;
      for (int k = 0; k < nwf_[a]; ++k) {
        const PairF& q = wf_[a * stride_wf_ + k];
        const double W = wf_W_[a * stride_wf_ + k];
        sw += W; su += W * u[q.j]; sv += W * v[q.j];
        sn -= W * (q.dx * nxw + q.dy * nyw);  // distance of the fluid neighbour in front of w
      }
      double ue = sw > 0 ? su / sw : 0.0, ve = sw > 0 ? sv / sw : 0.0;
      double ug, vg;
      if (!normals) {
        if (bc == WallBC::FreeSlip) { ug = ue; vg = ve; } else { ug = -ue; vg = -ve; }
      } else {
        // tangential ghost velocity alpha * u_t: alpha = -1 no-slip (Adami 2012), +1 free slip,
        // (l_s - d) / (l_s + d) for a Navier slip length l_s (linear profile through the wall
        // particle at distance d behind the wall surface). Normal component mirrored.
        const double un = ue * nxw + ve * nyw;
        const double utx = ue - un * nxw, uty = ve - un * nyw;
        double alpha = 1.0;                       // free slip
        if (bc == WallBC::NoSlip) alpha = -1.0;   // Adami et al. (2012)
        if (bc == WallBC::NavierSlip) {
          // linear tangential profile u(n) = G (l_s + n) from the wall surface (n = 0), through
          // the Shepard mean u_e at the weighted mean fluid distance d_f, to the wall particle
          // at n = -d (Navier condition u_s = l_s du/dn). Clamped as in Morris et al. (1997).
          const double d = w_.dist[w];
          const double df = std::max(sn / std::max(sw, 1e-300) - d, 0.25 * dx_);
          alpha = std::max((ls - d) / (ls + df), -1.5);
        }
        ug = alpha * utx - un * nxw;
        vg = alpha * uty - un * nyw;
      }
      w_.ug[w] = ug;
      w_.vg[w] = vg;
    }
  });
}

void Solver::continuity_and_shear() {
  const size_t n = f_.size();
  const double Vw = dx_ * dx_;
  const double diff = 2.0 * c_.delta * kernel_.h * c0_;
  const double gx = c_.gx, gy = c_.gy, ic2 = 1.0 / (c0_ * c0_);
  const double *u = f_.u.data(), *v = f_.v.data(), *V = f_.V.data(), *rr = f_.rr.data();
  const double *ug = w_.ug.data(), *vg = w_.vg.data();
  pool_->run(n, kChunk, [&](size_t b_, size_t e_, size_t, int tid) {
    double* r2b = r2buf_[tid].data();
    for (size_t i = b_; i < e_; ++i) {
      const int nf = fluid_row(i, r2b);
      const double ui = u[i], vi = v[i], rhoi = f_.rho[i], r0i = f_.rho0[i], ri = rr[i];
      const double hx = gx * ic2, hy = gy * ic2;
      double div = 0, dif = 0, L00 = 0, L01 = 0, L10 = 0, L11 = 0;
      const PairF* pf = &ff_[i * stride_ff_];
      for (int k = 0; k < nf; ++k) {
        const PairF& q = pf[k];
        const int j = q.j;
        const double Vj = V[j];
        const double F = q.F, qdx = q.dx, qdy = q.dy;
        const double VF = Vj * F;
        const double du = u[j] - ui, dv = v[j] - vi;
        const double dux = du * qdx, duy = du * qdy, dvx = dv * qdx, dvy = dv * qdy;
        // delta-SPH term with the hydrostatic part removed; r0i factored out of the sum
        dif -= (rr[j] - ri + (hx * qdx + hy * qdy)) * VF;
        L00 += VF * dux; L01 += VF * duy;
        L10 += VF * dvx; L11 += VF * dvy;
      }
      // fluid part of -sum_j V_j (v_j - v_i) . grad W_ij: minus the trace of the gradient sum
    div = -(L00 + L11);
    double W00 = 0, W01 = 0, W10 = 0, W11 = 0, wdiv = 0;
      const PairF* pw = &fw_[i * stride_fw_];
      for (int k = 0, e = nfw_[i]; k < e; ++k) {
        const PairF& q = pw[k];
        const double F = q.F, qdx = q.dx, qdy = q.dy;
        wdiv += F * (ui * qdx + vi * qdy);  // static walls
        const double du = ug[q.j] - ui, dv = vg[q.j] - vi;
        W00 += F * du * qdx; W01 += F * du * qdy;
        W10 += F * dv * qdx; W11 += F * dv * qdy;
      }
      div += Vw * wdiv;
      L00 += Vw * W00; L01 += Vw * W01; L10 += Vw * W10; L11 += Vw * W11;
      f_.drho[i] = rhoi * div + diff * r0i * dif;
      const double Dxy = 0.5 * (L01 + L10);
      f_.gd[i] = std::sqrt(2.0 * (L00 * L00 + L11 * L11 + 2.0 * Dxy * Dxy));
    }
  });
}

void Solver::update_state(double dt) {
  const size_t n = f_.size();
  const double gam = c_.eos_gamma, c02 = c0_ * c0_;
  const bool cut = c_.tension_cutoff;
  const double floor = c_.density_floor;
  const RheologyParams& rp = c_.rheology;
  const size_t nch = WorkPool::chunks(n, kChunk);
  std::vector<double> low(nch, 1e300);
  std::vector<long> hits(nch, 0), at(nch, -1);
  pool_->run(n, kChunk, [&](size_t b_, size_t e_, size_t ch, int) {
    double lo = 1e300;
    long k = 0, lo_i = -1;
    for (size_t i = b_; i < e_; ++i) {
      if (dt > 0) f_.rho[i] += dt * f_.drho[i];
      double ratio = f_.rho[i] / f_.rho0[i];
      if (ratio < lo) {
        lo = ratio;
        lo_i = static_cast<long>(i);
      }
      // a particle of a stretching free surface loses density it never regains before its
      // neighbours are back (continuity with a truncated kernel); held at floor * rho0
      if (floor > 0 && ratio < floor) {
        f_.rho[i] = floor * f_.rho0[i];
        ratio = f_.rho[i] / f_.rho0[i];
        ++k;
      }
      const double B = c02 * f_.rho0[i] / gam;
      double p = gam == 7.0 ? B * (std::pow(ratio * ratio * ratio, 2) * ratio - 1.0) : B * (std::pow(ratio, gam) - 1.0);
      if (cut && p < 0.0) p = 0.0;
      f_.p[i] = p;
      f_.mu[i] = apparent_viscosity(rp, f_.gd[i], f_.p[i], f_.S[i]);
      const double irho = 1.0 / f_.rho[i];
      f_.V[i] = f_.m[i] * irho;
      f_.P[i] = f_.p[i] * irho * irho;
      f_.rr[i] = ratio;
    }
    low[ch] = lo;
    hits[ch] = k;
    at[ch] = lo_i;
  });
  double lo = 1e300;
  long lo_i = -1;
  for (size_t ch = 0; ch < nch; ++ch) {
    if (low[ch] < lo) {
      lo = low[ch];
      lo_i = at[ch];
    }
    density_floor_hits_ += hits[ch];
  }
  density_ratio_min_ = std::min(density_ratio_min_, lo);
  // a density that tends to 0 is what the floor is for; one that an update takes to 0 or below
  // has overshot by its whole value: the continuity update is unstable, and a floor would only
  // hide it
  if (lo_i >= 0 && !(lo > 0)) {
    std::ostringstream os;
    os << "the density of particle " << f_.id[lo_i] << " fell to " << lo << " rho0 in one update at step "
       << steps_ << ", t = " << t_ << " s (x = " << f_.x[lo_i] << ", y = " << f_.y[lo_i]
       << " m): the continuity update is unstable";
    throw NumericalError(os.str());
  }
}

void Solver::wall_pressure() {
  const size_t na = active_walls_.size();
  const double gx = c_.gx, gy = c_.gy, gam = c_.eos_gamma, c02 = c0_ * c0_;
  const bool cut = c_.tension_cutoff;
  pool_->run(na, kChunk, [&](size_t b_, size_t e_, size_t, int) {
    for (size_t a = b_; a < e_; ++a) {
      const int w = active_walls_[a];
      double sw = 0, sp = 0, sr = 0, sr0 = 0;
      for (int k = 0; k < nwf_[a]; ++k) {
        const PairF& q = wf_[a * stride_wf_ + k];
        const double W = wf_W_[a * stride_wf_ + k];
        sw += W;
        sp += W * f_.p[q.j];
        sr += W * f_.rho[q.j] * (gx * q.dx + gy * q.dy);  // (g - a_w) . r_wf with static walls
        sr0 += W * f_.rho0[q.j];
      }
      if (sw > 0) {
        const double pw = cut ? std::max((sp + sr) / sw, 0.0) : (sp + sr) / sw;
        const double r0 = sr0 / sw, B = c02 * r0 / gam;
        w_.p[w] = pw;
        w_.rho[w] = r0 * std::pow(std::max(1.0 + pw / B, 1e-3), 1.0 / gam);
        w_.pr[w] = pw / w_.rho[w];
      } else {
        w_.p[w] = 0;
        w_.rho[w] = c_.rho0;
        w_.pr[w] = 0;
      }
    }
  });
}

void Solver::momentum(bool with_viscous) {
  if (with_viscous) momentum_impl<true>();
  else momentum_impl<false>();
}

template <bool Viscous>
void Solver::momentum_impl() {
  const size_t n = f_.size();
  const double Vw = dx_ * dx_, e2 = eta2_;
  const double av = c_.artificial_viscosity, avc = av * kernel_.h * c0_;
  const bool harmonic = c_.harmonic_viscosity;
  const double gx = c_.gx, gy = c_.gy;
  // the bed's Coulomb friction needs the step its velocity change is limited to (none before the first)
  const double dt_step = dt_, mu_bed = dt_ > 0.0 ? c_.wall_friction : 0.0;
  const double *u = f_.u.data(), *v = f_.v.data(), *rho = f_.rho.data(), *P = f_.P.data(), *m = f_.m.data(),
               *mu = f_.mu.data(), *V = f_.V.data();
  const double *wpr = w_.pr.data(), *wrho = w_.rho.data(), *ug = w_.ug.data(), *vg = w_.vg.data();
  pool_->run(n, kChunk, [&](size_t b_, size_t e_, size_t, int) {
    for (size_t i = b_; i < e_; ++i) {
      const double rhoi = rho[i], pi = P[i], mui = mu[i], ui = u[i], vi = v[i];
      const double iri = 1.0 / rhoi;
      double ax = 0, ay = 0, vx = 0, vy = 0;
      const PairF* pf = &ff_[i * stride_ff_];
      for (int k = 0, e = nff_[i]; k < e; ++k) {
        const PairF& q = pf[k];
        const int j = q.j;
        const double mj = m[j], F = q.F, qdx = q.dx, qdy = q.dy;
        const double mF = mj * F;
        double pij = (pi + P[j]) * mF;
        const double du = ui - u[j], dv = vi - v[j];
        if (Viscous || av > 0) {
          const double r2 = qdx * qdx + qdy * qdy, rs = rhoi + rho[j];
          const double inv = 1.0 / ((r2 + e2) * rs);  // the one division of the pair
          if (av > 0) {
            // Monaghan (1992) artificial viscosity, approaching pairs only (vr < 0):
            // -alpha h c0 vr / (rho_mean (r^2 + eta^2)), rho_mean = rs / 2
            // min(vr, 0) without a branch (the sign of vr is unpredictable): exact in binary
            const double vr = du * qdx + dv * qdy, vrn = vr - std::fabs(vr);  // 2 min(vr, 0)
            pij -= avc * vrn * inv * mF;
          }
          if (Viscous) {
            // m_j (mu_i + mu_j) / (rho_i rho_j) F r^2 / (r^2 + eta^2), applied to (v_i - v_j)
            // (viscosity_mean harmonic: 4 mu_i mu_j / (mu_i + mu_j) instead of mu_i + mu_j)
            const double kv = pair_mu(mui, mu[j], harmonic) * V[j] * F * r2 * rs * inv;
            vx += kv * du;
            vy += kv * dv;
          }
        }
        ax -= pij * qdx;
        ay -= pij * qdy;
      }
      if (Viscous) {
        ax += iri * vx;
        ay += iri * vy;
      }
      double wx = 0, wy = 0, wvx = 0, wvy = 0;
      const PairF* pw = &fw_[i * stride_fw_];
      for (int k = 0, e = nfw_[i]; k < e; ++k) {
        const PairF& q = pw[k];
        const int j = q.j;
        const double F = q.F, qdx = q.dx, qdy = q.dy;
        const double rhow = wrho[j];
        const double pij = (rhow * pi + wpr[j]) * F;
        wx -= pij * qdx;
        wy -= pij * qdy;
        if (Viscous) {
          const double r2 = qdx * qdx + qdy * qdy;
          const double kv = F * r2 / (r2 + e2);
          wvx += kv * (ug[j] - ui);
          wvy += kv * (vg[j] - vi);
        }
      }
      ax += Vw * wx;
      ay += Vw * wy;
      if (mu_bed > 0.0) {
        // Coulomb friction of the bed on the wall's normal reaction (walls.friction): the wall
        // pressure force a_w points along the wall normal; the velocity along the wall, normal to
        // a_w, loses mu |a_w| per unit time, at most all of it within the step (no reversal)
        const double awx = Vw * wx, awy = Vw * wy, aw = std::sqrt(awx * awx + awy * awy);
        if (aw > 0.0) {
          const double nx = awx / aw, ny = awy / aw, un = ui * nx + vi * ny;
          const double utx = ui - un * nx, uty = vi - un * ny, ut = std::sqrt(utx * utx + uty * uty);
          if (ut > 0.0) {
            const double af = std::min(mu_bed * aw, ut / dt_step);
            ax -= af * utx / ut;
            ay -= af * uty / ut;
          }
        }
      }
      if (Viscous) {
        const double c = -Vw * 2.0 * mui / rhoi;
        ax += c * wvx;
        ay += c * wvy;
      }
      f_.ax[i] = ax + gx;
      f_.ay[i] = ay + gy;
    }
  });
}

// Backward-Euler viscous step: m_i (v_i - v*_i) = dt m_i sum_j k_ij (v_j - v_i), with lagged
// viscosity and lagged wall ghost velocities; the matrix is symmetric positive definite.
void Solver::implicit_viscous(double dt) {
  const size_t n = f_.size();
  const bool harmonic = c_.harmonic_viscosity;
  const double Vw = dx_ * dx_, e2 = eta2_;
  wall_velocity(f_.u, f_.v);
  kff_.resize(n * stride_ff_);
  kfw_.resize(n);  // sum_w k_iw
  std::vector<double> diag(n), bx(n), by(n);
  pool_->run(n, kChunk, [&](size_t b_, size_t e_, size_t, int) {
    for (size_t i = b_; i < e_; ++i) {
      const double rhoi = f_.rho[i], mui = f_.mu[i];
      double S = 0;
      const PairF* pf = &ff_[i * stride_ff_];
      for (int k = 0, e = nff_[i]; k < e; ++k) {
        const PairF& q = pf[k];
        const int j = q.j;
        const double r2 = double(q.dx) * q.dx + double(q.dy) * q.dy;
        const double kv = -f_.m[j] * pair_mu(mui, f_.mu[j], harmonic) / (rhoi * f_.rho[j]) * q.F * r2 / (r2 + e2);
        kff_[i * stride_ff_ + k] = kv;
        S += kv;
      }
      double Sw = 0, wu = 0, wv = 0;
      const PairF* pw = &fw_[i * stride_fw_];
      for (int k = 0, e = nfw_[i]; k < e; ++k) {
        const PairF& q = pw[k];
        const double r2 = double(q.dx) * q.dx + double(q.dy) * q.dy;
        const double kv = -Vw * 2.0 * mui / rhoi * q.F * r2 / (r2 + e2);
        Sw += kv;
        wu += kv * w_.ug[q.j];
        wv += kv * w_.vg[q.j];
      }
      const double mi = f_.m[i];
      diag[i] = mi * (1.0 + dt * (S + Sw));
      bx[i] = mi * (f_.u[i] + dt * wu);
      by[i] = mi * (f_.v[i] + dt * wv);
    }
  });
  auto apply = [&](const std::vector<double>& px, const std::vector<double>& py, std::vector<double>& qx,
                   std::vector<double>& qy) {
    pool_->run(n, kChunk, [&](size_t b_, size_t e_, size_t, int) {
      for (size_t i = b_; i < e_; ++i) {
        double sx = 0, sy = 0;
        const PairF* pf = &ff_[i * stride_ff_];
        const double* kk = &kff_[i * stride_ff_];
        for (int k = 0, e = nff_[i]; k < e; ++k) {
          sx += kk[k] * px[pf[k].j];
          sy += kk[k] * py[pf[k].j];
        }
        const double mi = f_.m[i];
        qx[i] = diag[i] * px[i] - dt * mi * sx;
        qy[i] = diag[i] * py[i] - dt * mi * sy;
      }
    });
  };
  std::vector<double> xx = f_.u, xy = f_.v, rx(n), ry(n), zx(n), zy(n), px(n), py(n), qx(n), qy(n), tmp(n);
  auto dot2 = [&](const std::vector<double>& a1, const std::vector<double>& b1, const std::vector<double>& a2,
                  const std::vector<double>& b2) {
    pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t, int) {
      for (size_t i = b_; i < e_; ++i) tmp[i] = a1[i] * b1[i] + a2[i] * b2[i];
    });
    return block_sum(n, tmp.data());
  };
  apply(xx, xy, qx, qy);
  pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t, int) {
    for (size_t i = b_; i < e_; ++i) {
      rx[i] = bx[i] - qx[i]; ry[i] = by[i] - qy[i];
      zx[i] = rx[i] / diag[i]; zy[i] = ry[i] / diag[i];
      px[i] = zx[i]; py[i] = zy[i];
    }
  });
  const double bnorm = std::sqrt(dot2(bx, bx, by, by));
  double rz = dot2(rx, zx, ry, zy);
  int it = 0;
  for (; it < c_.cg_max_iterations; ++it) {
    const double rn = std::sqrt(dot2(rx, rx, ry, ry));
    if (rn <= c_.cg_tolerance * bnorm || rn == 0.0) break;
    apply(px, py, qx, qy);
    const double alpha = rz / dot2(px, qx, py, qy);
    pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t, int) {
      for (size_t i = b_; i < e_; ++i) {
        xx[i] += alpha * px[i]; xy[i] += alpha * py[i];
        rx[i] -= alpha * qx[i]; ry[i] -= alpha * qy[i];
        zx[i] = rx[i] / diag[i]; zy[i] = ry[i] / diag[i];
      }
    });
    const double rz_new = dot2(rx, zx, ry, zy);
    const double beta = rz_new / rz;
    rz = rz_new;
    pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t, int) {
      for (size_t i = b_; i < e_; ++i) {
        px[i] = zx[i] + beta * px[i];
        py[i] = zy[i] + beta * py[i];
      }
    });
  }
  cg_iters_total_ += it;
  f_.u.swap(xx);
  f_.v.swap(xy);
}

double Solver::choose_dt() const {
  const size_t n = f_.size();
  const size_t nch = WorkPool::chunks(n, kStream);
  std::vector<double> part(3 * nch, 0.0);
  pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t ch, int) {
    double v2 = 0, a2 = 0, nu = 0;
    for (size_t i = b_; i < e_; ++i) {
      v2 = std::max(v2, f_.u[i] * f_.u[i] + f_.v[i] * f_.v[i]);
      a2 = std::max(a2, f_.ax[i] * f_.ax[i] + f_.ay[i] * f_.ay[i]);
      nu = std::max(nu, f_.mu[i] / f_.rho[i]);
    }
    part[3 * ch] = v2; part[3 * ch + 1] = a2; part[3 * ch + 2] = nu;
  });
  double v2 = 0, a2 = 0, nu = 0;
  for (size_t ch = 0; ch < nch; ++ch) {
    v2 = std::max(v2, part[3 * ch]); a2 = std::max(a2, part[3 * ch + 1]); nu = std::max(nu, part[3 * ch + 2]);
  }
  const double h = kernel_.h;
  double dt = c_.cfl * h / (c0_ + std::sqrt(v2));
  if (a2 > 0) dt = std::min(dt, c_.force_factor * std::sqrt(h / std::sqrt(a2)));
  if (c_.viscous_solver == ViscousSolver::Explicit && nu > 0) dt = std::min(dt, c_.viscous_factor * h * h / nu);
  return dt;
}

void Solver::check_finite() const {
  const size_t n = f_.size();
  const size_t nch = WorkPool::chunks(n, kStream);
  std::vector<char> badc(nch, 0);
  pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t ch, int) {
    char b = 0;
    for (size_t i = b_; i < e_; ++i)
      if (!std::isfinite(f_.u[i]) || !std::isfinite(f_.v[i]) || !std::isfinite(f_.rho[i]) ||
          !std::isfinite(f_.x[i]) || !std::isfinite(f_.y[i]))
        b = 1;
    badc[ch] = b;
  });
  int bad = 0;
  for (char b : badc) bad |= b;
  if (bad) {
    std::ostringstream os;
    os << "non-finite particle state at step " << steps_ << ", t = " << t_ << " s";
    throw NumericalError(os.str());
  }
}

void Solver::step() {
  const bool implicit = c_.viscous_solver == ViscousSolver::Implicit;
  if (!initialised_) {
    build_neighbours();
    wall_velocity(f_.u, f_.v);
    continuity_and_shear();
    update_state(0.0);
    wall_pressure();
    momentum(!implicit);
    initialised_ = true;
  }
  double dt = choose_dt();
  // a time step a million times below the acoustic one means velocities or accelerations that
  // are finite but meaningless (a run that has blown up): fail loudly instead of crawling
  if (!(dt > 1e-6 * c_.cfl * kernel_.h / c0_)) {
    std::ostringstream os;
    os << "time step collapsed to " << dt << " s at step " << steps_ << ", t = " << t_
       << " s (acoustic step " << c_.cfl * kernel_.h / c0_ << " s): the run has blown up";
    throw NumericalError(os.str());
  }
  const double left = c_.end_time - t_;
  if (left > 0 && dt > left) dt = left;
  if (left > 0 && dt > 0.5 * left && dt < left) dt = 0.5 * left;  // avoid a tiny last step
  dt_ = dt;
  const size_t n0 = f_.size();
  const double x0 = c_.periodic_x0, L = c_.periodic_x1 - c_.periodic_x0;
  const bool per = c_.periodic_x;
  pool_->run(n0, kStream, [&](size_t b_, size_t e_, size_t, int) {
    for (size_t i = b_; i < e_; ++i) {
      f_.u[i] += 0.5 * dt * f_.ax[i];
      f_.v[i] += 0.5 * dt * f_.ay[i];
      f_.x[i] += dt * f_.u[i];
      f_.y[i] += dt * f_.v[i];
      if (per) {
        if (f_.x[i] >= x0 + L) f_.x[i] -= L;
        else if (f_.x[i] < x0) f_.x[i] += L;
      }
    }
  });
  if (!guard_.empty()) {
    const double clear = c_.wall_clearance * dx_;
    const size_t nch = WorkPool::chunks(n0, kStream);
    std::vector<long> moved(nch, 0);
    pool_->run(n0, kStream, [&](size_t b_, size_t e_, size_t ch, int) {
      long k = 0;
      for (size_t i = b_; i < e_; ++i) k += guard_.correct(f_.x[i], f_.y[i], f_.u[i], f_.v[i], clear, c_.wall_friction);
      moved[ch] = k;
    });
    for (long k : moved) wall_corrections_ += k;
  }
  check_finite();
  remove_escaped();
  build_neighbours();
  wall_velocity(f_.u, f_.v);
  continuity_and_shear();
  update_state(dt);
  wall_pressure();
  momentum(!implicit);
  const size_t n = f_.size();
  pool_->run(n, kStream, [&](size_t b_, size_t e_, size_t, int) {
    for (size_t i = b_; i < e_; ++i) {
      f_.u[i] += 0.5 * dt * f_.ax[i];
      f_.v[i] += 0.5 * dt * f_.ay[i];
    }
  });
  if (implicit) implicit_viscous(dt);
  t_ += dt;
  ++steps_;
  check_finite();
}

double Solver::kinetic_energy() const {
  const size_t n = f_.size();
  std::vector<double> e(n);
  for (size_t i = 0; i < n; ++i) e[i] = 0.5 * f_.m[i] * (f_.u[i] * f_.u[i] + f_.v[i] * f_.v[i]);
  return block_sum(n, e.data());
}

double Solver::front() const { return front_at(c_.front_mass_fraction); }

double Solver::front_at(double fraction) const {
  const size_t n = f_.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double sgn = c_.front_positive_x ? 1.0 : -1.0;
  if (fraction <= 0) {
    if (c_.front_positive_x) return *std::max_element(f_.x.begin(), f_.x.end()) + 0.5 * dx_;
    return *std::min_element(f_.x.begin(), f_.x.end()) - 0.5 * dx_;
  }
  // farthest first along the travel direction; ties broken by particle id (deterministic)
  std::vector<int32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = static_cast<int32_t>(i);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const double xa = sgn * f_.x[a], xb = sgn * f_.x[b];
    return xa != xb ? xa > xb : f_.id[a] < f_.id[b];
  });
  // mass that left the domain ran off ahead of the front (off the end of the bed): it stays
  // counted beyond it, so the front does not jump back when a particle leaves
  double total = removed_mass_;
  for (size_t i = 0; i < n; ++i) total += f_.m[i];
  double beyond = removed_mass_;
  if (beyond > fraction * total) return f_.x[order[0]] + sgn * 0.5 * dx_;
  for (size_t k = 0; k < n; ++k) {
    beyond += f_.m[order[k]];
    if (beyond > fraction * total) return f_.x[order[k]] + sgn * 0.5 * dx_;
  }
  return f_.x[order[n - 1]] + sgn * 0.5 * dx_;
}

double Solver::max_height() const {
  if (f_.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return *std::max_element(f_.y.begin(), f_.y.end()) + 0.5 * dx_;
}

}  // namespace slidechain::sph
