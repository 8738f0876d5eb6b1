// Cell-linked-list neighbour search against brute force, with and without periodicity.
#include <gtest/gtest.h>

#include <random>

#include "cases.hpp"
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

// The solver's Verlet lists (built with a skin, reused until a particle has moved skin/2):
// at every step the pairs within the support are exactly those of a brute-force search, for
// fluid-fluid and for fluid-wall pairs (with the one-sided wall rule), and the lists are
// rebuilt only every few steps.
static void expect_solver_pairs_exact(const cases::Built& b, int steps, bool periodic) {
  Solver s(b.c, b.in);
  const double R = 2.0 * s.h(), R2 = R * R;
  const double L = b.c.periodic_x1 - b.c.periodic_x0;
  auto wrap = [&](double d) {
    if (periodic) {
      if (d > 0.5 * L) d -= L;
      else if (d < -0.5 * L) d += L;
    }
    return d;
  };
  ASSERT_GT(s.verlet_skin(), 0.0);
  for (int k = 0; k < steps; ++k) {
    s.step();
    const FluidArrays& f = s.fluid();
    const WallArrays& w = s.walls();
    std::vector<std::pair<int, int>> ff, fw;
    for (size_t i = 0; i < f.size(); ++i) {
      for (size_t j = 0; j < f.size(); ++j) {
        const double dx = wrap(f.x[i] - f.x[j]), dy = f.y[i] - f.y[j];
        if (i != j && dx * dx + dy * dy < R2) ff.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
      for (size_t j = 0; j < w.size(); ++j) {
        const double dx = wrap(f.x[i] - w.x[j]), dy = f.y[i] - w.y[j];
        if (dx * dx + dy * dy < R2 && !(dx * w.nx[j] + dy * w.ny[j] < 0.0))
          fw.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
    ASSERT_EQ(s.fluid_pairs(), ff) << "fluid pairs, step " << s.steps();
    ASSERT_EQ(s.wall_pairs(), fw) << "wall pairs, step " << s.steps();
  }
  EXPECT_LT(s.verlet_builds(), steps / 3) << "the Verlet lists are rebuilt too often";
  EXPECT_GT(s.verlet_builds(), 1) << "the test never reached a rebuild";
}

TEST(Neighbours, SolverVerletListsEqualBruteForceEveryStep) {
  auto b = cases::dam_break(0.05, 1.0);
  expect_solver_pairs_exact(b, 1000, false);
}

TEST(Neighbours, SolverVerletListsPeriodicEqualBruteForceEveryStep) {
  RheologyParams r;
  r.law = RheologyLaw::Newtonian;
  r.mu = 0.1;
  auto b = cases::poiseuille(0.05, 0.5, 0.5, 0.5, 5.0, 10.0, r);
  b.c.viscous_solver = ViscousSolver::Explicit;
  expect_solver_pairs_exact(b, 300, true);
}
