// Rheology of slidechain-sph. The laws (apparent viscosity, inertial number, Table 1) are in
// rheology_laws.hpp, shared with the OpenFOAM viscosity model; here their names in the case file
// and the bulk density of eq. 16. Checked against the Python reference slidechain/runout/rheology.py by
// tests/test_sph.py (through the CLI) and sph/tests/test_rheology.cpp.
#pragma once
#include <string>

#include "slidechain_sph/rheology_laws.hpp"

namespace slidechain::sph {

using RheologyLaw = rheology::Law;
using RheologyParams = rheology::Coefficients;
using rheology::apparent_viscosity;
using rheology::inertial_number;
using rheology::saturation_coefficients;

RheologyLaw parse_rheology_law(const std::string& name);  // throws std::invalid_argument
std::string rheology_law_name(RheologyLaw law);

// Bulk density of the wet flowing mass, eq. 16: rho_b = (1 - kappa) rho_p + kappa S rho_w.
double bulk_density(double kappa, double rho_p, double rho_w, double S);

}  // namespace slidechain::sph
