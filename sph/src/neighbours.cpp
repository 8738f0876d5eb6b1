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
