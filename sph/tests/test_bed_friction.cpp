// Coulomb friction of the bed (walls.friction, mu): the wall's normal reaction on a fluid particle,
// the dummy particles' pressure force and the wall guard's inelastic impact (wall_guard.hpp),
// brings a tangential reaction of at most mu times itself against the particle's tangential
// velocity (sph/README.md, "Bed friction").
// 1. The guard's impact, exactly: a particle behind a flat wall keeps max(0, |u_t| - mu |u_n|) of
//    its tangential velocity, in its own direction.
// 2. A sheet one particle thick (a cohesionless, nearly inviscid fluid with a tension cut-off, the
//    thin sheet of the Ruedlingen deposit) launched at u0 along a flat bed: a Coulomb block
//    decelerates at mu g and travels u0^2 / (2 mu g) (exact for a point mass); the sheet's
//    centroid within 5 % of that (measured +2.9 / +2.1 % at mu 0.3 / 0.6, 2026-12-22). With mu = 0
//    it keeps u0 (free-slip walls), so the test can fail.
// 3. The same sheet sliding down a 20 deg incline with mu < tan 20 deg: the friction takes
//    mu g cos(theta) T^2 / 2 off its travel in T, within 5 % (measured +1.2 / -0.7 % at mu 0.1 / 0.2).
// 4. A block four particles thick that slides as one body: it stops within 10 % of the Coulomb
//    distance (the bed's normal reaction is the dummy particles' pressure force on its basal layer).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cases.hpp"
#include "slidechain_sph/wall_guard.hpp"

using namespace slidechain::sph;

TEST(BedFriction, GuardImpactIsACoulombContact) {
  Polyline l;
  l.x = {-1, 1};
  l.y = {0, 0};  // travel +x: the fluid (left of travel) is above
  WallGuard g;
  g.build({l}, 0.5, -2, 2, -1, 1);
  // behind the wall, moving into it at 1 m/s and along it at 3 m/s; mu 0.5: 3 - 0.5 = 2.5 left
  double x = 0.1, y = -0.01, u = 3.0, v = -1.0;
  ASSERT_TRUE(g.correct(x, y, u, v, 0.02, 0.5));
  EXPECT_NEAR(y, 0.02, 1e-15);
  EXPECT_NEAR(u, 2.5, 1e-15);
  EXPECT_EQ(v, 0.0);
  // along it at 0.3 m/s only: sticks
  x = 0.1; y = -0.01; u = -0.3; v = -1.0;
  ASSERT_TRUE(g.correct(x, y, u, v, 0.02, 0.5));
  EXPECT_EQ(u, 0.0);
  EXPECT_EQ(v, 0.0);
  // moving away from the wall: no impact, no friction (only put back in front of it)
  x = 0.1; y = 0.01; u = 3.0; v = 1.0;
  ASSERT_TRUE(g.correct(x, y, u, v, 0.02, 0.5));
  EXPECT_EQ(u, 3.0);
  EXPECT_EQ(v, 1.0);
  // no friction: the tangential velocity is kept
  x = 0.1; y = -0.01; u = 3.0; v = -1.0;
  ASSERT_TRUE(g.correct(x, y, u, v, 0.02, 0.0));
  EXPECT_EQ(u, 3.0);
  EXPECT_EQ(v, 0.0);
}

namespace {
// `rows` rows of n = 20 particles (spacing dx 0.05 m, the first at dx / 2) on a plane through the
// origin inclined at theta (rising with x), Newtonian with viscosity visc, free-slip walls, bed
// friction mu, launched at u0 down the plane (towards -x): the centroid's travel along the plane
// after end_time.
struct Travel {
  double along = 0;     // the centroid's travel down the plane (m)
  long corrections = 0; // wall-guard corrections
};
Travel sheet_travel(double mu, double theta_deg, double u0, double end_time, int rows = 1, double visc = 1e-3) {
  cases::Built b;
  const double dx = 0.05;
  const int n = 20;
  const double th = theta_deg * M_PI / 180.0, c = std::cos(th), s = std::sin(th);
  b.c.dx = dx;
  b.c.end_time = end_time;
  b.c.rheology.law = RheologyLaw::Newtonian;
  b.c.rheology.mu = visc;
  b.c.tension_cutoff = true;
  b.c.wall_bc = WallBC::FreeSlip;  // the dummies' ghost velocities give no shear: only the friction acts
  b.c.wall_friction = mu;
  b.c.density_floor = 0.25;
  Polyline bed;  // travel +x along the plane: the fluid (left of travel) is above it
  bed.x = {-20 * c, 20 * c};
  bed.y = {-20 * s, 20 * s};
  b.c.polylines.push_back(bed);
  b.c.has_domain = true;
  b.c.domain[0] = -22; b.c.domain[1] = 22; b.c.domain[2] = -22 * s - 2; b.c.domain[3] = 22 * s + 2;
  for (int j = 0; j < rows; ++j)
  for (int i = 0; i < n; ++i) {
    const double a = (i + 0.5) * dx, d = (j + 0.5) * dx;  // along the plane, and off it
    b.in.x.push_back(a * c - d * s); b.in.y.push_back(a * s + d * c);
    b.in.u.push_back(-u0 * c); b.in.v.push_back(-u0 * s); b.in.S.push_back(0); b.in.p.push_back(0);
  }
  Solver sv(b.c, b.in);
  Travel r;
  while (sv.time() < end_time - 1e-12) sv.step();
  double along = 0;
  for (size_t i = 0; i < sv.fluid().size(); ++i) along += sv.fluid().x[i] * c + sv.fluid().y[i] * s;
  r.along = 0.5 * n * dx - along / sv.fluid().size();  // down the plane, > 0
  r.corrections = sv.wall_corrections();
  return r;
}
constexpr double kG = 9.81;
}  // namespace

