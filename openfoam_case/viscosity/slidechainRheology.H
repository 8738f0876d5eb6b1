/*---------------------------------------------------------------------------*\
  slidechain: saturation-dependent apparent viscosity for interFoam (OpenFOAM ESI v1912).

  Class
      Foam::viscosityModels::slidechainRheology

  Description
      The slidechain rheologies as an incompressible viscosity model, selected by `law`:
        saturation_power_law  mu = A(S) I^-B(S)   (seed paper eq. 13, Table 1), with
                              I = gamma_dot d_p / sqrt(sigma / rho_p), sigma = max(p, p_min)
        bingham_biviscous     eq. 17 (bi-viscous Bingham, factor M)
        mu_i                  mu = mu(I) sigma / gamma_dot, Jop, Forterre & Pouliquen (2006)
        newtonian             mu = mu
      The laws (Table 1 interpolation, floors, cap, default coefficients) are the ones of the SPH
      solver, sph/include/slidechain_sph/rheology_laws.hpp (plain C++14, no OpenFOAM types;
      tools/build_openfoam_lib.sh adds -Isph/include); tests/test_openfoam.py checks them
      against slidechain/runout/rheology.py inside interFoam. gamma_dot is
      sqrt(2) |symm(grad U)| floored at gamma_dot_min; mu is capped at mu_max; the kinematic
      viscosity returned is mu / rho with rho the phase density (the `rho` of the phase dict).
      S is the saturation field named by `SName` (default "S", e.g. carried by a
      scalarTransport function object); when no such field exists the uniform `S` is used.
      The pressure is the field `pName` (default "p"); before it exists (the model is built
      before p) sigma = p_min.

  Usage (constant/transportProperties, inside the phase dictionary)
      transportModel  slidechainRheology;
      slidechainRheologyCoeffs
      {
          law  saturation_power_law;   d_p 5e-4;  rho_p 2589;  S 1.0;
          p_min 10;  gamma_dot_min 1e-6;  mu_max 1000;
          mu 1e-3;  mu_B 1;  tau_y 100;  M 1e4;  mu_s 0.32;  mu_2 0.6;  I0 0.4;
      }
\*---------------------------------------------------------------------------*/
#ifndef slidechainRheology_H
#define slidechainRheology_H

#include "viscosityModel.H"
#include "dimensionedScalar.H"
#include "volFields.H"

#include "slidechain_sph/rheology_laws.hpp"

namespace Foam
{
namespace viscosityModels
{

class slidechainRheology
:
    public viscosityModel
{
    dictionary coeffs_;
    slidechain::rheology::Coefficients rheology_;
    dimensionedScalar rho_;
    scalar S0_;
    word SName_, pName_;
    volScalarField nu_;

    void readCoeffs();
    tmp<volScalarField> calcNu() const;

public:
    TypeName("slidechainRheology");

    slidechainRheology
    (
        const word& name,
        const dictionary& viscosityProperties,
        const volVectorField& U,
        const surfaceScalarField& phi
    );

    virtual ~slidechainRheology() = default;

    virtual tmp<volScalarField> nu() const { return nu_; }
    virtual tmp<scalarField> nu(const label patchi) const
    {
        return nu_.boundaryField()[patchi];
    }
    virtual void correct() { nu_ = calcNu(); }
    virtual bool read(const dictionary& viscosityProperties);
};

} // End namespace viscosityModels
} // End namespace Foam

#endif
