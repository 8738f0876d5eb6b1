// SSRTangent.cpp -- assembly and LDL' solve of the symmetric Newton tangent of freefem/ssr.edp
// (associated flow), compiled.
//
//   ssrTangentInit(bxi, bxj, bxv, byi, byj, byv, mask, wq)   the pattern, from the quadrature operators
//       of ssr.edp: [bxi, bxj, bxv] = Bx, [byi, byj, byv] = By (Bx(i, q) = w_q d(phi_i)/dx at quadrature
//       point q, P2 dof i of one displacement component), mask = [mx, my] (1 free, 0 fixed dof), wq
//       the quadrature weights (nq values). Builds the
//       upper triangle of the 2 nw x 2 nw tangent and its CHOLMOD analysis (AMD, simplicial LDL'),
//       once per mesh. Returns the number of stored entries.
//   ssrTangentSolve(Cq, wq, R, dU)   K_t = sum_q w_q B_q' C_q B_q with C_q = the 3 x 3 consistent tangent
//       of ssrReturnMapTangent at point q (Cq[(3 m + n) nq + q] = d sigma_m / d eps_n, eps = (xx, yy,
//       gamma_xy)), fixed dofs with the diagonal 1e30 as FreeFEM's on(..., tgv) sets it; factorises
//       (LDL', the analysis reused) and solves K_t dU = R. Returns 0, or 1 when the factorisation met a
//       zero pivot.
//
// Why: the same tangent assembled by four FreeFEM varf calls and a block matrix, and factorised by
// UMFPACK, cost 37 + 17 ms of assembly and 170 ms of LU (with the analysis) per Newton iteration on
// the Park mesh (15.5k dofs); here the assembly is one pass over the quadrature points and the
// factorisation CHOLMOD's simplicial LDL' (no BLAS: the digits do not depend on the BLAS build),
// 2026-12-25, docs/stability.md "Newton, single load step". The matrix is symmetric by construction
// (B' C B with C symmetric: the caller uses it with associated flow only, where the consistent
// tangent is symmetric; the non-associated tangent goes through UMFPACKNR).
//
// Built by tools/setup.sh (ff-c++, -lcholmod; headers from libsuitesparse-dev) into
// build/freefem/SSRTangent.so (FF_LOADPATH, tools.env).
#include "ff++.hpp"
#include "AFunction_ext.hpp"   // OneOperator4_
#include <suitesparse/cholmod.h>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace {

const int kDof = 6;   // P2 dofs of a triangle, per displacement component

struct Tangent {
  long nw = 0, nq = 0, n = 0;
  std::vector<int> qdof;        // nq x 6: the P2 dofs of each quadrature point's triangle (-1: none)
  std::vector<double> gx, gy;   // nq x 6: w_q d(phi)/dx, w_q d(phi)/dy
  std::vector<int> slot;        // nq x 12 x 12: position of (row, column) in the upper triangle, -1 below it
  std::vector<int> diag;        // n: position of the diagonal entry
  std::vector<char> fixed;      // n
  cholmod_common cm;
  bool started = false;
  cholmod_sparse *K = nullptr;  // upper triangle, CSC (stype = 1)
  cholmod_factor *L = nullptr;
  cholmod_dense *B = nullptr;
  void release() {
    if (!started) return;
    if (B) cholmod_free_dense(&B, &cm);
    if (L) cholmod_free_factor(&L, &cm);
    if (K) cholmod_free_sparse(&K, &cm);
    cholmod_finish(&cm);
    started = false;
  }
  ~Tangent() { release(); }
};
Tangent tg;

