// SSRMohrCoulomb.cpp -- compiled Mohr-Coulomb return mapping for the SSR (freefem/ssr.edp).
//
// Elastic-perfectly plastic Mohr-Coulomb, plane strain, non-associated (dilation psi), return in
// principal stresses after de Souza Neto, Peric & Owen (2008), "Computational Methods for
// Plasticity", sec. 8.2: one-vector return to the main plane, two-vector return to the right
// (s1 = s2) or left (s2 = s3) edge, apex p = c cot(phi). Tension positive; effective stresses.
//   f = (s1 - s3) + (s1 + s3) sin(phi) - 2 c cos(phi),   s1 >= s2 >= s3 (szz included)
//   g = (s1 - s3) + (s1 + s3) sin(psi)
// The same algorithm, written point by point in the FreeFEM language, is the macro MCRETURN of
// freefem/include/ssr_mohrcoulomb.idp; `FreeFem++-nw freefem/ssr.edp -ssr.selftest 1` checks this
// function against it on random stress states.
//
// Why compiled: the SSR calls the return mapping once per plastic iteration on every quadrature
// point (11184 on the Park mesh); interpreted, even on whole arrays with 0/1 branch indicators,
// it cost 2.0 ms per call, a third of an iteration; this loop costs about 0.1 ms.
//
// FreeFEM use:   load "SSRMohrCoulomb"
//   long n = ssrReturnMap(S, P, fpos);
//   S    real[int] of 4 nq: [sx | sy | sxy | szz] trial stresses in, returned stresses out;
//   P    real[int] of 6 nq: [c | sin phi | cos phi | sin psi | lambda | G] per point (phi, psi
//        > 0 not required: phi = 0 gives the Tresca limit, its apex is not reached);
//   fpos real[int] of nq: max(f_trial, 0) out (> 0 at plastic points);
//   n    the number of plastic points.
// Built by scripts/setup.sh (ff-c++) into build/freefem/SSRMohrCoulomb.so (FF_LOADPATH, tools.env).
#include "ff++.hpp"

namespace {

struct Principal {
  double s1, s2, s3;
};

// Return of the ordered principal trial stresses t (s1 >= s2 >= s3) with yield value f > 0;
// lam, G elastic constants; c, sph, cph, sps strength at this SRF.
Principal mc_return(const Principal &t, double f, double c, double sph, double cph, double sps,
                    double lam, double G) {
  const double ls = 2. * lam * sps;              // lambda * d(tr g)/d sigma
  const double cx = ls + 2. * G * (1. + sps);    // D dg/dsigma on s1
  const double cy = ls;                          // ... on s2
  const double cz = ls - 2. * G * (1. - sps);    // ... on s3
  const double a = 4. * lam * sph * sps + 4. * G * (1. + sph * sps);   // df/dsigma . D dg/dsigma
  // main plane
  double dg = f / a;
  Principal m{t.s1 - dg * cx, t.s2 - dg * cy, t.s3 - dg * cz};
  if (m.s1 >= m.s2 && m.s2 >= m.s3) return m;
  Principal e;
  double ga, gb;
  if (m.s2 > m.s1) {   // right edge s1 = s2: planes (s1, s3) and (s2, s3)
    const double b = 4. * lam * sph * sps + 2. * G * (1. - sph) * (1. - sps);
    const double fb = (t.s2 - t.s3) + (t.s2 + t.s3) * sph - 2. * c * cph;
    const double det = a * a - b * b;
    ga = (a * f - b * fb) / det;
    gb = (a * fb - b * f) / det;
    e = {t.s1 - ga * cx - gb * cy, t.s2 - ga * cy - gb * cx, t.s3 - (ga + gb) * cz};
    if (ga >= 0. && gb >= 0. && e.s2 - e.s3 >= 0.) return e;
  } else {             // left edge s2 = s3: planes (s1, s3) and (s1, s2)
    const double b = 4. * lam * sph * sps + 2. * G * (1. + sph) * (1. + sps);
    const double fb = (t.s1 - t.s2) + (t.s1 + t.s2) * sph - 2. * c * cph;
    const double det = a * a - b * b;
    ga = (a * f - b * fb) / det;
    gb = (a * fb - b * f) / det;
    e = {t.s1 - (ga + gb) * cx, t.s2 - ga * cy - gb * cz, t.s3 - ga * cz - gb * cy};
    if (ga >= 0. && gb >= 0. && e.s1 - e.s2 >= 0.) return e;
  }
  // apex: the hydrostatic stress p = c cot(phi)
  const double p = sph > 0. ? c * cph / sph : (e.s1 + e.s2 + e.s3) / 3.;
  return {p, p, p};
}

long ssr_return_map(KN<double> *const &S, KN<double> *const &P, KN<double> *const &fpos) {
  const long nq = fpos->N();
  if (S->N() != 4 * nq || P->N() != 6 * nq)
    ExecError("ssrReturnMap: need S of 4 nq, P of 6 nq and fpos of nq values");
  double *sx = &(*S)[0], *sy = sx + nq, *sxy = sy + nq, *sz = sxy + nq;
  const double *c = &(*P)[0], *sph = c + nq, *cph = sph + nq, *sps = cph + nq, *lam = sps + nq,
               *G = lam + nq;
  double *fp = &(*fpos)[0];
  long nplastic = 0;
  for (long i = 0; i < nq; ++i) {
    // in-plane principal stresses a >= b, direction (cos 2theta, sin 2theta)
    const double p = 0.5 * (sx[i] + sy[i]), d = 0.5 * (sx[i] - sy[i]);
    const double r = std::sqrt(d * d + sxy[i] * sxy[i]);
    const double c2 = r > 0. ? d / r : 1., s2 = r > 0. ? sxy[i] / r : 0.;
    const double a = p + r, b = p - r, z = sz[i];
    // ordering with szz: 0 z smallest, 1 middle, 2 largest
    const int order = z > a ? 2 : (b > z ? 0 : 1);
    const Principal t = order == 2 ? Principal{z, a, b} : (order == 0 ? Principal{a, b, z} : Principal{a, z, b});
    const double f = (t.s1 - t.s3) + (t.s1 + t.s3) * sph[i] - 2. * c[i] * cph[i];
    if (!(f > 0.)) {
      fp[i] = 0.;
      continue;
    }
    fp[i] = f;
    ++nplastic;
    const Principal m = mc_return(t, f, c[i], sph[i], cph[i], sps[i], lam[i], G[i]);
    double an, bn;
    if (order == 2) { sz[i] = m.s1; an = m.s2; bn = m.s3; }
    else if (order == 0) { an = m.s1; bn = m.s2; sz[i] = m.s3; }
    else { an = m.s1; sz[i] = m.s2; bn = m.s3; }
    const double pn = 0.5 * (an + bn), rn = 0.5 * (an - bn);   // eigenvectors kept
    sx[i] = pn + rn * c2;
    sy[i] = pn - rn * c2;
    sxy[i] = rn * s2;
  }
  return nplastic;
}

}  // namespace

static void Load_Init() {
  Global.Add("ssrReturnMap", "(",
             new OneOperator3_<long, KN<double> *, KN<double> *, KN<double> *>(ssr_return_map));
}

LOADFUNC(Load_Init)
