// Plane Poiseuille flow, Newtonian and bi-viscous Bingham (eq. 17), against the exact profiles
// of ../shared/REFERENCES.md: L2 error below 3 %. Periodic in x, no-slip walls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cases.hpp"

using namespace slidechain::sph;

namespace {

// u(y) for a channel of width W (walls y = 0, W), G = rho gx, yield stress tau_y, viscosity mu.
double bingham_exact(double y, double W, double G, double tau_y, double mu) {
  const double h = 0.5 * W, x = std::min(y, W - y), y0 = tau_y / G, X = h - y0;
  if (y0 >= h) return 0.0;
  if (x < X) return (G * (h * x - 0.5 * x * x) - tau_y * x) / mu;
  return (h * G - tau_y) * (h * G - tau_y) / (2 * mu * G);
}

double l2_error(const Solver& s, double W, double G, double tau_y, double mu) {
  const FluidArrays& f = s.fluid();
  double num = 0, den = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const double ue = bingham_exact(f.y[i], W, G, tau_y, mu);
    num += (f.u[i] - ue) * (f.u[i] - ue);
    den += ue * ue;
  }
  return std::sqrt(num / den);
}

}  // namespace

TEST(Poiseuille, NewtonianExplicit) {
  const double W = 1.0, dx = 0.05, rho = 1000, mu = 100.0, gx = 0.08;  // u_max = gx W^2 / (8 nu) = 0.1 m/s, c0 = 1 m/s
  RheologyParams r;
  r.law = RheologyLaw::Newtonian;
  r.mu = mu;
  auto b = cases::poiseuille(dx, W, 0.5, gx, 1.0, 6.0, r);
  b.c.viscous_solver = ViscousSolver::Explicit;
  Solver s(b.c, b.in);
  while (s.time() < b.c.end_time - 1e-12) s.step();
  const double e = l2_error(s, W, rho * gx, 0.0, mu);
  std::printf("poiseuille newtonian (explicit): %zu particles, %ld steps, L2 %.3f %%\n", s.fluid().size(), s.steps(), 100 * e);
  EXPECT_LT(e, 0.03);
}

TEST(Poiseuille, NewtonianImplicit) {
  const double W = 1.0, dx = 0.05, rho = 1000, mu = 100.0, gx = 0.08;
  RheologyParams r;
  r.law = RheologyLaw::Newtonian;
  r.mu = mu;
  auto b = cases::poiseuille(dx, W, 0.5, gx, 1.0, 6.0, r);
  b.c.viscous_solver = ViscousSolver::Implicit;
  Solver s(b.c, b.in);
  while (s.time() < b.c.end_time - 1e-12) s.step();
  const double e = l2_error(s, W, rho * gx, 0.0, mu);
  std::printf("poiseuille newtonian (implicit): %ld steps, %ld CG iterations, L2 %.3f %%\n", s.steps(), s.cg_iterations(), 100 * e);
  EXPECT_LT(e, 0.03);
}

namespace {

// The bi-viscous Bingham channel, implicit viscous step, with the pair viscosity mu_i + mu_j
// (viscosity_mean arithmetic) or 4 mu_i mu_j / (mu_i + mu_j) (harmonic): its L2 error.
double bingham_channel(bool harmonic) {
  const double W = 1.0, rho = 1000, mu = 100.0, gx = 0.08;
  const double G = rho * gx, tau_y = 0.15 * G;  // plug half-width y0 = 0.15 m
  RheologyParams r;
  r.law = RheologyLaw::BinghamBiviscous;
  r.mu_B = mu;
  r.tau_y = tau_y;
  r.M = 1e4;
  r.mu_max = 1e7;
  auto b = cases::poiseuille(0.025, W, 0.5, gx, 1.0, 8.0, r);  // 40 particles across: the plug needs them
  b.c.viscous_solver = ViscousSolver::Implicit;
  b.c.harmonic_viscosity = harmonic;
  Solver s(b.c, b.in);
  while (s.time() < b.c.end_time - 1e-12) s.step();
  const double e = l2_error(s, W, G, tau_y, mu);
  std::printf("poiseuille bingham M=1e4 (implicit, %s pair viscosity): %ld steps, %ld CG iterations, L2 %.3f %%\n",
              harmonic ? "harmonic" : "arithmetic", s.steps(), s.cg_iterations(), 100 * e);
  return e;
}

}  // namespace

TEST(Poiseuille, BinghamBiviscousImplicit) { EXPECT_LT(bingham_channel(false), 0.03); }

// the plug edge is a jump of M = 1e4 in viscosity, where the two pair means differ most; the
// exact profile holds within the same 3 % with the harmonic one
TEST(Poiseuille, BinghamBiviscousHarmonicPairViscosity) { EXPECT_LT(bingham_channel(true), 0.03); }

TEST(Poiseuille, NewtonianNavierSlip) {
  // exact: u(y) = G / (2 mu) [y (W - y) + l_s W] for slip length l_s on both walls
  const double W = 1.0, dx = 0.05, rho = 1000, mu = 100.0, gx = 0.08, ls = 0.05, G = rho * gx;
  RheologyParams r;
  r.law = RheologyLaw::Newtonian;
  r.mu = mu;
  auto b = cases::poiseuille(dx, W, 0.5, gx, 1.0, 8.0, r);
  b.c.wall_bc = WallBC::NavierSlip;
  b.c.slip_length = ls;
  Solver s(b.c, b.in);
  while (s.time() < b.c.end_time - 1e-12) s.step();
  const FluidArrays& f = s.fluid();
  double num = 0, den = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const double ue = G / (2 * mu) * (f.y[i] * (W - f.y[i]) + ls * W);
    num += (f.u[i] - ue) * (f.u[i] - ue);
    den += ue * ue;
  }
  const double e = std::sqrt(num / den);
  std::printf("poiseuille newtonian navier slip l_s = %.2f: L2 %.3f %%\n", ls, 100 * e);
  EXPECT_LT(e, 0.03);
}
