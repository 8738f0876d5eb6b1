#include "slidechain_sph/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <sstream>

namespace slidechain::sph {

namespace {
constexpr size_t kBlock = 2048;
// loops shorter than this run serially: thread start-up and barriers cost more than they save
constexpr size_t kParallelMin = 1500;

template <class T>
void permute(std::vector<T>& a, const std::vector<int32_t>& order, std::vector<T>& tmp) {
  const size_t n = order.size();
  tmp.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t k = 0; k < n; ++k) tmp[k] = a[order[k]];
  a.swap(tmp);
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
    : c_(c), kernel_(c.h_factor * c.dx), dx_(c.dx) {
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
  w_.p.assign(nw, 0); w_.rho.assign(nw, c_.rho0); w_.ug.assign(nw, 0); w_.vg.assign(nw, 0);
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
  for (size_t i = 0; i < n; ++i) {
    f_.V[i] = f_.m[i] / f_.rho[i];
    f_.P[i] = f_.p[i] / (f_.rho[i] * f_.rho[i]);
  }

  // domain and grid
  double dom[4];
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
  if (c_.periodic_x) { dom[0] = c_.periodic_x0; dom[1] = c_.periodic_x1; }
  c_.domain[0] = dom[0]; c_.domain[1] = dom[1]; c_.domain[2] = dom[2]; c_.domain[3] = dom[3];
  // half-size cells (5 x 5 block): 30 % fewer candidate pairs than 3 x 3 cells of size 2h
  grid_ = Grid::make(dom[0], dom[1], dom[2], dom[3], R_, c_.periodic_x, 2);
  wall_cells_.build(grid_, w_.x.data(), w_.y.data(), nw);
  // store walls in cell order for locality
  {
    const std::vector<int32_t> order = wall_cells_.order();
    std::vector<double> tmp;
    for (auto* a : {&w_.x, &w_.y, &w_.nx, &w_.ny, &w_.dist, &w_.p, &w_.rho, &w_.ug, &w_.vg}) permute(*a, order, tmp);
    wall_cells_.build(grid_, w_.x.data(), w_.y.data(), nw);
  }
  wall_flag_.assign(nw, 0);
  remove_escaped();
}

void Solver::remove_escaped() {
  const size_t n = f_.size();
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool in = f_.x[i] >= c_.domain[0] && f_.x[i] <= c_.domain[1] && f_.y[i] >= c_.domain[2] &&
                    f_.y[i] <= c_.domain[3];
    if (!in) continue;
    if (k != i) {
      for (auto* a : {&f_.x, &f_.y, &f_.u, &f_.v, &f_.rho, &f_.p, &f_.mu, &f_.gd, &f_.S, &f_.rho0, &f_.m, &f_.ax,
                      &f_.ay, &f_.drho, &f_.V, &f_.P})
        (*a)[k] = (*a)[i];
      f_.id[k] = f_.id[i];
    }
    ++k;
  }
  if (k != n) {
    removed_ += static_cast<long>(n - k);
    for (auto* a : {&f_.x, &f_.y, &f_.u, &f_.v, &f_.rho, &f_.p, &f_.mu, &f_.gd, &f_.S, &f_.rho0, &f_.m, &f_.ax,
                    &f_.ay, &f_.drho, &f_.V, &f_.P})
      a->resize(k);
    f_.id.resize(k);
  }
}

void Solver::build_neighbours() {
  const size_t n = f_.size();
  fluid_cells_.build(grid_, f_.x.data(), f_.y.data(), n);
  const std::vector<int32_t>& order = fluid_cells_.order();
  bool identity = true;
  for (size_t k = 0; k < n && identity; ++k) identity = order[k] == static_cast<int32_t>(k);
  if (!identity) {
    const std::vector<int32_t> ord = order;
    std::vector<double>* arrays[] = {&f_.x, &f_.y, &f_.u, &f_.v, &f_.rho, &f_.p, &f_.mu, &f_.gd, &f_.S, &f_.rho0,
                                     &f_.m, &f_.ax, &f_.ay, &f_.drho, &f_.V, &f_.P};
    constexpr int na = sizeof(arrays) / sizeof(arrays[0]);
    scratch_.resize(na);
    perm_tmp_.resize(n);
#pragma omp parallel if (n > kParallelMin)
    {
      for (int a = 0; a < na; ++a) {
#pragma omp single
        scratch_[a].resize(n);
        const std::vector<double>& src = *arrays[a];
        std::vector<double>& dst = scratch_[a];
#pragma omp for schedule(static)
        for (size_t k = 0; k < n; ++k) dst[k] = src[ord[k]];
      }
#pragma omp for schedule(static)
      for (size_t k = 0; k < n; ++k) perm_tmp_[k] = f_.id[ord[k]];
    }
    for (int a = 0; a < na; ++a) arrays[a]->swap(scratch_[a]);
    f_.id.swap(perm_tmp_);
    fluid_cells_.build(grid_, f_.x.data(), f_.y.data(), n);
  }
  const double R2 = R_ * R_;
  const std::vector<int32_t>& fstart = fluid_cells_.cell_start();
  const std::vector<int32_t>& wstart = wall_cells_.cell_start();
  const std::vector<int32_t>& worder = wall_cells_.order();
  const int nx = grid_.nx, ny = grid_.ny;
  const bool per = grid_.periodic_x;
  const int reach = grid_.reach;
  const bool normals = walls_have_normals_ && !w_.nx.empty();
  const auto& K = kernel_;
  for (;;) {
    ff_.resize(n * cap_ff_);
    fw_.resize(n * cap_fw_);
    nff_.assign(n, 0);
    nfw_.assign(n, 0);
    int maxff = 0, maxfw = 0;
#pragma omp parallel for schedule(static) if (n > kParallelMin) reduction(max : maxff, maxfw)
    for (size_t i = 0; i < n; ++i) {
      const double xi = f_.x[i], yi = f_.y[i];
      const int cx = grid_.cx(xi), cy = grid_.cy(yi);
      int cf = 0, cw = 0;
      PairF* pf = &ff_[i * cap_ff_];
      PairF* pw = &fw_[i * cap_fw_];
      // candidate ranges: one contiguous run of cells per row (single cells when periodic)
      int rb[25], re[25], wb[25], we[25], nr = 0;
      for (int jy = cy - reach; jy <= cy + reach; ++jy) {
        if (jy < 0 || jy >= ny) continue;
        if (!per) {
          const int c0 = jy * nx + std::max(cx - reach, 0), c1 = jy * nx + std::min(cx + reach, nx - 1);
          rb[nr] = fstart[c0]; re[nr] = fstart[c1 + 1];
          wb[nr] = wstart[c0]; we[nr] = wstart[c1 + 1];
          ++nr;
        } else {
          for (int k = -reach; k <= reach; ++k) {
            const int c = jy * nx + ((cx + k) % nx + nx) % nx;
            rb[nr] = fstart[c]; re[nr] = fstart[c + 1];
            wb[nr] = wstart[c]; we[nr] = wstart[c + 1];
            ++nr;
          }
        }
      }
      for (int r = 0; r < nr; ++r) {
        for (int j = rb[r]; j < re[r]; ++j) {
          const double ddx = per ? grid_.wrap_dx(xi - f_.x[j]) : xi - f_.x[j], ddy = yi - f_.y[j];
          const double r2 = ddx * ddx + ddy * ddy;
          if (r2 >= R2 || j == static_cast<int>(i)) continue;
          if (cf < cap_ff_) pf[cf] = {j, static_cast<float>(ddx), static_cast<float>(ddy),
                                      static_cast<float>(K.F(std::sqrt(r2)))};
          ++cf;
        }
        for (int s = wb[r]; s < we[r]; ++s) {
          const int j = worder[s];
          const double ddx = per ? grid_.wrap_dx(xi - w_.x[j]) : xi - w_.x[j], ddy = yi - w_.y[j];
          const double r2 = ddx * ddx + ddy * ddy;
          if (r2 >= R2) continue;
          // a wall particle acts only on fluid in front of it (on the side its normal points
          // to): fluid that has run off the end of a terrain polyline falls past it freely
          if (normals && ddx * w_.nx[j] + ddy * w_.ny[j] < 0.0) continue;
          if (cw < cap_fw_) pw[cw] = {j, static_cast<float>(ddx), static_cast<float>(ddy),
                                      static_cast<float>(K.F(std::sqrt(r2)))};
          ++cw;
        }
      }
      nff_[i] = cf;
      nfw_[i] = cw;
      maxff = std::max(maxff, cf);
      maxfw = std::max(maxfw, cw);
    }
    if (maxff <= cap_ff_ && maxfw <= cap_fw_) break;
    cap_ff_ = std::max(cap_ff_, maxff + 8);
    cap_fw_ = std::max(cap_fw_, maxfw + 8);
  }
  // active walls: those with at least one fluid neighbour
  std::fill(wall_flag_.begin(), wall_flag_.end(), 0);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < nfw_[i]; ++k) wall_flag_[fw_[i * cap_fw_ + k].j] = 1;
  active_walls_.clear();
  for (size_t w = 0; w < wall_flag_.size(); ++w)
    if (wall_flag_[w]) active_walls_.push_back(static_cast<int32_t>(w));
  const size_t na = active_walls_.size();
  for (;;) {
    wf_.resize(na * cap_wf_);
    wf_W_.resize(na * cap_wf_);
    nwf_.assign(na, 0);
    int maxwf = 0;
#pragma omp parallel for schedule(static) if (na > kParallelMin) reduction(max : maxwf)
    for (size_t a = 0; a < na; ++a) {
      const int w = active_walls_[a];
      const double xw = w_.x[w], yw = w_.y[w];
      int cnt = 0;
      PairF* pp = &wf_[a * cap_wf_];
      float* pW = &wf_W_[a * cap_wf_];
      fluid_cells_.for_each_candidate(xw, yw, [&](int j) {
        const double ddx = grid_.wrap_dx(xw - f_.x[j]), ddy = yw - f_.y[j];
        const double r2 = ddx * ddx + ddy * ddy;
        if (r2 >= R2) return;
        if (normals && ddx * w_.nx[w] + ddy * w_.ny[w] > 0.0) return;  // same rule as above
        if (cnt < cap_wf_) {
          const double r = std::sqrt(r2);
          pp[cnt] = {j, static_cast<float>(ddx), static_cast<float>(ddy), 0.f};
          pW[cnt] = static_cast<float>(K.W(r));
        }
        ++cnt;
      });
      nwf_[a] = cnt;
      maxwf = std::max(maxwf, cnt);
    }
    if (maxwf <= cap_wf_) break;
    cap_wf_ = maxwf + 8;
  }
}

