// RichardsP1.cpp -- the linear system of freefem/richards.edp's Picard iteration, assembled and
// solved in compiled code with one symbolic factorisation for the whole run.
//
// Why: on the Park mesh (2003 P1 unknowns, 3728 triangles) each Picard iteration assembled the
// stiffness of every material with a FreeFEM varf (2.3 ms) and factorised a new matrix with
// UMFPACK (6.7 ms: symbolic analysis, numeric factorisation and two refinement steps every time),
// 90 % of the 24 s run. The pattern of the matrix never changes, so the fill-reducing ordering and
// the symbolic factorisation are done once (CHOLMOD, AMD), and each iteration only refills the
// values and runs the numeric Cholesky factorisation of the symmetric positive definite matrix.
//
// The system (docs/infiltration.md): A(K) psi + diag(c) psi = b, with the P1 stiffness
//   A_ij = sum_e Kbar_e area_e grad phi_i . grad phi_j,  Kbar_e = mean of K_r(e) at e's vertices
// (the centroid rule of the P1 interpolant, the same as int2d(qft = qf1pT) in richards.edp), the
// diagonal of the iteration matrix replaced by the caller (capacity / dt, Dirichlet by tgv).
//
// FreeFEM API (all arrays real[int]):
//   richP1Init(xy, tri)         xy = [x_0..x_{nv-1}, y_0..y_{nv-1}], tri = [v0, v1, v2, region] per
//                               triangle (vertex numbers 0-based, region 0..nReg-1); returns nnz
//   richP1Assemble(KR)          KR = [K of region 0 at all nodes, K of region 1 ..]; fills A
//   richP1MatVec(v, out)        out = A v (out sized by the caller)
//   richP1Diag(out)             out = diag(A)
//   richP1Solve(dg, rhs, x)     x = M^-1 rhs, M = A with its diagonal replaced by dg; returns 0, or
//                               1 when M is not numerically positive definite (the caller falls
//                               back to a general LU solve), 2 on a CHOLMOD error
// Built by tools/setup.sh (ff-c++, -lcholmod) into build/freefem/RichardsP1.so (FF_LOADPATH).
#include "ff++.hpp"

#include <suitesparse/cholmod.h>

#include <algorithm>
#include <vector>

namespace {

struct System {
  long n = 0, nt = 0, nreg = 0;
  std::vector<int> rowptr, col;        // full symmetric pattern, CSR, columns sorted
  std::vector<double> val;             // A's values on the pattern
  std::vector<int> diagpos;            // position of (i, i) in val
  std::vector<int> tri;                // 3 vertices per triangle
  std::vector<int> reg;                // region per triangle
  std::vector<double> kloc;            // 9 local stiffness coefficients per triangle (K = 1)
  std::vector<int> kpos;               // 9 positions in val per triangle
  std::vector<int> upos;               // for each upper-triangle CSC entry, its position in val
  cholmod_common cm;
  cholmod_sparse *M = nullptr;         // upper triangle, CSC (stype = 1)
  cholmod_factor *L = nullptr;
  cholmod_dense *B = nullptr;
  bool started = false;

