// The rheology laws of slidechain, written once in C++ for the two solvers that evaluate them:
// the SPH solver (rheology.hpp) and the OpenFOAM viscosity model
// (openfoam_case/viscosity/slidechainRheology.C, built with g++ -std=c++14 by
// tools/build_openfoam_lib.sh, which adds -Isph/include). Hence plain C++14 on doubles, no
// OpenFOAM types and nothing beyond the standard library. The Python reference
// slidechain/runout/rheology.py keeps its own copy: the tests compare both solvers against it.
//
// All laws return an apparent (dynamic) viscosity mu = tau / gamma_dot in Pa.s. Regularisations:
//  - gamma_dot is floored at gamma_dot_min (> 0) before it enters any law;
//  - the normal stress entering the inertial number is sigma = max(p, p_min);
//  - mu is clipped to [0, mu_max] (a NaN becomes mu_max).
#pragma once
#include <algorithm>
#include <cmath>

namespace slidechain {
namespace rheology {

enum class Law { Newtonian, BinghamBiviscous, SaturationPowerLaw, MuI };

// The coefficients of every law, with the defaults of an absent key (sph/README.md, case key
// rheology_coeffs; openfoam_case/README.md, slidechainRheologyCoeffs).
struct Coefficients {
  Law law = Law::Newtonian;
  double mu = 1e-3;             // newtonian: dynamic viscosity (Pa.s)
  double mu_B = 1.0;            // bingham: plastic viscosity (Pa.s)
  double tau_y = 0.0;           // bingham: yield stress (Pa)
  double M = 1e4;               // bingham: viscosity ratio of the unyielded branch (eq. 17)
  double d_p = 2.5e-3;          // grain diameter (m), saturation law and mu(I)
  double rho_p = 2650.0;        // grain density (kg/m3) in I = gd d_p / sqrt(sigma / rho_p)
  double mu_s = 0.32;           // mu(I): static friction coefficient
  double mu_2 = 0.60;           // mu(I): limiting friction coefficient
  double I0 = 0.4;              // mu(I): reference inertial number
  double p_min = 10.0;          // pressure floor (Pa) for sigma
  double gamma_dot_min = 1e-6;  // shear-rate floor (1/s)
  double mu_max = 1e3;          // viscosity cap (Pa.s)
};

// Table 1 of the seed paper: mu = A(S) I^-B(S), nodes at S = 0.10, 0.20, 0.30, 0.342.
// Interpolation choice: piecewise linear in S of log10(A) and of B between nodes; constant
// extrapolation below S = 0.10 and above S = 0.342 (the ">= 34.2 %" row).
inline void saturation_coefficients(double S, double& A, double& B) {
  static const double Sn[4] = {0.10, 0.20, 0.30, 0.342};
  static const double An[4] = {9e-4, 4.2e-4, 1.3e-4, 0.17};
  static const double Bn[4] = {2.39, 2.58, 2.84, 0.85};
  if (S <= Sn[0]) { A = An[0]; B = Bn[0]; return; }
  if (S >= Sn[3]) { A = An[3]; B = Bn[3]; return; }
  int k = 0;
  while (S > Sn[k + 1]) ++k;
  const double w = (S - Sn[k]) / (Sn[k + 1] - Sn[k]);
  A = std::pow(10.0, (1.0 - w) * std::log10(An[k]) + w * std::log10(An[k + 1]));
  B = (1.0 - w) * Bn[k] + w * Bn[k + 1];
}

// Inertial number I = gamma_dot d_p / sqrt(sigma / rho_p) with the floors applied.
inline double inertial_number(const Coefficients& c, double gamma_dot, double pressure) {
  const double gd = std::max(gamma_dot, c.gamma_dot_min);
  const double sigma = std::max(pressure, c.p_min);
  return gd * c.d_p / std::sqrt(sigma / c.rho_p);
}

// Apparent viscosity (Pa.s). S is the degree of saturation in [0, 1].
inline double apparent_viscosity(const Coefficients& c, double gamma_dot, double pressure, double S) {
  const double gd = std::max(gamma_dot, c.gamma_dot_min);
  double mu = 0.0;
  switch (c.law) {
    case Law::Newtonian:
      mu = c.mu;
      break;
    case Law::BinghamBiviscous: {
      // eq. 17: tau = M mu_B gd below gd_y = tau_y / (M mu_B), tau_y + mu_B (gd - gd_y) above.
      const double gdy = c.tau_y / (c.M * c.mu_B);
      mu = gd <= gdy ? c.M * c.mu_B : (c.tau_y + c.mu_B * (gd - gdy)) / gd;
      break;
    }
    case Law::SaturationPowerLaw: {
      double A, B;
      saturation_coefficients(S, A, B);
      mu = A * std::pow(inertial_number(c, gd, pressure), -B);
      break;
    }
    case Law::MuI: {
      // Jop, Forterre & Pouliquen (2006): tau = mu(I) sigma, mu(I) = mu_s + (mu_2 - mu_s)/(1 + I0/I).
      const double I = inertial_number(c, gd, pressure);
      const double sigma = std::max(pressure, c.p_min);
      const double fr = c.mu_s + (c.mu_2 - c.mu_s) / (1.0 + c.I0 / I);
      mu = fr * sigma / gd;
      break;
    }
  }
  if (!(mu >= 0.0)) mu = c.mu_max;  // NaN guard
  return std::min(mu, c.mu_max);
}

}  // namespace rheology
}  // namespace slidechain
