// Wendland C2 kernel properties: normalisation, zero-sum gradient, compact support.
#include <gtest/gtest.h>

#include <cmath>

#include "slidechain_sph/kernel.hpp"

using slidechain::sph::WendlandC2;

TEST(Kernel, NormalisesToOneOnALattice) {
  const double dx = 0.01;
  for (double hf : {1.2, 1.5, 2.0}) {
    WendlandC2 k(hf * dx);
    double s = 0;
    const int m = static_cast<int>(std::ceil(k.support() / dx)) + 1;
    for (int i = -m; i <= m; ++i)
      for (int j = -m; j <= m; ++j) s += k.W(std::hypot(i * dx, j * dx)) * dx * dx;
    EXPECT_NEAR(s, 1.0, 0.02) << "h/dx = " << hf;  // lattice sum, 1.8 % at h = 1.2 dx
  }
}

TEST(Kernel, IntegralIsOneByQuadrature) {
  WendlandC2 k(0.37);
  const int n = 20000;
  double s = 0;
  const double R = k.support();
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * R / n;
    s += 2 * M_PI * r * k.W(r) * R / n;
  }
  EXPECT_NEAR(s, 1.0, 1e-8);
}

TEST(Kernel, GradientSumsToZeroOnFullSupport) {
  const double dx = 0.02;
  WendlandC2 k(1.5 * dx);
  const double ox = 0.3 * dx, oy = -0.17 * dx;  // off-lattice evaluation point
  double gx = 0, gy = 0, gmag = 0;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j) {
      double ax, ay;
      k.gradW(i * dx - ox, j * dx - oy, ax, ay);
      gx += ax * dx * dx;
      gy += ay * dx * dx;
      gmag += std::hypot(ax, ay) * dx * dx;
    }
  EXPECT_LT(std::hypot(gx, gy), 0.02 * gmag);  // off-lattice: discretisation error only
  double sx = 0, sy = 0;  // on the lattice itself the sum is exactly antisymmetric
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j) {
      double ax, ay;
      k.gradW(i * dx, j * dx, ax, ay);
      sx += ax;
      sy += ay;
    }
  EXPECT_NEAR(sx, 0.0, 1e-9);
  EXPECT_NEAR(sy, 0.0, 1e-9);
}

TEST(Kernel, CompactSupportAndSmoothness) {
  WendlandC2 k(0.1);
  EXPECT_EQ(k.W(0.2), 0.0);
  EXPECT_EQ(k.W(0.25), 0.0);
  EXPECT_EQ(k.dWdr(0.2), 0.0);
  EXPECT_GT(k.W(0.1999), 0.0);
  EXPECT_LT(k.W(0.1999), 1e-12 * k.W(0.0) * 1e6);
  EXPECT_NEAR(k.dWdr(0.0), 0.0, 1e-12);
  // dW/dr against a central difference
  for (double r : {0.013, 0.05, 0.11, 0.17}) {
    const double e = 1e-6;
    EXPECT_NEAR(k.dWdr(r), (k.W(r + e) - k.W(r - e)) / (2 * e), 1e-5 * std::abs(k.dWdr(r)) + 1e-8);
    EXPECT_NEAR(k.F(r) * r, k.dWdr(r), 1e-12 * std::abs(k.dWdr(r)));
  }
  // monotone decreasing
  for (int i = 1; i < 200; ++i) EXPECT_LE(k.W(i * 0.001), k.W((i - 1) * 0.001));
}