  void release() {
    if (!started) return;
    if (B) cholmod_free_dense(&B, &cm);
    if (L) cholmod_free_factor(&L, &cm);
    if (M) cholmod_free_sparse(&M, &cm);
    cholmod_finish(&cm);
    started = false;
  }
  ~System() { release(); }
};

System sys;

long rich_init(KN<double> *const &xy, KN<double> *const &triArr) {
  sys.release();
  const long nv = xy->N() / 2, nt = triArr->N() / 4;
  if (nv < 1 || xy->N() != 2 * nv || triArr->N() != 4 * nt || nt < 1)
    ExecError("richP1Init: need xy of 2 nv and tri of 4 nt values");
  sys.n = nv;
  sys.nt = nt;
  sys.tri.assign(3 * nt, 0);
  sys.reg.assign(nt, 0);
  long nreg = 0;
  for (long e = 0; e < nt; ++e) {
    for (int a = 0; a < 3; ++a) {
      const long v = lround((*triArr)[4 * e + a]);
      if (v < 0 || v >= nv) ExecError("richP1Init: vertex number out of range");
      sys.tri[3 * e + a] = int(v);
    }
    sys.reg[e] = int(lround((*triArr)[4 * e + 3]));
    if (sys.reg[e] < 0) ExecError("richP1Init: negative region index");
    nreg = std::max(nreg, long(sys.reg[e]) + 1);
  }
  sys.nreg = nreg;
  // pattern: the vertex graph of the triangles plus the diagonal
  std::vector<std::vector<int>> adj(nv);
  for (long i = 0; i < nv; ++i) adj[i].push_back(int(i));
  for (long e = 0; e < nt; ++e)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) adj[sys.tri[3 * e + a]].push_back(sys.tri[3 * e + b]);
  sys.rowptr.assign(nv + 1, 0);
  sys.col.clear();
  for (long i = 0; i < nv; ++i) {
    std::sort(adj[i].begin(), adj[i].end());
    adj[i].erase(std::unique(adj[i].begin(), adj[i].end()), adj[i].end());
    sys.col.insert(sys.col.end(), adj[i].begin(), adj[i].end());
    sys.rowptr[i + 1] = int(sys.col.size());
  }
  const long nnz = long(sys.col.size());
  sys.val.assign(nnz, 0.);
  auto pos = [&](int i, int j) {
    const int *b = &sys.col[sys.rowptr[i]], *e = &sys.col[sys.rowptr[i + 1]];
    return int(std::lower_bound(b, e, j) - &sys.col[0]);
  };
  sys.diagpos.assign(nv, 0);
  for (long i = 0; i < nv; ++i) sys.diagpos[i] = pos(int(i), int(i));
  // local P1 stiffness: (b_a b_b + c_a c_b) / (4 area), b_a = y_{a+1} - y_{a+2}, c_a = x_{a+2} - x_{a+1}
  sys.kloc.assign(9 * nt, 0.);
  sys.kpos.assign(9 * nt, 0);
  const double *x = &(*xy)[0], *y = x + nv;
  for (long e = 0; e < nt; ++e) {
    const int *v = &sys.tri[3 * e];
    double bb[3], cc[3];
    for (int a = 0; a < 3; ++a) {
      const int p = v[(a + 1) % 3], q = v[(a + 2) % 3];
      bb[a] = y[p] - y[q];
      cc[a] = x[q] - x[p];
    }
    const double area2 = (x[v[1]] - x[v[0]]) * (y[v[2]] - y[v[0]]) - (x[v[2]] - x[v[0]]) * (y[v[1]] - y[v[0]]);
    const double area = 0.5 * std::fabs(area2);
    if (!(area > 0.)) ExecError("richP1Init: degenerate triangle");
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        sys.kloc[9 * e + 3 * a + b] = (bb[a] * bb[b] + cc[a] * cc[b]) / (4. * area);
        sys.kpos[9 * e + 3 * a + b] = pos(v[a], v[b]);
      }
  }
  // CHOLMOD: upper triangle in CSC = lower triangle of the CSR rows (symmetric pattern)
  cholmod_start(&sys.cm);
  sys.started = true;
  sys.cm.print = 0;
  long nup = 0;
  for (long i = 0; i < nv; ++i)
    for (int k = sys.rowptr[i]; k < sys.rowptr[i + 1]; ++k)
      if (sys.col[k] <= i) ++nup;
  sys.M = cholmod_allocate_sparse(nv, nv, nup, 1, 1, 1, CHOLMOD_REAL, &sys.cm);
  if (!sys.M) ExecError("richP1Init: CHOLMOD could not allocate the matrix");
  int *Mp = static_cast<int *>(sys.M->p), *Mi = static_cast<int *>(sys.M->i);
  sys.upos.assign(nup, 0);
  long k2 = 0;
  for (long j = 0; j < nv; ++j) {   // column j of the upper triangle = row j's entries with col <= j
    Mp[j] = int(k2);
    for (int k = sys.rowptr[j]; k < sys.rowptr[j + 1]; ++k)
      if (sys.col[k] <= j) {
        Mi[k2] = sys.col[k];
        sys.upos[k2] = k;
        ++k2;
      }
  }
  Mp[nv] = int(k2);
  std::fill(static_cast<double *>(sys.M->x), static_cast<double *>(sys.M->x) + nup, 0.);
  sys.L = cholmod_analyze(sys.M, &sys.cm);
  if (!sys.L || sys.cm.status < 0) ExecError("richP1Init: CHOLMOD analysis failed");
  sys.B = cholmod_allocate_dense(nv, 1, nv, CHOLMOD_REAL, &sys.cm);
  return nnz;
}

