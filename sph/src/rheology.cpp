#include "slidechain_sph/rheology.hpp"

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

double bulk_density(double kappa, double rho_p, double rho_w, double S) {
  return (1.0 - kappa) * rho_p + kappa * S * rho_w;
}

}  // namespace slidechain::sph
