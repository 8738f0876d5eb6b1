// Neighbour search: cell-linked lists (uniform grid of cells no smaller than the support
// radius, particles bucketed by a stable counting sort) and, on top of them, the solver's Verlet
// lists with a skin. Optional periodicity in x (minimum image). brute_force_pairs() is the
// O(N^2) reference the tests compare against.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "slidechain_sph/pool.hpp"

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

// Verlet (neighbour) lists with a skin: every fluid particle keeps the fluid within R + skin and
// the walls within R + skin/2 (walls do not move) of its position at the last build. Until some
// fluid particle has moved more than skin/2 from there, every pair closer than R is in those
// lists (|r_ij| grows by at most the two displacements), so each step only filters the stored
// candidates; the cell-list search runs at rebuilds only. Each particle's list has a fixed
// capacity plus a spare slot (stride = capacity + 1), raised at a build when a list outgrows it.
class VerletLists {
 public:
  void set_skin(double skin) { skin_ = skin; }
  double skin() const { return skin_; }
  // Forgets the lists (the particle indices changed): the next stale() is true.
  void invalidate() { valid_ = false; }
  // True when the lists must be rebuilt for these n fluid positions: never built, invalidated,
  // another particle count, no skin, or some particle moved more than skin/2 since the build.
  bool stale(const Grid& g, const double* x, const double* y, size_t n, const WorkPool& pool) const;
  // Candidates of the n fluid points (fx, fy) among themselves and among the walls (wx, wy),
  // R the support radius. Both cell lists must hold their points in cell order (after
  // CellList::points_sorted for the fluid, built on sorted points for the walls), so that the
  // positions in a cell's run are the point indices; candidates follow that order.
  void build(const Grid& g, const CellList& fluid, const double* fx, const double* fy, size_t n,
             const CellList& walls, const double* wx, const double* wy, double R, const WorkPool& pool);

  int fluid_stride() const { return cap_ff_ + 1; }
  int wall_stride() const { return cap_fw_ + 1; }
  const int32_t* fluid(size_t i) const { return &ff_[i * fluid_stride()]; }
  int fluid_count(size_t i) const { return nff_[i]; }
  const int32_t* walls(size_t i) const { return &fw_[i * wall_stride()]; }
  int wall_count(size_t i) const { return nfw_[i]; }
  long builds() const { return builds_; }

 private:
  double skin_ = 0;
  int cap_ff_ = 64, cap_fw_ = 40;
  std::vector<int32_t> ff_, fw_, nff_, nfw_;
  std::vector<double> xb_, yb_;  // the fluid positions at the last build
  bool valid_ = false;
  long builds_ = 0;
  std::vector<int> chunk_max_;   // per chunk: longest lists
};

// All pairs (i, j), i != j, with |r_i - r_j| < radius, using the cell list; sorted.
std::vector<std::pair<int, int>> cell_list_pairs(const Grid& g, const double* x, const double* y,
                                                 size_t n, double radius);
// The same by brute force; sorted.
std::vector<std::pair<int, int>> brute_force_pairs(const Grid& g, const double* x, const double* y,
                                                   size_t n, double radius);

}  // namespace slidechain::sph