TEST(BedFriction, SheetOnAFlatBedStopsAtTheCoulombDistance) {
  for (double mu : {0.3, 0.6}) {
    const Travel r = sheet_travel(mu, 0.0, 2.0, 1.5);
    const double want = 2.0 * 2.0 / (2 * mu * kG);
    std::printf("flat bed, mu %.1f: travel %.4f m, Coulomb %.4f m (%+.1f %%), guard corrections %ld\n", mu, r.along,
                want, 100 * (r.along / want - 1), r.corrections);
    EXPECT_NEAR(r.along / want, 1.0, 0.05);
  }
  const Travel free = sheet_travel(0.0, 0.0, 2.0, 1.5);
  std::printf("flat bed, mu 0: travel %.4f m, u0 T = 3 m\n", free.along);
  EXPECT_NEAR(free.along, 3.0, 3e-3);
}

TEST(BedFriction, SheetOnAnInclineLosesTheCoulombShareOfItsTravel) {
  // mu < tan 20 deg: the sheet keeps sliding, and the friction takes mu g cos(theta) T^2 / 2
  // off the travel of the same sheet with mu = 0. Against that difference, not the point-mass
  // travel: on a sloping wall the dummy particles sit on the lattice as a staircase, and a sheet
  // one particle thick feels its steps: with mu = 0 it travels 3.324 m in 1 s where a point mass
  // slides 3.678 m (-9.6 %, 2026-12-22; none of this on a flat bed, above).
  const double th = 20.0 * M_PI / 180.0, T = 1.0, u0 = 2.0;
  const Travel free = sheet_travel(0.0, 20.0, u0, T);
  for (double mu : {0.1, 0.2}) {
    const Travel r = sheet_travel(mu, 20.0, u0, T);
    const double got = free.along - r.along, want = 0.5 * mu * kG * std::cos(th) * T * T;
    std::printf("20 deg incline, mu %.1f: travel lost to friction %.4f m, Coulomb %.4f m (%+.1f %%)\n", mu, got,
                want, 100 * (got / want - 1));
    EXPECT_NEAR(got / want, 1.0, 0.05);
  }
}
TEST(BedFriction, RigidBlockOnAFlatBedIsBrakedByNearlyItsWeight) {
  // A block 4 particles thick, so viscous (1e3 Pa s, the failed-mass cases' cap) that it slides
  // as one body: a Coulomb block stops after u0^2 / (2 mu g). The dummy particles' normal reaction
  // on its basal layer carries nearly all of its weight: measured +6.9 % (4 rows), +12 % (2) and
  // +14 % (8), 2026-12-22; within 10 % for the 4 rows. With mu = 0 it keeps sliding.
  const Travel r = sheet_travel(0.3, 0.0, 2.0, 1.5, 4, 1e3), free = sheet_travel(0.0, 0.0, 2.0, 1.5, 4, 1e3);
  const double want = 2.0 * 2.0 / (2 * 0.3 * kG);
  std::printf("rigid block, 4 rows, mu 0.3: travel %.4f m, Coulomb %.4f m (%+.1f %%); mu 0: %.4f m\n", r.along, want,
              100 * (r.along / want - 1), free.along);
  EXPECT_NEAR(r.along / want, 1.0, 0.10);
  EXPECT_GT(free.along, 2.9);
}