void Solver::wall_velocity(const std::vector<double>& u, const std::vector<double>& v) {
  const size_t na = active_walls_.size();
  const bool normals = walls_have_normals_;
  const WallBC bc = c_.wall_bc;
  const double ls = bc == WallBC::NavierSlip ? c_.slip_length : 0.0;
#pragma omp parallel for schedule(static) if (na > kParallelMin)
  for (size_t a = 0; a < na; ++a) {
    const int w = active_walls_[a];
    double sw = 0, su = 0, sv = 0, sn = 0;
    const double nxw = normals ? w_.nx[w] : 0.0, nyw = normals ? w_.ny[w] : 0.0;
    for (int k = 0; k < nwf_[a]; ++k) {
      const PairF& q = wf_[a * cap_wf_ + k];
      const double W = wf_W_[a * cap_wf_ + k];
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
}

void Solver::continuity_and_shear() {
  const size_t n = f_.size();
  const double Vw = dx_ * dx_;
  const double diff = 2.0 * c_.delta * kernel_.h * c0_;
  const double gx = c_.gx, gy = c_.gy, ic2 = 1.0 / (c0_ * c0_);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const double ui = f_.u[i], vi = f_.v[i], rhoi = f_.rho[i], r0i = f_.rho0[i], ri = rhoi / r0i;
    double div = 0, dif = 0, L00 = 0, L01 = 0, L10 = 0, L11 = 0;
    const PairF* pf = &ff_[i * cap_ff_];
    for (int k = 0, e = nff_[i]; k < e; ++k) {
      const PairF& q = pf[k];
      const int j = q.j;
      const double Vj = f_.V[j];
      const double gxw = q.F * q.dx, gyw = q.F * q.dy;
      const double du = f_.u[j] - ui, dv = f_.v[j] - vi;
      div -= Vj * (du * gxw + dv * gyw);
      const double psi = r0i * (f_.rho[j] / f_.rho0[j] - ri) + r0i * (gx * q.dx + gy * q.dy) * ic2;
      dif -= psi * q.F * Vj;
      L00 += Vj * du * gxw; L01 += Vj * du * gyw;
      L10 += Vj * dv * gxw; L11 += Vj * dv * gyw;
    }
    const PairF* pw = &fw_[i * cap_fw_];
    for (int k = 0, e = nfw_[i]; k < e; ++k) {
      const PairF& q = pw[k];
      const double gxw = q.F * q.dx, gyw = q.F * q.dy;
      div += Vw * (ui * gxw + vi * gyw);  // static walls
      const double du = w_.ug[q.j] - ui, dv = w_.vg[q.j] - vi;
      L00 += Vw * du * gxw; L01 += Vw * du * gyw;
      L10 += Vw * dv * gxw; L11 += Vw * dv * gyw;
    }
    f_.drho[i] = rhoi * div + diff * dif;
    const double Dxy = 0.5 * (L01 + L10);
    f_.gd[i] = std::sqrt(2.0 * (L00 * L00 + L11 * L11 + 2.0 * Dxy * Dxy));
  }
}

void Solver::update_state(double dt) {
  const size_t n = f_.size();
  const double gam = c_.eos_gamma, c02 = c0_ * c0_;
  const RheologyParams& rp = c_.rheology;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    if (dt > 0) f_.rho[i] += dt * f_.drho[i];
    const double B = c02 * f_.rho0[i] / gam;
    const double ratio = f_.rho[i] / f_.rho0[i];
    f_.p[i] = gam == 7.0 ? B * (std::pow(ratio * ratio * ratio, 2) * ratio - 1.0) : B * (std::pow(ratio, gam) - 1.0);
    f_.mu[i] = apparent_viscosity(rp, f_.gd[i], f_.p[i], f_.S[i]);
    f_.V[i] = f_.m[i] / f_.rho[i];
    f_.P[i] = f_.p[i] / (f_.rho[i] * f_.rho[i]);
  }
}

