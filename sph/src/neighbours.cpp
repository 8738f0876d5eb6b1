#include "slidechain_sph/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slidechain::sph {

Grid Grid::make(double xmin, double xmax, double ymin, double ymax, double radius, bool periodic, int reach) {
  if (!(radius > 0)) throw std::invalid_argument("grid: radius must be positive");
  if (reach < 1 || reach > 2) throw std::invalid_argument("grid: reach must be 1 or 2");
  Grid g;
  g.x0 = xmin;
  g.y0 = ymin;
  g.reach = reach;
  radius /= reach;  // cell edge
  g.cell = radius;
  g.periodic_x = periodic;
  if (periodic) {
    g.Lx = xmax - xmin;
    g.nx = std::max(1, static_cast<int>(std::floor(g.Lx / radius)));
    if (g.nx < 2 * reach + 1)
      throw std::invalid_argument("grid: periodic length too short for the support radius (needs (2 reach + 1) cells)");
    g.cell = g.Lx / g.nx;  // >= radius
  } else {
    g.nx = std::max(1, static_cast<int>(std::ceil((xmax - xmin) / radius)));
  }
  g.ny = std::max(1, static_cast<int>(std::ceil((ymax - ymin) / radius)));
  const double ncell = static_cast<double>(g.nx) * g.ny;
  if (ncell > 2.0e8) throw std::runtime_error("grid: domain too large for the cell list");
  return g;
}

int Grid::cx(double x) const {
  int c = static_cast<int>(std::floor((x - x0) / cell));
  if (periodic_x) {
    c %= nx;
    if (c < 0) c += nx;
    return c;
  }
  return std::min(std::max(c, 0), nx - 1);
}

int Grid::cy(double y) const {
  int c = static_cast<int>(std::floor((y - y0) / cell));
  return std::min(std::max(c, 0), ny - 1);
}

void CellList::build(const Grid& g, const double* x, const double* y, size_t n) {
  g_ = g;
  const size_t nc = static_cast<size_t>(g.nx) * g.ny;
  start_.assign(nc + 1, 0);
  cell_of_.resize(n);
  order_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int c = g.index(x[i], y[i]);
    cell_of_[i] = c;
    ++start_[c + 1];
  }
  for (size_t c = 0; c < nc; ++c) start_[c + 1] += start_[c];
  fill_.assign(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = static_cast<int32_t>(i);
}

void CellList::points_sorted() {
  const size_t n = order_.size();
  std::vector<int32_t> c(n);
  for (size_t k = 0; k < n; ++k) c[k] = cell_of_[order_[k]];
  cell_of_.swap(c);
  for (size_t k = 0; k < n; ++k) order_[k] = static_cast<int32_t>(k);
}

bool VerletLists::stale(const Grid& g, const double* x, const double* y, size_t n, const WorkPool& pool) const {
  if (!valid_ || xb_.size() != n) return true;
  if (skin_ <= 0) return true;
  const double lim2 = 0.25 * skin_ * skin_;
  const size_t nch = WorkPool::chunks(n, kStream);
  std::vector<char> far(nch, 0);
  pool.run(n, kStream, [&](size_t b_, size_t e_, size_t ch, int) {
    double d2 = 0;
    for (size_t i = b_; i < e_; ++i) {
      const double ex = g.wrap_dx(x[i] - xb_[i]), ey = y[i] - yb_[i];
      d2 = std::max(d2, ex * ex + ey * ey);
    }
    far[ch] = d2 > lim2;
  });
  for (char c : far)
    if (c) return true;
  return false;
}

