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
// Built by tools/setup.sh (ff-c++) into build/freefem/SSRMohrCoulomb.so (FF_LOADPATH, tools.env).
#include "ff++.hpp"
#include "AFunction_ext.hpp"

namespace {

struct Principal {
  double s1, s2, s3;
};

// d s'/d s = I - [ca cb] M^-1 [na nb]^T for a two-plane (edge) return, M = [[a, b], [b, a]]
// (a = na . ca = nb . cb, b = na . cb = nb . ca).
void edge_jacobian(const double na[3], const double nb[3], const double ca[3], const double cb[3],
                   double a, double b, double (*jac)[3]) {
  const double det = a * a - b * b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      // [ca cb] M^-1 = (ca a - cb b, cb a - ca b) / det
      const double ua = (ca[i] * a - cb[i] * b) / det, ub = (cb[i] * a - ca[i] * b) / det;
      jac[i][j] = (i == j ? 1. : 0.) - ua * na[j] - ub * nb[j];
    }
}

// Return of the ordered principal trial stresses t (s1 >= s2 >= s3) with yield value f > 0;
// lam, G elastic constants; c, sph, cph, sps strength at this SRF.
// jac (optional, 3x3): the derivative of the returned principal stresses with respect to the
// trial ones, d s'_i / d s_j, on the branch taken. Each branch is affine in the trial stresses
// (the yield functions are linear in s1, s2, s3 and the plastic flow directions are constant), so
// jac is exact: I - c n^T / a on the main plane (n = df/ds, c = D dg/ds, a = n . c), I - [c_a c_b]
// M^-1 [n_a n_b]^T on an edge (M_ij = n_i . c_j), and on the apex 0 (the apex stress is fixed).
Principal mc_return(const Principal &t, double f, double c, double sph, double cph, double sps,
                    double lam, double G, double (*jac)[3] = nullptr) {
  const double ls = 2. * lam * sps;              // lambda * d(tr g)/d sigma
  const double cx = ls + 2. * G * (1. + sps);    // D dg/dsigma on s1
  const double cy = ls;                          // ... on s2
  const double cz = ls - 2. * G * (1. - sps);    // ... on s3
  const double a = 4. * lam * sph * sps + 4. * G * (1. + sph * sps);   // df/dsigma . D dg/dsigma
  // main plane
  double dg = f / a;
  Principal m{t.s1 - dg * cx, t.s2 - dg * cy, t.s3 - dg * cz};
  const double n1 = 1. + sph, n3 = sph - 1.;   // df/ds on (s1, s3); 0 on s2
  if (m.s1 >= m.s2 && m.s2 >= m.s3) {
    if (jac) {
      const double cv[3] = {cx, cy, cz}, nv[3] = {n1, 0., n3};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) jac[i][j] = (i == j ? 1. : 0.) - cv[i] * nv[j] / a;
    }
    return m;
  }
  // edge: two planes a, b with gradients na, nb and flow directions ca, cb (set per edge below)
  double na[3], nb[3], ca[3], cb[3], bb = 0.;
  Principal e;
  double ga, gb;
  if (m.s2 > m.s1) {   // right edge s1 = s2: planes (s1, s3) and (s2, s3)
    const double b = 4. * lam * sph * sps + 2. * G * (1. - sph) * (1. - sps);
    const double fb = (t.s2 - t.s3) + (t.s2 + t.s3) * sph - 2. * c * cph;
    const double det = a * a - b * b;
    ga = (a * f - b * fb) / det;
    gb = (a * fb - b * f) / det;
    e = {t.s1 - ga * cx - gb * cy, t.s2 - ga * cy - gb * cx, t.s3 - (ga + gb) * cz};
    bb = b;
    na[0] = n1; na[1] = 0.; na[2] = n3; nb[0] = 0.; nb[1] = n1; nb[2] = n3;
    ca[0] = cx; ca[1] = cy; ca[2] = cz; cb[0] = cy; cb[1] = cx; cb[2] = cz;
    if (ga >= 0. && gb >= 0. && e.s2 - e.s3 >= 0.) {
      if (jac) edge_jacobian(na, nb, ca, cb, a, b, jac);
      return e;
    }
  } else {             // left edge s2 = s3: planes (s1, s3) and (s1, s2)
    const double b = 4. * lam * sph * sps + 2. * G * (1. + sph) * (1. + sps);
    const double fb = (t.s1 - t.s2) + (t.s1 + t.s2) * sph - 2. * c * cph;
    const double det = a * a - b * b;
    ga = (a * f - b * fb) / det;
    gb = (a * fb - b * f) / det;
    e = {t.s1 - (ga + gb) * cx, t.s2 - ga * cy - gb * cz, t.s3 - ga * cz - gb * cy};
    bb = b;
    na[0] = n1; na[1] = 0.; na[2] = n3; nb[0] = n1; nb[1] = n3; nb[2] = 0.;
    ca[0] = cx; ca[1] = cy; ca[2] = cz; cb[0] = cx; cb[1] = cz; cb[2] = cy;
    if (ga >= 0. && gb >= 0. && e.s1 - e.s2 >= 0.) {
      if (jac) edge_jacobian(na, nb, ca, cb, a, b, jac);
      return e;
    }
  }
  // apex: the hydrostatic stress p = c cot(phi)
  const double p = sph > 0. ? c * cph / sph : (e.s1 + e.s2 + e.s3) / 3.;
  if (jac) {
    if (sph > 0.) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) jac[i][j] = 0.;
    } else {   // the mean of the edge return (Tresca: not reached in practice)
      double je[3][3];
      edge_jacobian(na, nb, ca, cb, a, bb, je);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) jac[i][j] = (je[0][j] + je[1][j] + je[2][j]) / 3.;
    }
  }
  return {p, p, p};
}

