#include "slidechain_sph/wall_guard.hpp"

#include <algorithm>
#include <cmath>

namespace slidechain::sph {

void WallGuard::build(const std::vector<Polyline>& lines, double cell, double x0, double x1, double y0,
                      double y1) {
  ax_.clear(); ay_.clear(); bx_.clear(); by_.clear(); nx_.clear(); ny_.clear(); prev_.clear(); next_.clear();
  for (const Polyline& l : lines) {
    const size_t first = ax_.size();
    for (size_t s = 0; s + 1 < l.x.size(); ++s) {
      const double tx = l.x[s + 1] - l.x[s], ty = l.y[s + 1] - l.y[s], len = std::hypot(tx, ty);
      if (!(len > 0)) continue;
      ax_.push_back(l.x[s]); ay_.push_back(l.y[s]); bx_.push_back(l.x[s + 1]); by_.push_back(l.y[s + 1]);
      nx_.push_back(-ty / len); ny_.push_back(tx / len);  // fluid on the left of travel
    }
    const size_t last = ax_.size();
    for (size_t k = first; k < last; ++k) {
      prev_.push_back(k > first ? static_cast<int32_t>(k - 1) : -1);
      next_.push_back(k + 1 < last ? static_cast<int32_t>(k + 1) : -1);
    }
  }
  cell_ = cell;
  x0_ = x0 - cell;
  y0_ = y0 - cell;
  ncx_ = static_cast<long>(std::ceil((x1 - x0) / cell)) + 3;
  ncy_ = static_cast<long>(std::ceil((y1 - y0) / cell)) + 3;
  std::vector<int32_t> count(static_cast<size_t>(ncx_ * ncy_) + 1, 0);
  auto cells = [&](size_t s, auto&& f) {
    // every cell that holds a point within `cell` of the segment's bounding box
    const double lx = std::min(ax_[s], bx_[s]) - cell, hx = std::max(ax_[s], bx_[s]) + cell;
    const double ly = std::min(ay_[s], by_[s]) - cell, hy = std::max(ay_[s], by_[s]) + cell;
    const long i0 = std::max(0L, static_cast<long>(std::floor((lx - x0_) / cell_)));
    const long i1 = std::min(ncx_ - 1, static_cast<long>(std::floor((hx - x0_) / cell_)));
    const long j0 = std::max(0L, static_cast<long>(std::floor((ly - y0_) / cell_)));
    const long j1 = std::min(ncy_ - 1, static_cast<long>(std::floor((hy - y0_) / cell_)));
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) f(j * ncx_ + i);
  };
  for (size_t s = 0; s < ax_.size(); ++s) cells(s, [&](long c) { ++count[c + 1]; });
  for (size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  start_ = count;
  items_.assign(start_.back(), 0);
  std::vector<int32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t s = 0; s < ax_.size(); ++s) cells(s, [&](long c) { items_[fill[c]++] = static_cast<int32_t>(s); });
}

bool WallGuard::distance(double px, double py, double& s, double& cx, double& cy, double& nx, double& ny) const {
  if (ax_.empty()) return false;
  const long i = static_cast<long>(std::floor((px - x0_) / cell_)), j = static_cast<long>(std::floor((py - y0_) / cell_));
  if (i < 0 || j < 0 || i >= ncx_ || j >= ncy_) return false;
  const long c = j * ncx_ + i;
  double best = 1e300, bt = 0;
  int32_t bs = -1;
  for (int32_t k = start_[c]; k < start_[c + 1]; ++k) {
    const int32_t q = items_[k];
    const double tx = bx_[q] - ax_[q], ty = by_[q] - ay_[q];
    double t = ((px - ax_[q]) * tx + (py - ay_[q]) * ty) / (tx * tx + ty * ty);
    t = std::min(1.0, std::max(0.0, t));
    const double ex = px - (ax_[q] + t * tx), ey = py - (ay_[q] + t * ty), d2 = ex * ex + ey * ey;
    if (d2 < best) { best = d2; bs = q; bt = t; }
  }
  if (bs < 0) return false;
  const double tx = bx_[bs] - ax_[bs], ty = by_[bs] - ay_[bs];
  cx = ax_[bs] + bt * tx;
  cy = ay_[bs] + bt * ty;
  const double ex = px - cx, ey = py - cy, d = std::sqrt(best);
  double pnx = nx_[bs], pny = ny_[bs];
  if (bt <= 0.0 || bt >= 1.0) {
    const int32_t o = bt <= 0.0 ? prev_[bs] : next_[bs];
    if (o < 0) return false;  // beyond the open end of the polyline
    pnx += nx_[o]; pny += ny_[o];  // pseudo-normal of the shared vertex
    const double sign = ex * pnx + ey * pny >= 0.0 ? 1.0 : -1.0;
    s = sign * d;
    if (d > 1e-12) { nx = sign * ex / d; ny = sign * ey / d; }
    else { const double l = std::hypot(pnx, pny); nx = pnx / l; ny = pny / l; }
    return true;
  }
  nx = pnx; ny = pny;
  s = ex * nx + ey * ny;
  return true;
}

bool WallGuard::correct(double& x, double& y, double& u, double& v, double clearance, double friction) const {
  bool moved = false;
  // two passes: at a concave corner the push out of one segment can bring the particle within
  // the clearance of the other
  for (int pass = 0; pass < 2; ++pass) {
    double s, cx, cy, nx, ny;
    if (!distance(x, y, s, cx, cy, nx, ny) || s >= clearance) break;
    x = cx + clearance * nx;
    y = cy + clearance * ny;
    const double vn = u * nx + v * ny;
    if (vn < 0.0) {
      u -= vn * nx; v -= vn * ny;  // now tangential
      if (friction > 0.0) {
        // Coulomb: the tangential impulse is at most friction x the normal impulse -vn
        const double vt = std::hypot(u, v), dv = -friction * vn;
        const double f = vt > dv ? 1.0 - dv / vt : 0.0;
        u *= f; v *= f;
      }
    }
    moved = true;
  }
  return moved;
}

}  // namespace slidechain::sph