// the quadrature points' dofs and weighted gradients from one operator's entries (rows, columns,
// values as FreeFEM's [I, J, C] = A lists them: it appends (n, m, 0) after the last one, so an entry
// outside nw x nq is skipped when its value is 0, an error otherwise)
void scatter(const KN<long> &I, const KN<long> &J, const KN<double> &V, bool isx) {
  if (I.N() != J.N() || I.N() != V.N()) ExecError("ssrTangentInit: rows, columns and values of an operator differ in length");
  for (long k = 0; k < I.N(); ++k) {
    const long i = I[k], q = J[k];
    if (i < 0 || i >= tg.nw || q < 0 || q >= tg.nq) {
      if (V[k] == 0.) continue;
      ExecError("ssrTangentInit: an operator entry is outside nw x nq");
    }
    int *d = &tg.qdof[kDof * q];
    int a = 0;
    while (a < kDof && d[a] >= 0 && d[a] != i) ++a;
    if (a == kDof) ExecError("ssrTangentInit: more than 6 dofs at a quadrature point (not P2 on triangles)");
    d[a] = int(i);
    (isx ? tg.gx : tg.gy)[kDof * q + a] = V[k];
  }
}

long tangent_init(KN<long> *const &bxi, KN<long> *const &bxj, KN<double> *const &bxv, KN<long> *const &byi,
                  KN<long> *const &byj, KN<double> *const &byv, KN<double> *const &mask, KN<double> *const &wq) {
  tg.release();
  tg.nw = mask->N() / 2;
  tg.n = 2 * tg.nw;
  tg.nq = wq->N();
  const long nq = tg.nq;
  tg.qdof.assign(kDof * nq, -1);
  tg.gx.assign(kDof * nq, 0.);
  tg.gy.assign(kDof * nq, 0.);
  scatter(*bxi, *bxj, *bxv, true);
  scatter(*byi, *byj, *byv, false);
  tg.fixed.assign(tg.n, 0);
  for (long r = 0; r < tg.n; ++r) tg.fixed[r] = ((*mask)[r] == 0.);
  // the pattern: every (row, column) pair of the 12 dofs of a quadrature point, upper triangle,
  // and the diagonal (a dof with no point still gets its diagonal)
  std::vector<std::pair<long, long>> pairs;   // (column, row)
  pairs.reserve(78 * nq + tg.n);
  auto glob = [&](long q, int e) -> long {   // local dof e = 6 c + a of point q -> global row
    const int d = tg.qdof[kDof * q + e % kDof];
    return d < 0 ? -1 : (e / kDof) * tg.nw + d;
  };
  for (long q = 0; q < nq; ++q)
    for (int e = 0; e < 2 * kDof; ++e)
      for (int f = 0; f < 2 * kDof; ++f) {
        const long r = glob(q, e), c = glob(q, f);
        if (r >= 0 && c >= 0 && r <= c) pairs.emplace_back(c, r);
      }
  for (long r = 0; r < tg.n; ++r) pairs.emplace_back(r, r);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  const long nnz = long(pairs.size());
  if (nnz > 2147483647L) ExecError("ssrTangentInit: more than 2^31 entries");
  cholmod_start(&tg.cm);
  tg.started = true;
  tg.cm.print = 0;
  tg.cm.supernodal = CHOLMOD_SIMPLICIAL;   // LDL', no BLAS
  tg.cm.final_ll = 0;
  tg.cm.nmethods = 1;
  tg.cm.method[0].ordering = CHOLMOD_AMD;
  tg.K = cholmod_allocate_sparse(tg.n, tg.n, nnz, 1, 1, 1, CHOLMOD_REAL, &tg.cm);
  if (!tg.K) ExecError("ssrTangentInit: CHOLMOD could not allocate the matrix");
  int *Kp = static_cast<int *>(tg.K->p), *Ki = static_cast<int *>(tg.K->i);
  std::fill(Kp, Kp + tg.n + 1, 0);
  for (long k = 0; k < nnz; ++k) {
    Ki[k] = int(pairs[k].second);
    ++Kp[pairs[k].first + 1];
  }
  for (long c = 0; c < tg.n; ++c) Kp[c + 1] += Kp[c];
  std::fill(static_cast<double *>(tg.K->x), static_cast<double *>(tg.K->x) + nnz, 0.);
  auto find = [&](long r, long c) -> int {
    const int *b = Ki + Kp[c], *e = Ki + Kp[c + 1];
    const int *f = std::lower_bound(b, e, int(r));
    if (f == e || *f != r) ExecError("ssrTangentInit: pattern lookup failed");
    return int(f - Ki);
  };
  tg.slot.assign(144 * nq, -1);
  for (long q = 0; q < nq; ++q)
    for (int e = 0; e < 2 * kDof; ++e)
      for (int f = 0; f < 2 * kDof; ++f) {
        const long r = glob(q, e), c = glob(q, f);
        if (r >= 0 && c >= 0 && r <= c) tg.slot[144 * q + 12 * e + f] = find(r, c);
      }
  tg.diag.assign(tg.n, 0);
  for (long r = 0; r < tg.n; ++r) tg.diag[r] = find(r, r);
  tg.L = cholmod_analyze(tg.K, &tg.cm);
  if (!tg.L || tg.cm.status < 0) ExecError("ssrTangentInit: CHOLMOD analysis failed");
  tg.B = cholmod_allocate_dense(tg.n, 1, tg.n, CHOLMOD_REAL, &tg.cm);
  return nnz;
}