void Solver::wall_pressure() {
  const size_t na = active_walls_.size();
  const double gx = c_.gx, gy = c_.gy, gam = c_.eos_gamma, c02 = c0_ * c0_;
#pragma omp parallel for schedule(static) if (na > kParallelMin)
  for (size_t a = 0; a < na; ++a) {
    const int w = active_walls_[a];
    double sw = 0, sp = 0, sr = 0, sr0 = 0;
    for (int k = 0; k < nwf_[a]; ++k) {
      const PairF& q = wf_[a * cap_wf_ + k];
      const double W = wf_W_[a * cap_wf_ + k];
      sw += W;
      sp += W * f_.p[q.j];
      sr += W * f_.rho[q.j] * (gx * q.dx + gy * q.dy);  // (g - a_w) . r_wf with static walls
      sr0 += W * f_.rho0[q.j];
    }
    if (sw > 0) {
      const double pw = (sp + sr) / sw, r0 = sr0 / sw, B = c02 * r0 / gam;
      w_.p[w] = pw;
      w_.rho[w] = r0 * std::pow(std::max(1.0 + pw / B, 1e-3), 1.0 / gam);
    } else {
      w_.p[w] = 0;
      w_.rho[w] = c_.rho0;
    }
  }
}

void Solver::momentum(bool with_viscous) {
  const size_t n = f_.size();
  const double Vw = dx_ * dx_, e2 = eta2_;
  const double av = c_.artificial_viscosity, avc = av * kernel_.h * c0_;
  const double gx = c_.gx, gy = c_.gy;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const double rhoi = f_.rho[i], pi = f_.P[i], mui = f_.mu[i], ui = f_.u[i], vi = f_.v[i];
    double ax = gx, ay = gy;
    const PairF* pf = &ff_[i * cap_ff_];
    for (int k = 0, e = nff_[i]; k < e; ++k) {
      const PairF& q = pf[k];
      const int j = q.j;
      const double mj = f_.m[j];
      double pij = mj * (pi + f_.P[j]) * q.F;
      if (av > 0) {  // Monaghan (1992) artificial viscosity, approaching pairs only
        const double vr = (ui - f_.u[j]) * q.dx + (vi - f_.v[j]) * q.dy;
        if (vr < 0) {
          const double r2 = double(q.dx) * q.dx + double(q.dy) * q.dy;
          pij -= mj * avc * vr / ((r2 + e2) * 0.5 * (rhoi + f_.rho[j])) * q.F;
        }
      }
      ax -= pij * q.dx;
      ay -= pij * q.dy;
      if (with_viscous) {
        const double r2 = double(q.dx) * q.dx + double(q.dy) * q.dy;
        const double kv = -mj * (mui + f_.mu[j]) / (rhoi * f_.rho[j]) * q.F * r2 / (r2 + e2);
        ax += kv * (f_.u[j] - ui);
        ay += kv * (f_.v[j] - vi);
      }
    }
    const PairF* pw = &fw_[i * cap_fw_];
    for (int k = 0, e = nfw_[i]; k < e; ++k) {
      const PairF& q = pw[k];
      const int j = q.j;
      const double rhow = w_.rho[j];
      const double pij = Vw * rhow * (pi + w_.p[j] / (rhow * rhow)) * q.F;
      ax -= pij * q.dx;
      ay -= pij * q.dy;
      if (with_viscous) {
        const double r2 = double(q.dx) * q.dx + double(q.dy) * q.dy;
        const double kv = -Vw * 2.0 * mui / rhoi * q.F * r2 / (r2 + e2);
        ax += kv * (w_.ug[j] - ui);
        ay += kv * (w_.vg[j] - vi);
      }
    }
    f_.ax[i] = ax;
    f_.ay[i] = ay;
  }
}

