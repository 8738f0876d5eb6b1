// Rheology laws against reference values of slidechain/runout/rheology.py (computed with numpy; the
// pytest tests/test_sph.py compares a larger table through the CLI) and their limits.
#include <gtest/gtest.h>

#include <cmath>

#include "slidechain_sph/rheology.hpp"

using namespace slidechain::sph;

namespace {
RheologyParams sat() {
  RheologyParams p;
  p.law = RheologyLaw::SaturationPowerLaw;
  p.d_p = 2.5e-3; p.rho_p = 2625; p.p_min = 10; p.gamma_dot_min = 1e-6; p.mu_max = 1e3;
  return p;
}
RheologyParams mui() {
  RheologyParams p = sat();
  p.law = RheologyLaw::MuI;
  p.mu_s = 0.32; p.mu_2 = 0.6; p.I0 = 0.4;
  return p;
}
RheologyParams bing() {
  RheologyParams p;
  p.law = RheologyLaw::BinghamBiviscous;
  p.mu_B = 100; p.tau_y = 120; p.M = 1e4; p.gamma_dot_min = 1e-6; p.mu_max = 1e7;
  return p;
}
}  // namespace

TEST(Rheology, MatchesPythonReferenceValues) {
  struct Row { double S, gd, p, sat, mui, bing; };
  // python: slidechain/runout/rheology.py (saturation_power_law, mu_i, bingham_biviscous) at these points
  const Row rows[] = {
      {0.1, 1.0, 1000.0, 470.2257046887221, 322.8069009350438, 219.988},
      {0.25, 10.0, 5000.0, 12.28465718924136, 166.06530656844396, 111.99879999999999},
      {0.32, 0.5, 200.0, 108.09631701136699, 129.25380070097714, 339.976},
      {0.5, 3.0, 50.0, 2.021059705752112, 5.891500359728007, 139.996},
  };
  for (const Row& r : rows) {
    EXPECT_NEAR(apparent_viscosity(sat(), r.gd, r.p, r.S), r.sat, 1e-12 * r.sat);
    EXPECT_NEAR(apparent_viscosity(mui(), r.gd, r.p, r.S), r.mui, 1e-12 * r.mui);
    EXPECT_NEAR(apparent_viscosity(bing(), r.gd, r.p, r.S), r.bing, 1e-12 * r.bing);
  }
  EXPECT_DOUBLE_EQ(bulk_density(0.4, 2625, 1000, 0.3), 1695.0);
}

TEST(Rheology, Table1NodesAndInterpolation) {
  double A, B;
  const double S[] = {0.10, 0.20, 0.30, 0.342}, As[] = {9e-4, 4.2e-4, 1.3e-4, 0.17}, Bs[] = {2.39, 2.58, 2.84, 0.85};
  for (int k = 0; k < 4; ++k) {
    saturation_coefficients(S[k], A, B);
    EXPECT_NEAR(A, As[k], 1e-12 * As[k]);
    EXPECT_NEAR(B, Bs[k], 1e-12);
  }
  saturation_coefficients(0.0, A, B);  // constant below 10 %
  EXPECT_NEAR(A, 9e-4, 1e-15);
  saturation_coefficients(0.9, A, B);  // constant above critical saturation
  EXPECT_NEAR(B, 0.85, 1e-15);
  saturation_coefficients(0.15, A, B);  // geometric mean of A, arithmetic mean of B
  EXPECT_NEAR(A, std::sqrt(9e-4 * 4.2e-4), 1e-12);
  EXPECT_NEAR(B, 0.5 * (2.39 + 2.58), 1e-12);
}

TEST(Rheology, RegularisationCapsAndFloors) {
  RheologyParams p = sat();
  EXPECT_DOUBLE_EQ(apparent_viscosity(p, 0.0, 1e4, 0.2), p.mu_max);    // I -> 0: capped
  EXPECT_DOUBLE_EQ(apparent_viscosity(p, 5.0, -300, 0.2), apparent_viscosity(p, 5.0, p.p_min, 0.2));  // floor
  RheologyParams q = mui();
  EXPECT_DOUBLE_EQ(apparent_viscosity(q, 0.0, 1e3, 0.2), q.mu_max);
  // mu(I) tends to mu_2 sigma / gd at large I and mu_s sigma / gd at small I
  const double sigma = 1e3;
  q.mu_max = 1e12;
  const double big = 1e7, small = 1e-3;
  EXPECT_NEAR(apparent_viscosity(q, big, sigma, 0) * big / sigma, 0.6, 2e-3);
  EXPECT_NEAR(apparent_viscosity(q, small, sigma, 0) * small / sigma, 0.32, 2e-3);
  // Bingham: continuous at the yield shear rate, tends to mu_B at large rates
  RheologyParams b = bing();
  const double gdy = b.tau_y / (b.M * b.mu_B);
  EXPECT_NEAR(apparent_viscosity(b, gdy * (1 - 1e-9), 0, 0), apparent_viscosity(b, gdy * (1 + 1e-9), 0, 0), 1e-3);
  EXPECT_NEAR(apparent_viscosity(b, 1e8, 0, 0), b.mu_B, 1e-3);
  RheologyParams n;
  n.law = RheologyLaw::Newtonian;
  n.mu = 0.5;
  EXPECT_DOUBLE_EQ(apparent_viscosity(n, 123.0, 0, 0), 0.5);
}

TEST(Rheology, LawNames) {
  for (auto law : {RheologyLaw::Newtonian, RheologyLaw::BinghamBiviscous, RheologyLaw::SaturationPowerLaw, RheologyLaw::MuI})
    EXPECT_EQ(parse_rheology_law(rheology_law_name(law)), law);
  EXPECT_THROW(parse_rheology_law("Newtonian"), std::invalid_argument);
}
