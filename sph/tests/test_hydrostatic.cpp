// Hydrostatic tank: after 1 s the bottom pressure is within 2 % of rho g H and spurious speeds
// stay below 1 % of sqrt(g H).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cases.hpp"

using namespace slidechain::sph;

TEST(Hydrostatic, PressureAndSpuriousSpeedAfterOneSecond) {
  const double dx = 0.025, W = 0.5, H = 0.5, g = 9.81;
  auto b = cases::hydrostatic_tank(dx, W, H);
  Solver s(b.c, b.in);
  while (s.time() < 1.0 - 1e-12) s.step();
  const FluidArrays& f = s.fluid();
  // bottom pressure: extrapolate the lowest fluid row (y = dx/2) to y = 0 with rho g
  double psum = 0, vmax = 0;
  int cnt = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    vmax = std::max(vmax, std::hypot(f.u[i], f.v[i]));
    if (f.y[i] < dx) {
      psum += f.p[i] + f.rho0[i] * g * f.y[i];
      ++cnt;
    }
  }
  ASSERT_GT(cnt, 0);
  const double pb = psum / cnt, pe = 1000.0 * g * H;
  std::printf("hydrostatic: steps %ld, bottom p %.2f Pa vs %.2f (err %.3f %%), max speed %.3e = %.3f %% sqrt(gH)\n",
              s.steps(), pb, pe, 100 * (pb - pe) / pe, vmax, 100 * vmax / std::sqrt(g * H));
  EXPECT_LT(std::abs(pb - pe) / pe, 0.02);
  EXPECT_LT(vmax, 0.01 * std::sqrt(g * H));
}
