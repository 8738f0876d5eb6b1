/*---------------------------------------------------------------------------*\
  slidechain: saturation-dependent apparent viscosity for interFoam. See the header.
  References: seed paper eqs. 13 and 17 and Table 1; Jop, Forterre & Pouliquen (2006),
  Nature 441:727 (mu(I)).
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

void Foam::viscosityModels::slidechainRheology::saturationCoefficients
(
    scalar S, scalar& A, scalar& B
)
{
    // Nodes S = 0.10, 0.20, 0.30, 0.342; log10(A) and B linear in S between nodes,
    // constant outside [0.10, 0.342] (the ">= 34.2 %" row holds above).
    static const scalar Sn[4] = {0.10, 0.20, 0.30, 0.342};
    static const scalar An[4] = {9e-4, 4.2e-4, 1.3e-4, 0.17};
    static const scalar Bn[4] = {2.39, 2.58, 2.84, 0.85};
    if (S <= Sn[0]) { A = An[0]; B = Bn[0]; return; }
    if (S >= Sn[3]) { A = An[3]; B = Bn[3]; return; }
    label k = 0;
    while (S > Sn[k + 1]) ++k;
    const scalar w = (S - Sn[k])/(Sn[k + 1] - Sn[k]);
    A = Foam::pow(10.0, (1.0 - w)*Foam::log10(An[k]) + w*Foam::log10(An[k + 1]));
    B = (1.0 - w)*Bn[k] + w*Bn[k + 1];
}

Foam::scalar Foam::viscosityModels::slidechainRheology::apparentViscosity
(
    scalar gammaDot, scalar p, scalar S
) const
{
    const scalar gd = max(gammaDot, gdMin_);
    const scalar sigma = max(p, pMin_);
    scalar mu = 0;
    switch (law_)
    {
        case Law::newtonian:
            mu = mu_;
            break;
        case Law::binghamBiviscous:
        {
            const scalar gdy = tauY_/(M_*muB_);
            mu = gd <= gdy ? M_*muB_ : (tauY_ + muB_*(gd - gdy))/gd;
            break;
        }
        case Law::saturationPowerLaw:
        {
            scalar A, B;
            saturationCoefficients(S, A, B);
            const scalar I = gd*dp_/Foam::sqrt(sigma/rhop_);
            mu = A*Foam::pow(I, -B);
            break;
        }
        case Law::muI:
        {
            const scalar I = gd*dp_/Foam::sqrt(sigma/rhop_);
            mu = (muS_ + (mu2_ - muS_)/(1.0 + I0_/I))*sigma/gd;
            break;
        }
    }
    if (!(mu >= 0)) mu = muMax_;   // NaN guard
    return min(mu, muMax_);
}

void Foam::viscosityModels::slidechainRheology::readCoeffs()
{
    coeffs_ = viscosityProperties_.optionalSubDict(typeName + "Coeffs");
    const word law(coeffs_.lookup("law"));
    if (law == "saturation_power_law") law_ = Law::saturationPowerLaw;
    else if (law == "bingham_biviscous") law_ = Law::binghamBiviscous;
    else if (law == "mu_i") law_ = Law::muI;
    else if (law == "newtonian") law_ = Law::newtonian;
    else
    {
        FatalIOErrorInFunction(coeffs_)
            << "law " << law << " is not one of saturation_power_law, bingham_biviscous,"
            << " mu_i, newtonian" << exit(FatalIOError);
    }
    rho_ = dimensionedScalar("rho", dimDensity, viscosityProperties_);
    dp_ = coeffs_.lookupOrDefault<scalar>("d_p", 5e-4);
    rhop_ = coeffs_.lookupOrDefault<scalar>("rho_p", 2650);
    S0_ = coeffs_.lookupOrDefault<scalar>("S", 1.0);
    pMin_ = coeffs_.lookupOrDefault<scalar>("p_min", 10);
    gdMin_ = coeffs_.lookupOrDefault<scalar>("gamma_dot_min", 1e-6);
    muMax_ = coeffs_.lookupOrDefault<scalar>("mu_max", 1e3);
    mu_ = coeffs_.lookupOrDefault<scalar>("mu", 1e-3);
    muB_ = coeffs_.lookupOrDefault<scalar>("mu_B", 1.0);
    tauY_ = coeffs_.lookupOrDefault<scalar>("tau_y", 0.0);
    M_ = coeffs_.lookupOrDefault<scalar>("M", 1e4);
    muS_ = coeffs_.lookupOrDefault<scalar>("mu_s", 0.32);
    mu2_ = coeffs_.lookupOrDefault<scalar>("mu_2", 0.60);
    I0_ = coeffs_.lookupOrDefault<scalar>("I0", 0.4);
    SName_ = coeffs_.lookupOrDefault<word>("SName", "S");
    pName_ = coeffs_.lookupOrDefault<word>("pName", "p");
    if (dp_ <= 0 || rhop_ <= 0 || pMin_ <= 0 || gdMin_ <= 0 || muMax_ <= 0 || muB_ <= 0
        || M_ < 1 || rho_.value() <= 0)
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
        const scalar p = pPtr ? (*pPtr)[celli] : pMin_;
        const scalar S = SPtr ? (*SPtr)[celli] : S0_;
        nuI[celli] = apparentViscosity(gd[celli], p, S)/rho;
    }
    volScalarField::Boundary& nuB = nu.boundaryFieldRef();
    forAll(nuB, patchi)
    {
        scalarField& nuP = nuB[patchi];
        const scalarField& gdP = gd.boundaryField()[patchi];
        forAll(nuP, facei)
        {
            const scalar p = pPtr ? pPtr->boundaryField()[patchi][facei] : pMin_;
            const scalar S = SPtr ? SPtr->boundaryField()[patchi][facei] : S0_;
            nuP[facei] = apparentViscosity(gdP[facei], p, S)/rho;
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
    law_(Law::newtonian),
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
