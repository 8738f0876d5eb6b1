// Cell-linked-list neighbour search (uniform grid of cells no smaller than the support radius,
// particles bucketed by a stable counting sort). Optional periodicity in x (minimum image).
// brute_force_pairs() is the O(N^2) reference the tests compare against.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace slidechain::sph {

struct Grid {
  double x0 = 0, y0 = 0;   // lower-left corner
  double cell = 1;         // cell edge (>= support radius / reach)
  int reach = 1;           // cells searched on each side: 1 (3x3 block) or 2 (5x5 of half cells)
  int nx = 1, ny = 1;
  bool periodic_x = false;
  double Lx = 0;           // period (periodic only; nx * cell == Lx)

  static Grid make(double xmin, double xmax, double ymin, double ymax, double radius, bool periodic,
                   int reach = 1);
  int cx(double x) const;
  int cy(double y) const;
  int index(double x, double y) const { return cy(y) * nx + cx(x); }
  // minimum-image x separation
  double wrap_dx(double dx) const {
    if (periodic_x) {
      if (dx > 0.5 * Lx) dx -= Lx;
      else if (dx < -0.5 * Lx) dx += Lx;
    }
    return dx;
  }
};

class CellList {
 public:
  // Buckets n points. order() gives the point indices sorted by cell (stable), cell_start()
  // the offsets (size ncells + 1).
  void build(const Grid& g, const double* x, const double* y, size_t n);
  // After the caller has permuted its points into order(): the points are now bucketed in
  // place (order() becomes the identity, cell_of() follows the points); no re-bucketing.
  void points_sorted();
  const std::vector<int32_t>& order() const { return order_; }
  const std::vector<int32_t>& cell_start() const { return start_; }
  const std::vector<int32_t>& cell_of() const { return cell_of_; }
  const Grid& grid() const { return g_; }

  // Calls f(j) for every bucketed point j in the (2 reach + 1)^2 block of cells around
  // (px, py), in a fixed (deterministic) order. Distance filtering is left to the caller.
  template <class F>
  void for_each_candidate(double px, double py, F&& f) const {
    const int cx = g_.cx(px), cy = g_.cy(py), r = g_.reach;
    for (int jy = cy - r; jy <= cy + r; ++jy) {
      if (jy < 0 || jy >= g_.ny) continue;
      for (int k = -r; k <= r; ++k) {
        int jx = cx + k;
        if (g_.periodic_x) {
          jx = ((jx % g_.nx) + g_.nx) % g_.nx;
        } else if (jx < 0 || jx >= g_.nx) {
          continue;
        }
        const int c = jy * g_.nx + jx;
        for (int s = start_[c]; s < start_[c + 1]; ++s) f(order_[s]);
      }
    }
  }

 private:
  Grid g_;
  std::vector<int32_t> order_, start_, cell_of_, fill_;
};

// All pairs (i, j), i != j, with |r_i - r_j| < radius, using the cell list; sorted.
std::vector<std::pair<int, int>> cell_list_pairs(const Grid& g, const double* x, const double* y,
                                                 size_t n, double radius);
// The same by brute force; sorted.
std::vector<std::pair<int, int>> brute_force_pairs(const Grid& g, const double* x, const double* y,
                                                   size_t n, double radius);

}  // namespace slidechain::sph
