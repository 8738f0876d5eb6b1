// The density check of Solver::update_state: an update that takes a particle's density to 0 or
// below stops the run with a NumericalError naming the particle, the step and the place, with the
// density floor or without it (sph/README.md, "Density floor": a floor is for a density that tends
// to 0, not for one that jumps past it).
//
// The case is the mechanism measured on the Ruedlingen mass (cap 1e4: particle 1001 fell to
// -0.0053 rho0 in one update): a particle at rho0 among neighbours whose density is 1e-3 rho0, so
// that their volumes m / rho are 1000 dx^2, moving apart. The continuity sum
// drho_i / rho_i = sum_j V_j (v_i - v_j) . grad_i W_ij, bounded by the CFL step for neighbours at
// rho0 (about 0.13 per neighbour and step at most, Wendland C2, h = 1.5 dx), is then about 1000
// times larger: measured, the centre's first update takes it to -150 rho0 (2026-12-21). With the
// floor at 0.05 the neighbours start at 0.05 rho0 (20 dx^2) and the centre still goes to -2.0 rho0;
// with the transition's 0.25 (4 dx^2) it does not go past 0 within 5 steps (measured 2026-12-21):
// that bound on the volumes is what the floor is for.
// The same block moving 1e4 times slower loses about 1 % a step (0.81 rho0 after 20 steps) and
// runs on, so the test can fail both ways. delta-SPH diffusion is off: between rho0 and 1e-3 rho0
// it overshoots too, and the test is about the continuity term.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cases.hpp"

using namespace slidechain::sph;

namespace {
// 5 x 5 particles, spacing 0.1 m, no gravity, gamma 1 (so that p sets any density ratio above
// 1e-3: rho / rho0 = 1 + p / B); the centre particle (index 12) at rho0 and at rest, the others at
// 1e-3 rho0 moving radially away from it at `speed`.
cases::Built spreading_block(double speed, double floor) {
  cases::Built b;
  const double dx = 0.1, c0 = 10.0, B = c0 * c0 * 1000.0;
  b.c.dx = dx;
  b.c.end_time = 1.0;
  b.c.gx = 0.0;
  b.c.gy = 0.0;
  b.c.sound_speed = c0;
  b.c.eos_gamma = 1.0;
  b.c.delta = 0.0;  // the continuity term alone (delta-SPH diffusion between rho0 and 1e-3 rho0 overshoots too)
  b.c.rheology.law = RheologyLaw::Newtonian;
  b.c.rheology.mu = 1e-3;
  b.c.density_floor = floor;
  b.c.tension_cutoff = true;  // as for every failed mass: the light neighbours pull on nothing
  b.c.has_domain = true;
  b.c.domain[0] = -5; b.c.domain[1] = 5; b.c.domain[2] = -5; b.c.domain[3] = 5;
  for (int j = -2; j <= 2; ++j)
    for (int i = -2; i <= 2; ++i) {
      const double x = i * dx, y = j * dx, r = std::hypot(x, y);
      b.in.x.push_back(x);
      b.in.y.push_back(y);
      b.in.u.push_back(r > 0 ? speed * x / r : 0.0);
      b.in.v.push_back(r > 0 ? speed * y / r : 0.0);
      b.in.S.push_back(0.0);
      b.in.p.push_back(r > 0 ? -B * (1.0 - 1e-3) : 0.0);
    }
  b.in.has_p = true;
  return b;
}

// the message of the NumericalError thrown within `steps` steps ("" when none)
// (centre: the lowest rho / rho0 of the centre particle after each completed step)
std::string failure(double speed, double floor, int steps, double* centre) {
  *centre = 1e300;
  auto b = spreading_block(speed, floor);
  Solver s(b.c, b.in);
  try {
    for (int k = 0; k < steps; ++k) {
      s.step();
      const auto& f = s.fluid();
      for (size_t i = 0; i < f.size(); ++i)
        if (f.id[i] == 12) *centre = std::min(*centre, f.rho[i] / f.rho0[i]);
    }
  } catch (const NumericalError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(DensityCheck, AnUpdatePastZeroStopsTheRun) {
  double centre;
  const std::string msg = failure(5.0, 0.0, 5, &centre);
  std::printf("spreading block at 5 m/s, no floor: %s\n", msg.c_str());
  EXPECT_NE(msg.find("the density of particle 12 fell to -"), std::string::npos);
  EXPECT_NE(msg.find("in one update at step"), std::string::npos);
  EXPECT_NE(msg.find("the continuity update is unstable"), std::string::npos);
}

TEST(DensityCheck, TheFloorDoesNotHideIt) {
  double centre;
  const std::string msg = failure(5.0, 0.05, 5, &centre);
  std::printf("spreading block at 5 m/s, floor 0.05: %s\n", msg.c_str());
  EXPECT_NE(msg.find("the density of particle 12 fell to -"), std::string::npos);
}

TEST(DensityCheck, SilentWhenTheUpdateIsSmall) {
  // 5e-4 m/s: the centre loses about 1e-2 of its density per step (1e4 times less)
  double centre;
  const std::string msg = failure(5e-4, 0.0, 20, &centre);
  std::printf("spreading block at 5e-4 m/s, no floor, 20 steps: lowest rho / rho0 of the centre %.4f\n", centre);
  EXPECT_EQ(msg, "");
  EXPECT_GT(centre, 0.0);
  EXPECT_LT(centre, 1.0);  // it does spread
}