// Backward-Euler viscous step: m_i (v_i - v*_i) = dt m_i sum_j k_ij (v_j - v_i), with lagged
// viscosity and lagged wall ghost velocities; the matrix is symmetric positive definite.
void Solver::implicit_viscous(double dt) {
  const size_t n = f_.size();
  const double Vw = dx_ * dx_, e2 = eta2_;
  wall_velocity(f_.u, f_.v);
  kff_.resize(n * cap_ff_);
  kfw_.resize(n);  // sum_w k_iw
  std::vector<double> diag(n), bx(n), by(n);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const double rhoi = f_.rho[i], mui = f_.mu[i];
    double S = 0;
    const PairF* pf = &ff_[i * cap_ff_];
    for (int k = 0, e = nff_[i]; k < e; ++k) {
      const PairF& q = pf[k];
      const int j = q.j;
      const double r2 = double(q.dx) * q.dx + double(q.dy) * q.dy;
      const double kv = -f_.m[j] * (mui + f_.mu[j]) / (rhoi * f_.rho[j]) * q.F * r2 / (r2 + e2);
      kff_[i * cap_ff_ + k] = kv;
      S += kv;
    }
    double Sw = 0, wu = 0, wv = 0;
    const PairF* pw = &fw_[i * cap_fw_];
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
  auto apply = [&](const std::vector<double>& px, const std::vector<double>& py, std::vector<double>& qx,
                   std::vector<double>& qy) {
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (size_t i = 0; i < n; ++i) {
      double sx = 0, sy = 0;
      const PairF* pf = &ff_[i * cap_ff_];
      const double* kk = &kff_[i * cap_ff_];
      for (int k = 0, e = nff_[i]; k < e; ++k) {
        sx += kk[k] * px[pf[k].j];
        sy += kk[k] * py[pf[k].j];
      }
      const double mi = f_.m[i];
      qx[i] = diag[i] * px[i] - dt * mi * sx;
      qy[i] = diag[i] * py[i] - dt * mi * sy;
    }
  };
  std::vector<double> xx = f_.u, xy = f_.v, rx(n), ry(n), zx(n), zy(n), px(n), py(n), qx(n), qy(n), tmp(n);
  auto dot2 = [&](const std::vector<double>& a1, const std::vector<double>& b1, const std::vector<double>& a2,
                  const std::vector<double>& b2) {
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (size_t i = 0; i < n; ++i) tmp[i] = a1[i] * b1[i] + a2[i] * b2[i];
    return block_sum(n, tmp.data());
  };
  apply(xx, xy, qx, qy);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    rx[i] = bx[i] - qx[i]; ry[i] = by[i] - qy[i];
    zx[i] = rx[i] / diag[i]; zy[i] = ry[i] / diag[i];
    px[i] = zx[i]; py[i] = zy[i];
  }
  const double bnorm = std::sqrt(dot2(bx, bx, by, by));
  double rz = dot2(rx, zx, ry, zy);
  int it = 0;
  for (; it < c_.cg_max_iterations; ++it) {
    const double rn = std::sqrt(dot2(rx, rx, ry, ry));
    if (rn <= c_.cg_tolerance * bnorm || rn == 0.0) break;
    apply(px, py, qx, qy);
    const double alpha = rz / dot2(px, qx, py, qy);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (size_t i = 0; i < n; ++i) {
      xx[i] += alpha * px[i]; xy[i] += alpha * py[i];
      rx[i] -= alpha * qx[i]; ry[i] -= alpha * qy[i];
      zx[i] = rx[i] / diag[i]; zy[i] = ry[i] / diag[i];
    }
    const double rz_new = dot2(rx, zx, ry, zy);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (size_t i = 0; i < n; ++i) {
      px[i] = zx[i] + beta * px[i];
      py[i] = zy[i] + beta * py[i];
    }
  }
  cg_iters_total_ += it;
  f_.u.swap(xx);
  f_.v.swap(xy);
}

