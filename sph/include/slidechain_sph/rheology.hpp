// Rheology laws of slidechain-sph. Each law is defined once here (rheology.cpp) and checked
// against the Python reference scripts/rheology.py by tests/test_sph.py.
//
// All laws return an apparent (dynamic) viscosity mu = tau / gamma_dot in Pa.s, capped at
// mu_max. Regularisations (also stated in sph/README.md):
//  - gamma_dot is floored at gamma_dot_min (> 0) before it enters any law;
//  - the normal stress entering the inertial number is sigma = max(p, p_min);
//  - mu is clipped to [0, mu_max].
#pragma once
#include <string>

namespace slidechain::sph {

enum class RheologyLaw { Newtonian, BinghamBiviscous, SaturationPowerLaw, MuI };

RheologyLaw parse_rheology_law(const std::string& name);  // throws std::invalid_argument
std::string rheology_law_name(RheologyLaw law);

struct RheologyParams {
  RheologyLaw law = RheologyLaw::Newtonian;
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

// Table 1 of the seed paper, interpolated in S (see rheology.cpp).
void saturation_coefficients(double S, double& A, double& B);

// Inertial number I = gamma_dot d_p / sqrt(sigma / rho_p) with the floors applied.
double inertial_number(const RheologyParams& p, double gamma_dot, double pressure);

// Apparent viscosity (Pa.s). S is the degree of saturation in [0, 1].
double apparent_viscosity(const RheologyParams& p, double gamma_dot, double pressure, double S);

// Bulk density of the wet flowing mass, eq. 16: rho_b = (1 - kappa) rho_p + kappa S rho_w.
double bulk_density(double kappa, double rho_p, double rho_w, double S);

}  // namespace slidechain::sph
