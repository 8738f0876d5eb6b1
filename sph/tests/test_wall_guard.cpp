// Non-penetration guard of polyline walls (wall_guard.hpp).
// 1. Geometry: the signed distance to a polyline against the exact value, at a segment, at a
//    concave and a convex vertex, behind the wall, and beyond an open end (no answer).
// 2. A cohesionless slab (tension cut-off: its stretched density below rho0 carries no pressure)
//    sliding down a 38 deg slope onto a flat bed: with the guard no particle ends behind the bed
//    or leaves the domain; with the guard off (clearance 0) about a quarter of the slab passes
//    through the concave corner, so the test can fail.
// 3. Water at rest in a tank: the guard never acts (it is a last line, not the wall model).
// 4. The same slab with the density floor at rho0 (density_floor 1; the transition writes 0.25, the
//    density of a particle with no neighbour): no particle's density falls below its rho0 and nothing passes
//    the bed; without the floor the continuity equation takes the stretched slab well below
//    rho0, so the test can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cases.hpp"
#include "slidechain_sph/wall_guard.hpp"

using namespace slidechain::sph;

TEST(WallGuard, SignedDistanceToAPolyline) {
  // fluid on the left of travel: a valley (concave vertex at the origin) then a crest (convex
  // vertex at (2, 2)) and an open end at (4, 2)
  Polyline l;
  l.x = {-2, 0, 2, 4};
  l.y = {2, 0, 2, 2};
  // travel (-2,2)->(0,0) is down-right; its left is up-right: the fluid is above the valley
  WallGuard g;
  g.build({l}, 1.0, -3, 5, -1, 3);
  double s, cx, cy, nx, ny;
  const double r2 = std::sqrt(2.0);
  // above the middle of the right flank, 0.5 from it
  ASSERT_TRUE(g.distance(1.0 - 0.5 / r2, 1.0 + 0.5 / r2, s, cx, cy, nx, ny));
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(cx, 1.0, 1e-12);
  EXPECT_NEAR(nx, -1 / r2, 1e-12);
  // behind the same flank by 0.2
  ASSERT_TRUE(g.distance(1.0 + 0.2 / r2, 1.0 - 0.2 / r2, s, cx, cy, nx, ny));
  EXPECT_NEAR(s, -0.2, 1e-12);
  // below the valley vertex: behind, at distance 0.3
  ASSERT_TRUE(g.distance(0.0, -0.3, s, cx, cy, nx, ny));
  EXPECT_NEAR(s, -0.3, 1e-12);
  EXPECT_NEAR(ny, 1.0, 1e-12);
  // above the crest vertex, outside both segments' spans: in front, distance to the vertex
  ASSERT_TRUE(g.distance(2.0 - 0.3, 2.4, s, cx, cy, nx, ny));
  EXPECT_NEAR(s, 0.5, 1e-12);  // sqrt(0.3^2 + 0.4^2) to the vertex (2, 2)
  // inside the crest (below the vertex): behind
  ASSERT_TRUE(g.distance(2.05, 1.9, s, cx, cy, nx, ny));
  EXPECT_LT(s, 0.0);
  // beyond the open end at (4, 2): no answer (fluid falls freely off a terrain's end)
  EXPECT_FALSE(g.distance(4.3, 1.9, s, cx, cy, nx, ny));
  // outside the region the guard was built for: no answer
  EXPECT_FALSE(g.distance(10.0, 10.0, s, cx, cy, nx, ny));
}

namespace {
struct Outcome {
  long removed = 0, behind = 0, corrections = 0;
  double min_ratio = 1e300;  // min over the run and the particles of rho / rho0
};
// A slab 0.3 m thick sliding down a 38 deg slope onto a flat bed (the concave corner where the
// Ruedlingen mass passed through the bed), cohesionless (tension cut-off), 2 s.
Outcome slab(double clearance, double floor = 0.0) {
  cases::Built b;
  const double dx = 0.05, t38 = std::tan(38.0 * M_PI / 180.0);
  b.c.dx = dx;
  b.c.end_time = 2.0;
  b.c.rheology.law = RheologyLaw::Newtonian;
  b.c.rheology.mu = 1.0;
  b.c.tension_cutoff = true;
  b.c.wall_bc = WallBC::NoSlip;
  b.c.wall_clearance = clearance;
  b.c.density_floor = floor;
  Polyline bed;
  bed.x = {-12, 0, 6};
  bed.y = {0, 0, 6 * t38};
  b.c.polylines.push_back(bed);
  b.c.has_domain = true;
  b.c.domain[0] = -14; b.c.domain[1] = 8; b.c.domain[2] = -6; b.c.domain[3] = 8;
  // lattice points within 0.3 m above the slope for x in [2, 5.5]
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      const double d = (y - x * t38) / std::sqrt(1 + t38 * t38);
      if (x > 2.0 && x < 5.5 && d > 0 && d < 0.3) {
        b.in.x.push_back(x); b.in.y.push_back(y); b.in.u.push_back(0); b.in.v.push_back(0);
        b.in.S.push_back(0); b.in.p.push_back(0);
      }
    }
  b.c.init_hydrostatic = true;
  Solver s(b.c, b.in);
  Outcome r;
  while (s.time() < b.c.end_time - 1e-12) {
    s.step();
    const auto& f = s.fluid();
    for (size_t i = 0; i < f.size(); ++i) r.min_ratio = std::min(r.min_ratio, f.rho[i] / f.rho0[i]);
  }
  r.removed = s.removed();
  r.corrections = s.wall_corrections();
  for (size_t i = 0; i < s.fluid().size(); ++i) {
    const double x = s.fluid().x[i], y = s.fluid().y[i];
    if (y < 0 || (x > 0 && y < x * t38)) ++r.behind;
  }
  return r;
}
// the guarded slab without the floor, run once for the two tests that read it
const Outcome& guarded_slab() {
  static const Outcome r = slab(0.25);
  return r;
}
}  // namespace

TEST(WallGuard, SlabThroughAConcaveCorner) {
  const Outcome &on = guarded_slab(), off = slab(0.0);
  std::printf("slab onto the bench: guard on: %ld removed, %ld behind, %ld corrections; off: %ld removed, %ld behind\n",
              on.removed, on.behind, on.corrections, off.removed, off.behind);
  EXPECT_EQ(on.removed, 0);
  EXPECT_EQ(on.behind, 0);
  EXPECT_GT(off.removed + off.behind, 0);  // measured 4 removed, 104 behind (2026-12-16)
}

TEST(WallGuard, DensityFloorHoldsTheStretchedSlabAtRho0) {
  const Outcome &off = guarded_slab(), on = slab(0.25, 1.0);
  std::printf("slab onto the bench, min rho/rho0: floor off %.4f, on %.4f; corrections off %ld, on %ld\n",
              off.min_ratio, on.min_ratio, off.corrections, on.corrections);
  EXPECT_LT(off.min_ratio, 0.95);  // the continuity drift the floor is for
  EXPECT_GE(on.min_ratio, 1.0);    // exact: the floor is applied after every density update
  EXPECT_EQ(on.removed, 0);
  EXPECT_EQ(on.behind, 0);
}

TEST(WallGuard, IdleForWaterAtRest) {
  auto b = cases::hydrostatic_tank(0.025, 0.5, 0.5);
  b.c.end_time = 0.5;
  Solver s(b.c, b.in);
  while (s.time() < b.c.end_time - 1e-12) s.step();
  std::printf("tank at rest, 0.5 s: %ld wall corrections\n", s.wall_corrections());
  EXPECT_EQ(s.wall_corrections(), 0);
}