long rich_assemble(KN<double> *const &KR) {
  if (!sys.started) ExecError("richP1Assemble: call richP1Init first");
  if (KR->N() < sys.nreg * sys.n) ExecError("richP1Assemble: KR must hold nReg x nv values");
  std::fill(sys.val.begin(), sys.val.end(), 0.);
  const double *k = &(*KR)[0];
  for (long e = 0; e < sys.nt; ++e) {
    const int *v = &sys.tri[3 * e];
    const double *kr = k + long(sys.reg[e]) * sys.n;
    const double kbar = (kr[v[0]] + kr[v[1]] + kr[v[2]]) / 3.;
    const double *s = &sys.kloc[9 * e];
    const int *p = &sys.kpos[9 * e];
    for (int a = 0; a < 9; ++a) sys.val[p[a]] += kbar * s[a];
  }
  return 0;
}

long rich_matvec(KN<double> *const &v, KN<double> *const &out) {
  if (!sys.started) ExecError("richP1MatVec: call richP1Init first");
  if (v->N() != sys.n || out->N() != sys.n) ExecError("richP1MatVec: arrays must have nv values");
  const double *vv = &(*v)[0];
  double *o = &(*out)[0];
  for (long i = 0; i < sys.n; ++i) {
    double s = 0.;
    for (int k = sys.rowptr[i]; k < sys.rowptr[i + 1]; ++k) s += sys.val[k] * vv[sys.col[k]];
    o[i] = s;
  }
  return 0;
}

long rich_diag(KN<double> *const &out) {
  if (!sys.started) ExecError("richP1Diag: call richP1Init first");
  if (out->N() != sys.n) ExecError("richP1Diag: the array must have nv values");
  for (long i = 0; i < sys.n; ++i) (*out)[i] = sys.val[sys.diagpos[i]];
  return 0;
}

long rich_solve(KN<double> *const &dg, KN<double> *const &rhs, KN<double> *const &x) {
  if (!sys.started) ExecError("richP1Solve: call richP1Init first");
  if (dg->N() != sys.n || rhs->N() != sys.n || x->N() != sys.n)
    ExecError("richP1Solve: arrays must have nv values");
  int *Mp = static_cast<int *>(sys.M->p), *Mi = static_cast<int *>(sys.M->i);
  double *Mx = static_cast<double *>(sys.M->x);
  for (long j = 0; j < sys.n; ++j)
    for (int k = Mp[j]; k < Mp[j + 1]; ++k) Mx[k] = (Mi[k] == j) ? (*dg)[j] : sys.val[sys.upos[k]];
  cholmod_factorize(sys.M, sys.L, &sys.cm);
  if (sys.cm.status == CHOLMOD_NOT_POSDEF) return 1;
  if (sys.cm.status < 0) return 2;
  double *bx = static_cast<double *>(sys.B->x);
  for (long i = 0; i < sys.n; ++i) bx[i] = (*rhs)[i];
  cholmod_dense *X = cholmod_solve(CHOLMOD_A, sys.L, sys.B, &sys.cm);
  if (!X || sys.cm.status < 0) {
    if (X) cholmod_free_dense(&X, &sys.cm);
    return 2;
  }
  const double *xx = static_cast<double *>(X->x);
  for (long i = 0; i < sys.n; ++i) (*x)[i] = xx[i];
  cholmod_free_dense(&X, &sys.cm);
  return 0;
}

}  // namespace

static void Load_Init() {
  Global.Add("richP1Init", "(", new OneOperator2_<long, KN<double> *, KN<double> *>(rich_init));
  Global.Add("richP1Assemble", "(", new OneOperator1_<long, KN<double> *>(rich_assemble));
  Global.Add("richP1MatVec", "(", new OneOperator2_<long, KN<double> *, KN<double> *>(rich_matvec));
  Global.Add("richP1Diag", "(", new OneOperator1_<long, KN<double> *>(rich_diag));
  Global.Add("richP1Solve", "(",
             new OneOperator3_<long, KN<double> *, KN<double> *, KN<double> *>(rich_solve));
}

LOADFUNC(Load_Init)
