/*---------------------------------------------------------------------------*\
  slidechain: saturation-dependent apparent viscosity for interFoam. See the header; the laws
  (seed paper eqs. 13 and 17 and Table 1; Jop, Forterre & Pouliquen (2006), Nature 441:727,
  mu(I)) are sph/include/slidechain_sph/rheology_laws.hpp, shared with the SPH solver.
\*---------------------------------------------------------------------------*/
#include "slidechainRheology.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace viscosityModels
{
    defineTypeNameAndDebug(slidechainRheology, 0);
    addToRunTimeSelectionTable(viscosityModel, slidechainRheology, dictionary);
}
}

void Foam::viscosityModels::slidechainRheology::readCoeffs()
{
    coeffs_ = viscosityProperties_.optionalSubDict(typeName + "Coeffs");
    const word law(coeffs_.lookup("law"));
    namespace rh = slidechain::rheology;
    rh::Coefficients& c = rheology_;
    c = rh::Coefficients();  // the defaults of the keys left out
    if (law == "saturation_power_law") c.law = rh::Law::SaturationPowerLaw;
    else if (law == "bingham_biviscous") c.law = rh::Law::BinghamBiviscous;
    else if (law == "mu_i") c.law = rh::Law::MuI;
    else if (law == "newtonian") c.law = rh::Law::Newtonian;
    else
    {
        FatalIOErrorInFunction(coeffs_)
            << "law " << law << " is not one of saturation_power_law, bingham_biviscous,"
            << " mu_i, newtonian" << exit(FatalIOError);
    }
    rho_ = dimensionedScalar("rho", dimDensity, viscosityProperties_);
    // d_p: this model's own default (the SPH case file requires the key)
    c.d_p = coeffs_.lookupOrDefault<scalar>("d_p", 5e-4);
    c.rho_p = coeffs_.lookupOrDefault<scalar>("rho_p", c.rho_p);
    S0_ = coeffs_.lookupOrDefault<scalar>("S", 1.0);
    c.p_min = coeffs_.lookupOrDefault<scalar>("p_min", c.p_min);
    c.gamma_dot_min = coeffs_.lookupOrDefault<scalar>("gamma_dot_min", c.gamma_dot_min);
    c.mu_max = coeffs_.lookupOrDefault<scalar>("mu_max", c.mu_max);
    c.mu = coeffs_.lookupOrDefault<scalar>("mu", c.mu);
    c.mu_B = coeffs_.lookupOrDefault<scalar>("mu_B", c.mu_B);
    c.tau_y = coeffs_.lookupOrDefault<scalar>("tau_y", c.tau_y);
    c.M = coeffs_.lookupOrDefault<scalar>("M", c.M);
    c.mu_s = coeffs_.lookupOrDefault<scalar>("mu_s", c.mu_s);
    c.mu_2 = coeffs_.lookupOrDefault<scalar>("mu_2", c.mu_2);
    c.I0 = coeffs_.lookupOrDefault<scalar>("I0", c.I0);
    SName_ = coeffs_.lookupOrDefault<word>("SName", "S");
    pName_ = coeffs_.lookupOrDefault<word>("pName", "p");
    if (c.d_p <= 0 || c.rho_p <= 0 || c.p_min <= 0 || c.gamma_dot_min <= 0 || c.mu_max <= 0
        || c.mu_B <= 0 || c.M < 1 || rho_.value() <= 0)
    {
        FatalIOErrorInFunction(coeffs_)
            << "d_p, rho_p, p_min, gamma_dot_min, mu_max, mu_B and rho must be > 0, M >= 1"
            << exit(FatalIOError);
    }
}

Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::slidechainRheology::calcNu() const
{
    const fvMesh& mesh = U_.mesh();
    tmp<volScalarField> tgd = strainRate();
    const volScalarField& gd = tgd();
    const volScalarField* pPtr =
        mesh.foundObject<volScalarField>(pName_)
      ? &mesh.lookupObject<volScalarField>(pName_) : nullptr;
    const volScalarField* SPtr =
        mesh.foundObject<volScalarField>(SName_)
      ? &mesh.lookupObject<volScalarField>(SName_) : nullptr;

    tmp<volScalarField> tnu
    (
        new volScalarField
        (
            IOobject(name_ + "Calc", mesh.time().timeName(), mesh,
                     IOobject::NO_READ, IOobject::NO_WRITE, false),
            mesh,
            dimensionedScalar("nu", dimViscosity, 0)
        )
    );
    volScalarField& nu = tnu.ref();
    const scalar rho = rho_.value();

    scalarField& nuI = nu.primitiveFieldRef();
    forAll(nuI, celli)
    {
        const scalar p = pPtr ? (*pPtr)[celli] : rheology_.p_min;
        const scalar S = SPtr ? (*SPtr)[celli] : S0_;
        nuI[celli] = slidechain::rheology::apparent_viscosity(rheology_, gd[celli], p, S)/rho;
    }
    volScalarField::Boundary& nuB = nu.boundaryFieldRef();
    forAll(nuB, patchi)
    {
        scalarField& nuP = nuB[patchi];
        const scalarField& gdP = gd.boundaryField()[patchi];
        forAll(nuP, facei)
        {
            const scalar p = pPtr ? pPtr->boundaryField()[patchi][facei] : rheology_.p_min;
            const scalar S = SPtr ? SPtr->boundaryField()[patchi][facei] : S0_;
            nuP[facei] = slidechain::rheology::apparent_viscosity(rheology_, gdP[facei], p, S)/rho;
        }
    }
    return tnu;
}

Foam::viscosityModels::slidechainRheology::slidechainRheology
(
    const word& name,
    const dictionary& viscosityProperties,
    const volVectorField& U,
    const surfaceScalarField& phi
)
:
    viscosityModel(name, viscosityProperties, U, phi),
    coeffs_(),
    rheology_(),
    rho_("rho", dimDensity, 1.0),
    nu_
    (
        IOobject(name, U.time().timeName(), U.db(), IOobject::NO_READ, IOobject::AUTO_WRITE),
        U.mesh(),
        dimensionedScalar("nu", dimViscosity, 0)
    )
{
    readCoeffs();
    nu_ = calcNu();
}

bool Foam::viscosityModels::slidechainRheology::read(const dictionary& viscosityProperties)
{
    viscosityModel::read(viscosityProperties);
    readCoeffs();
    return true;
}