// A point's trial state: in-plane principal stresses a >= b = p +- r with direction
// (c2, s2) = (cos 2theta, sin 2theta), ordered with szz into t (order: 0 szz smallest, 1 middle,
// 2 largest), and the yield value f of the strength (c, sph, cph).
struct Trial {
  double p, r, c2, s2;
  int order;
  Principal t;
  double f;
};

Trial trial_state(double sx, double sy, double sxy, double z, double c, double sph, double cph) {
  Trial q;
  q.p = 0.5 * (sx + sy);
  const double d = 0.5 * (sx - sy);
  q.r = std::sqrt(d * d + sxy * sxy);
  q.c2 = q.r > 0. ? d / q.r : 1.;
  q.s2 = q.r > 0. ? sxy / q.r : 0.;
  const double a = q.p + q.r, b = q.p - q.r;
  q.order = z > a ? 2 : (b > z ? 0 : 1);
  q.t = q.order == 2 ? Principal{z, a, b} : (q.order == 0 ? Principal{a, b, z} : Principal{a, z, b});
  q.f = (q.t.s1 - q.t.s3) + (q.t.s1 + q.t.s3) * sph - 2. * c * cph;
  return q;
}

// The returned principal stresses m back to (sx, sy, sxy, sz), eigenvectors kept; returns
// r' = (a' - b')/2, the returned in-plane radius.
double write_back(const Trial &q, const Principal &m, double &sx, double &sy, double &sxy, double &sz) {
  double an, bn;
  if (q.order == 2) { sz = m.s1; an = m.s2; bn = m.s3; }
  else if (q.order == 0) { an = m.s1; bn = m.s2; sz = m.s3; }
  else { an = m.s1; sz = m.s2; bn = m.s3; }
  const double pn = 0.5 * (an + bn), rn = 0.5 * (an - bn);
  sx = pn + rn * q.c2;
  sy = pn - rn * q.c2;
  sxy = rn * q.s2;
  return rn;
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
    const Trial q = trial_state(sx[i], sy[i], sxy[i], sz[i], c[i], sph[i], cph[i]);
    if (!(q.f > 0.)) {
      fp[i] = 0.;
      continue;
    }
    fp[i] = q.f;
    ++nplastic;
    const Principal m = mc_return(q.t, q.f, c[i], sph[i], cph[i], sps[i], lam[i], G[i]);
    write_back(q, m, sx[i], sy[i], sxy[i], sz[i]);
  }
  return nplastic;
}

