#include "slidechain_sph/rheology.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slidechain::sph {

RheologyLaw parse_rheology_law(const std::string& n) {
  if (n == "newtonian") return RheologyLaw::Newtonian;
  if (n == "bingham_biviscous") return RheologyLaw::BinghamBiviscous;
  if (n == "saturation_power_law") return RheologyLaw::SaturationPowerLaw;
  if (n == "mu_i") return RheologyLaw::MuI;
  throw std::invalid_argument("unknown rheology '" + n +
                              "' (expected newtonian, bingham_biviscous, saturation_power_law, mu_i)");
}

std::string rheology_law_name(RheologyLaw law) {
  switch (law) {
    case RheologyLaw::Newtonian: return "newtonian";
    case RheologyLaw::BinghamBiviscous: return "bingham_biviscous";
    case RheologyLaw::SaturationPowerLaw: return "saturation_power_law";
    case RheologyLaw::MuI: return "mu_i";
  }
  return "?";
}

// Table 1 (seed paper): mu = A(S) I^-B(S). Nodes at S = 0.10, 0.20, 0.30, 0.342.
// Interpolation choice: piecewise linear in S of log10(A) and of B between nodes; constant
// extrapolation below S = 0.10 and above S = 0.342 (the ">= 34.2 %" row).
void saturation_coefficients(double S, double& A, double& B) {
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

double inertial_number(const RheologyParams& p, double gamma_dot, double pressure) {
  const double gd = std::max(gamma_dot, p.gamma_dot_min);
  const double sigma = std::max(pressure, p.p_min);
  return gd * p.d_p / std::sqrt(sigma / p.rho_p);
}

double apparent_viscosity(const RheologyParams& p, double gamma_dot, double pressure, double S) {
  const double gd = std::max(gamma_dot, p.gamma_dot_min);
  double mu = 0.0;
  switch (p.law) {
    case RheologyLaw::Newtonian:
      mu = p.mu;
      break;
    case RheologyLaw::BinghamBiviscous: {
      // eq. 17: tau = M mu_B gd below gd_y = tau_y / (M mu_B), tau_y + mu_B (gd - gd_y) above.
      const double gdy = p.tau_y / (p.M * p.mu_B);
      mu = gd <= gdy ? p.M * p.mu_B : (p.tau_y + p.mu_B * (gd - gdy)) / gd;
      break;
    }
    case RheologyLaw::SaturationPowerLaw: {
      double A, B;
      saturation_coefficients(S, A, B);
      mu = A * std::pow(inertial_number(p, gd, pressure), -B);
      break;
    }
    case RheologyLaw::MuI: {
      // Jop, Forterre & Pouliquen (2006): tau = mu(I) sigma, mu(I) = mu_s + (mu_2 - mu_s)/(1 + I0/I).
      const double I = inertial_number(p, gd, pressure);
      const double sigma = std::max(pressure, p.p_min);
      const double fr = p.mu_s + (p.mu_2 - p.mu_s) / (1.0 + p.I0 / I);
      mu = fr * sigma / gd;
      break;
    }
  }
  if (!(mu >= 0.0)) mu = p.mu_max;  // NaN guard
  return std::min(mu, p.mu_max);
}

double bulk_density(double kappa, double rho_p, double rho_w, double S) {
  return (1.0 - kappa) * rho_p + kappa * S * rho_w;
}

}  // namespace slidechain::sph
