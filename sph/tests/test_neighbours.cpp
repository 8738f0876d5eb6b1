// Cell-linked-list neighbour search against brute force, with and without periodicity.
#include <gtest/gtest.h>

#include <random>

#include "slidechain_sph/neighbours.hpp"

using namespace slidechain::sph;

static void random_points(size_t n, double w, double h, std::vector<double>& x, std::vector<double>& y) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(0, w), uy(0, h);
  x.resize(n);
  y.resize(n);
  for (size_t i = 0; i < n; ++i) { x[i] = ux(rng); y[i] = uy(rng); }
}

TEST(Neighbours, CellListEqualsBruteForce) {
  std::vector<double> x, y;
  random_points(1500, 2.0, 1.0, x, y);
  for (int reach : {1, 2})
    for (double R : {0.03, 0.07, 0.2}) {
      Grid g = Grid::make(0, 2.0, 0, 1.0, R, false, reach);
      auto a = cell_list_pairs(g, x.data(), y.data(), x.size(), R);
      auto b = brute_force_pairs(g, x.data(), y.data(), x.size(), R);
      EXPECT_EQ(a, b) << "R = " << R << " reach = " << reach;
      EXPECT_GT(a.size(), 0u);
    }
}

TEST(Neighbours, PointsOutsideTheGridAreClampedNotLost) {
  std::vector<double> x, y;
  random_points(500, 1.0, 1.0, x, y);
  x[0] = -0.5; y[0] = 1.7;  // outside the grid box: still found by brute force and cell list
  x[1] = -0.52; y[1] = 1.69;
  Grid g = Grid::make(0, 1.0, 0, 1.0, 0.1, false);
  EXPECT_EQ(cell_list_pairs(g, x.data(), y.data(), x.size(), 0.1),
            brute_force_pairs(g, x.data(), y.data(), x.size(), 0.1));
}

TEST(Neighbours, PeriodicInXEqualsBruteForceWithMinimumImage) {
  std::vector<double> x, y;
  random_points(800, 1.0, 0.5, x, y);
  for (int reach : {1, 2})
    for (double R : {0.05, 0.12, 0.3}) {
      Grid g = Grid::make(0, 1.0, 0, 0.5, R, true, reach);
      auto a = cell_list_pairs(g, x.data(), y.data(), x.size(), R);
      auto b = brute_force_pairs(g, x.data(), y.data(), x.size(), R);
      EXPECT_EQ(a, b) << "R = " << R << " nx = " << g.nx << " reach = " << reach;
    }
}

TEST(Neighbours, TooShortPeriodIsRejected) {
  EXPECT_THROW(Grid::make(0, 0.1, 0, 1, 0.08, true), std::invalid_argument);
  EXPECT_THROW(Grid::make(0, 0.2, 0, 1, 0.09, true, 2), std::invalid_argument);
}