// Consistent (algorithmic) tangent of the return mapping, plane strain: C = d sigma / d eps with
// sigma = (sxx, syy, sxy) and eps = (exx, eyy, gxy) (engineering shear), ezz = 0, for the trial
// stress sigma_tr = sigma_n + D (eps - eps_n). Derivation (chain rule through the spectral form):
//   in-plane trial principal values a, b = p +- r (p = (sx + sy)/2, r = |((sx - sy)/2, sxy)|),
//   direction (c2, s2) = ((sx - sy)/2, sxy) / r, and z = szz;
//   returned: sx = p' + r' c2, sy = p' - r' c2, sxy = r' s2, szz = z' (eigenvectors kept), with
//   (a', b', z') = J (a, b, z) + const on the branch taken (J: mc_return's jac, permuted to the
//   ordering of a, b, z); dc2/dT = (s2^2/2, -s2^2/2, -c2 s2, 0) / r and
//   ds2/dT = (-c2 s2/2, c2 s2/2, c2^2, 0) / r over T = (sx, sy, sxy, szz) trial, so the spin term
//   is r'/r times a bounded matrix;  C = dOut/dT (rows sx, sy, sxy) . dT/deps, where
//   dT/deps = [[l+2G, l, 0], [l, l+2G, 0], [0, 0, G], [l, l, 0]].
// Elastic points: C = D. Apex points (c' = 0 soil near the surface): C = 0 there, which can leave
// nodes without stiffness, so reg D is added (reg = 0: the exact tangent).
// cf (out, 9 nq): C row-major, block (3 i + j) holds C_ij for every point.
long ssr_return_map_tangent(KN<double> *const &S, KN<double> *const &P, KN<double> *const &fpos,
                            KN<double> *const &cf, const double &reg) {
  const long nq = fpos->N();
  if (S->N() != 4 * nq || P->N() != 6 * nq || cf->N() != 9 * nq)
    ExecError("ssrReturnMapTangent: need S of 4 nq, P of 6 nq, fpos of nq and C of 9 nq values");
  double *sx = &(*S)[0], *sy = sx + nq, *sxy = sy + nq, *sz = sxy + nq;
  const double *c = &(*P)[0], *sph = c + nq, *cph = sph + nq, *sps = cph + nq, *lam = sps + nq,
               *G = lam + nq;
  double *fp = &(*fpos)[0], *C = &(*cf)[0];
  long nplastic = 0;
  for (long i = 0; i < nq; ++i) {
    const double l = lam[i], g = G[i], l2g = l + 2. * g;
    const double D[4][3] = {{l2g, l, 0.}, {l, l2g, 0.}, {0., 0., g}, {l, l, 0.}};
    const Trial q = trial_state(sx[i], sy[i], sxy[i], sz[i], c[i], sph[i], cph[i]);
    const double p = q.p, r = q.r, c2 = q.c2, s2 = q.s2;
    const int order = q.order;
    if (!(q.f > 0.)) {
      fp[i] = 0.;
      for (int u = 0; u < 3; ++u)
        for (int v = 0; v < 3; ++v) C[(3 * u + v) * nq + i] = D[u][v];
      continue;
    }
    fp[i] = q.f;
    ++nplastic;
    double jp[3][3];
    const Principal m = mc_return(q.t, q.f, c[i], sph[i], cph[i], sps[i], l, g, jp);
    // idx[k]: which of (a, b, z) is the k-th ordered principal stress
    const int idx[3] = {order == 2 ? 2 : 0, order == 2 ? 0 : (order == 0 ? 1 : 2), order == 0 ? 2 : 1};
    double jabz[3][3];
    for (int u = 0; u < 3; ++u)
      for (int v = 0; v < 3; ++v) jabz[idx[u]][idx[v]] = jp[u][v];
    const double rn = write_back(q, m, sx[i], sy[i], sxy[i], sz[i]);
    // d(a, b, z)/dT, then d(a', b', z')/dT
    const double dabz[3][4] = {{0.5 * (1. + c2), 0.5 * (1. - c2), s2, 0.},
                               {0.5 * (1. - c2), 0.5 * (1. + c2), -s2, 0.},
                               {0., 0., 0., 1.}};
    double dn[3][4];
    for (int u = 0; u < 3; ++u)
      for (int v = 0; v < 4; ++v) dn[u][v] = jabz[u][0] * dabz[0][v] + jabz[u][1] * dabz[1][v] + jabz[u][2] * dabz[2][v];
    const double rho = r > 1e-14 * (std::fabs(p) + c[i] + 1.) ? rn / r : 1.;   // spin factor r'/r
    const double dc2[4] = {0.5 * s2 * s2, -0.5 * s2 * s2, -c2 * s2, 0.};     // times 1/r
    const double ds2[4] = {-0.5 * c2 * s2, 0.5 * c2 * s2, c2 * c2, 0.};
    double J[3][4];
    for (int v = 0; v < 4; ++v) {
      const double dp = 0.5 * (dn[0][v] + dn[1][v]), dr = 0.5 * (dn[0][v] - dn[1][v]);
      J[0][v] = dp + c2 * dr + rho * dc2[v];
      J[1][v] = dp - c2 * dr - rho * dc2[v];
      J[2][v] = s2 * dr + rho * ds2[v];
    }
    const bool apex = jp[0][0] == 0. && jp[1][1] == 0. && jp[2][2] == 0. && jp[0][1] == 0.;
    for (int u = 0; u < 3; ++u)
      for (int v = 0; v < 3; ++v)
        C[(3 * u + v) * nq + i] = J[u][0] * D[0][v] + J[u][1] * D[1][v] + J[u][2] * D[2][v] + J[u][3] * D[3][v]
                                  + (apex || reg < 0. ? std::fabs(reg) * D[u][v] : 0.);
  }
  return nplastic;
}

}  // namespace

static void Load_Init() {
  Global.Add("ssrReturnMap", "(",
             new OneOperator3_<long, KN<double> *, KN<double> *, KN<double> *>(ssr_return_map));
  Global.Add("ssrReturnMapTangent", "(",
             new OneOperator5_<long, KN<double> *, KN<double> *, KN<double> *, KN<double> *, double>(
                 ssr_return_map_tangent));
}

LOADFUNC(Load_Init)