double Solver::choose_dt() const {
  const size_t n = f_.size();
  double v2 = 0, a2 = 0, nu = 0;
#pragma omp parallel for schedule(static) if (n > kParallelMin) reduction(max : v2, a2, nu)
  for (size_t i = 0; i < n; ++i) {
    v2 = std::max(v2, f_.u[i] * f_.u[i] + f_.v[i] * f_.v[i]);
    a2 = std::max(a2, f_.ax[i] * f_.ax[i] + f_.ay[i] * f_.ay[i]);
    nu = std::max(nu, f_.mu[i] / f_.rho[i]);
  }
  const double h = kernel_.h;
  double dt = c_.cfl * h / (c0_ + std::sqrt(v2));
  if (a2 > 0) dt = std::min(dt, c_.force_factor * std::sqrt(h / std::sqrt(a2)));
  if (c_.viscous_solver == ViscousSolver::Explicit && nu > 0) dt = std::min(dt, c_.viscous_factor * h * h / nu);
  return dt;
}

void Solver::check_finite() const {
  const size_t n = f_.size();
  int bad = 0;
#pragma omp parallel for schedule(static) if (n > kParallelMin) reduction(max : bad)
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(f_.u[i]) || !std::isfinite(f_.v[i]) || !std::isfinite(f_.rho[i]) || !std::isfinite(f_.x[i]) ||
        !std::isfinite(f_.y[i]))
      bad = 1;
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
  const double left = c_.end_time - t_;
  if (left > 0 && dt > left) dt = left;
  if (left > 0 && dt > 0.5 * left && dt < left) dt = 0.5 * left;  // avoid a tiny last step
  dt_ = dt;
  const size_t n0 = f_.size();
  const double x0 = c_.periodic_x0, L = c_.periodic_x1 - c_.periodic_x0;
  const bool per = c_.periodic_x;
#pragma omp parallel for schedule(static) if (n0 > kParallelMin)
  for (size_t i = 0; i < n0; ++i) {
    f_.u[i] += 0.5 * dt * f_.ax[i];
    f_.v[i] += 0.5 * dt * f_.ay[i];
    f_.x[i] += dt * f_.u[i];
    f_.y[i] += dt * f_.v[i];
    if (per) {
      if (f_.x[i] >= x0 + L) f_.x[i] -= L;
      else if (f_.x[i] < x0) f_.x[i] += L;
    }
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
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    f_.u[i] += 0.5 * dt * f_.ax[i];
    f_.v[i] += 0.5 * dt * f_.ay[i];
  }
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

double Solver::front() const {
  if (f_.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  if (c_.front_positive_x) return *std::max_element(f_.x.begin(), f_.x.end()) + 0.5 * dx_;
  return *std::min_element(f_.x.begin(), f_.x.end()) - 0.5 * dx_;
}

double Solver::max_height() const {
  if (f_.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return *std::max_element(f_.y.begin(), f_.y.end()) + 0.5 * dx_;
}

}  // namespace slidechain::sph