void VerletLists::build(const Grid& g, const CellList& fluid, const double* fx, const double* fy, size_t n,
                        const CellList& walls, const double* wx, const double* wy, double R, const WorkPool& pool) {
  // a relative margin far above the rounding of r^2 keeps the "within R at every step" guarantee
  const double Rf = R + skin_, Rw = R + 0.5 * skin_;
  const double RF2 = Rf * Rf * (1.0 + 1e-9), RW2 = Rw * Rw * (1.0 + 1e-9);
  const int32_t* fstart = fluid.cell_start().data();
  const int32_t* wstart = walls.cell_start().data();
  const int32_t* fcell = fluid.cell_of().data();
  const int nx = g.nx, ny = g.ny;
  const bool per = g.periodic_x;
  const int reach = g.reach;
  // Candidate cell runs around cell (cx, cy): one contiguous run of cells per row (single cells
  // when periodic); c0[r]..c1[r] are cell indices.
  auto ranges = [&](int cx, int cy, int* c0, int* c1) {
    int nr = 0;
    for (int jy = cy - reach; jy <= cy + reach; ++jy) {
      if (jy < 0 || jy >= ny) continue;
      if (!per) {
        c0[nr] = jy * nx + std::max(cx - reach, 0);
        c1[nr] = jy * nx + std::min(cx + reach, nx - 1);
        ++nr;
      } else {
        for (int k = -reach; k <= reach; ++k) {
          const int c = jy * nx + ((cx + k) % nx + nx) % nx;
          c0[nr] = c; c1[nr] = c;
          ++nr;
        }
      }
    }
    return nr;
  };
  // Branch-free compaction of the candidates (a kept one advances the write position; the spare
  // slot at the end of each list absorbs writes beyond the capacity, which is then raised).
  for (;;) {
    const int sf = cap_ff_ + 1, sw = cap_fw_ + 1;
    ff_.resize(n * sf);
    fw_.resize(n * sw);
    nff_.resize(n);
    nfw_.resize(n);
    const size_t nch = WorkPool::chunks(n, kChunk);
    chunk_max_.assign(2 * nch, 0);
    pool.run(n, kChunk, [&](size_t b_, size_t e_, size_t ch, int) {
      int mff = 0, mfw = 0;
      const int capf = cap_ff_, capw = cap_fw_;
      for (size_t i = b_; i < e_; ++i) {
        const double xi = fx[i], yi = fy[i];
        const int c = fcell[i];
        const int cy = c / nx, cx = c - cy * nx;
        int c0[25], c1[25];
        const int nr = ranges(cx, cy, c0, c1);
        const int ii = static_cast<int>(i);
        int32_t* lf = &ff_[i * sf];
        int cf = 0;
        for (int r = 0; r < nr; ++r) {
          for (int j = fstart[c0[r]], e = fstart[c1[r] + 1]; j < e; ++j) {
            const double ddx = per ? g.wrap_dx(xi - fx[j]) : xi - fx[j], ddy = yi - fy[j];
            lf[cf < capf ? cf : capf] = j;
            cf += (ddx * ddx + ddy * ddy < RF2) & (j != ii);
          }
        }
        int32_t* lw = &fw_[i * sw];
        int cw = 0;
        for (int r = 0; r < nr; ++r) {
          for (int j = wstart[c0[r]], e = wstart[c1[r] + 1]; j < e; ++j) {
            const double ddx = per ? g.wrap_dx(xi - wx[j]) : xi - wx[j], ddy = yi - wy[j];
            lw[cw < capw ? cw : capw] = j;
            cw += ddx * ddx + ddy * ddy < RW2;
          }
        }
        nff_[i] = cf;
        nfw_[i] = cw;
        mff = std::max(mff, cf);
        mfw = std::max(mfw, cw);
      }
      chunk_max_[2 * ch] = mff;
      chunk_max_[2 * ch + 1] = mfw;
    });
    int maxff = 0, maxfw = 0;
    for (size_t ch = 0; ch < nch; ++ch) {
      maxff = std::max(maxff, chunk_max_[2 * ch]);
      maxfw = std::max(maxfw, chunk_max_[2 * ch + 1]);
    }
    if (maxff <= cap_ff_ && maxfw <= cap_fw_) break;
    cap_ff_ = std::max(cap_ff_, maxff + 8);
    cap_fw_ = std::max(cap_fw_, maxfw + 8);
  }
  xb_.assign(fx, fx + n);
  yb_.assign(fy, fy + n);
  valid_ = true;
  ++builds_;
}

std::vector<std::pair<int, int>> cell_list_pairs(const Grid& g, const double* x, const double* y,
                                                 size_t n, double radius) {
  CellList cl;
  cl.build(g, x, y, n);
  std::vector<std::pair<int, int>> out;
  const double r2 = radius * radius;
  for (size_t i = 0; i < n; ++i) {
    cl.for_each_candidate(x[i], y[i], [&](int j) {
      if (static_cast<size_t>(j) == i) return;
      const double dx = g.wrap_dx(x[i] - x[j]), dy = y[i] - y[j];
      if (dx * dx + dy * dy < r2) out.emplace_back(static_cast<int>(i), j);
    });
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<int, int>> brute_force_pairs(const Grid& g, const double* x, const double* y,
                                                   size_t n, double radius) {
  std::vector<std::pair<int, int>> out;
  const double r2 = radius * radius;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double dx = g.wrap_dx(x[i] - x[j]), dy = y[i] - y[j];
      if (dx * dx + dy * dy < r2) out.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  return out;
}

}  // namespace slidechain::sph