long tangent_solve(KN<double> *const &Cq, KN<double> *const &wq, KN<double> *const &R, KN<double> *const &dU) {
  if (!tg.started) ExecError("ssrTangentSolve: call ssrTangentInit first");
  const long nq = tg.nq;
  if (Cq->N() != 9 * nq || wq->N() != nq || R->N() != tg.n || dU->N() != tg.n)
    ExecError("ssrTangentSolve: need Cq of 9 nq, wq of nq, R and dU of 2 nw values");
  double *Kx = static_cast<double *>(tg.K->x);
  std::fill(Kx, Kx + tg.K->nzmax, 0.);
  double bm[12][3], cb[12][3];
  for (long q = 0; q < nq; ++q) {
    double C[3][3];
    for (int m = 0; m < 3; ++m)
      for (int k = 0; k < 3; ++k) C[m][k] = (*Cq)[(3 * m + k) * nq + q];
    const double iw = 1. / (*wq)[q];
    for (int a = 0; a < kDof; ++a) {   // strain of a unit dof: u_x -> (gx, 0, gy), u_y -> (0, gy, gx)
      const double x = tg.gx[kDof * q + a], y = tg.gy[kDof * q + a];
      bm[a][0] = x; bm[a][1] = 0; bm[a][2] = y;
      bm[kDof + a][0] = 0; bm[kDof + a][1] = y; bm[kDof + a][2] = x;
    }
    for (int f = 0; f < 12; ++f)
      for (int m = 0; m < 3; ++m) cb[f][m] = (C[m][0] * bm[f][0] + C[m][1] * bm[f][1] + C[m][2] * bm[f][2]) * iw;
    const int *sl = &tg.slot[144 * q];
    for (int e = 0; e < 12; ++e)
      for (int f = 0; f < 12; ++f) {
        const int s = sl[12 * e + f];
        if (s >= 0) Kx[s] += bm[e][0] * cb[f][0] + bm[e][1] * cb[f][1] + bm[e][2] * cb[f][2];
      }
  }
  for (long r = 0; r < tg.n; ++r)
    if (tg.fixed[r]) Kx[tg.diag[r]] = 1e30;
  cholmod_factorize(tg.K, tg.L, &tg.cm);
  if (tg.cm.status != CHOLMOD_OK) return 1;
  double *bx = static_cast<double *>(tg.B->x);
  for (long r = 0; r < tg.n; ++r) bx[r] = (*R)[r];
  cholmod_dense *X = cholmod_solve(CHOLMOD_A, tg.L, tg.B, &tg.cm);
  if (!X || tg.cm.status < 0) {
    if (X) cholmod_free_dense(&X, &tg.cm);
    return 1;
  }
  const double *xx = static_cast<double *>(X->x);
  for (long r = 0; r < tg.n; ++r) (*dU)[r] = xx[r];
  cholmod_free_dense(&X, &tg.cm);
  return 0;
}

}  // namespace

static void Load_Init() {
  Global.Add("ssrTangentInit", "(",
             new OneOperator8_<long, KN<long> *, KN<long> *, KN<double> *, KN<long> *, KN<long> *, KN<double> *,
                               KN<double> *, KN<double> *>(tangent_init));
  Global.Add("ssrTangentSolve", "(",
             new OneOperator4_<long, KN<double> *, KN<double> *, KN<double> *, KN<double> *>(tangent_solve));
}

LOADFUNC(Load_Init)
