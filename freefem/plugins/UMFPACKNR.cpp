// UMFPACKNR.cpp -- a FreeFEM sparse solver "UMFPACKNR": UMFPACK LU without iterative refinement.
//
// Why: FreeFEM's built-in UMFPACK solver keeps UMFPACK's default of up to two iterative-refinement
// steps per solve (Control[UMFPACK_IRSTEP] = 2) and offers no parameter to change it. The SSR
// (freefem/ssr.edp) does one solve with the same factorised elastic stiffness per plastic
// iteration, thousands per F_S; on the Park mesh (15.5k P2 dofs) a refined solve costs 17.6 ms and
// an unrefined one 3.0 ms, with relative residuals 2e-13 and 5e-13
// (benchmarks/ssr_linear_solver.py). Refinement buys nothing on a symmetric positive definite
// stiffness that UMFPACK factorises with its symmetric strategy, so this solver skips it.
//
// Use: load "UMFPACKNR"   then   set(K, solver = "UMFPACKNR");   x = K^-1*b;
// Built by tools/setup.sh (ff-c++) into build/freefem/UMFPACKNR.so (FF_LOADPATH, tools.env).
// Written against FreeFEM 4.11's VirtualSolver interface (VirtualSolver.hpp) and UMFPACK 5.7's C
// API; the UMFPACK prototypes are declared here because Debian ships its headers only in
// libsuitesparse-dev.
#include "ff++.hpp"

extern "C" {
void umfpack_di_defaults(double Control[]);
int umfpack_di_symbolic(int n_row, int n_col, const int Ap[], const int Ai[], const double Ax[],
                        void **Symbolic, const double Control[], double Info[]);
int umfpack_di_numeric(const int Ap[], const int Ai[], const double Ax[], void *Symbolic,
                       void **Numeric, const double Control[], double Info[]);
int umfpack_di_solve(int sys, const int Ap[], const int Ai[], const double Ax[], double X[],
                     const double B[], void *Numeric, const double Control[], double Info[]);
void umfpack_di_free_symbolic(void **Symbolic);
void umfpack_di_free_numeric(void **Numeric);
}

namespace {

// UMFPACK 5.7 constants (umfpack.h)
const int kControlSize = 20, kInfoSize = 90, kIrStep = 7, kSysA = 0, kSysAt = 1;

class SolverUmfpackNoRefine : public VirtualSolver<int, double> {
 public:
  // solver type flags as FreeFEM reads them: 1 unsymmetric, 8 not necessarily positive, 16 sequential
  static const int orTypeSol = 1 | 8 | 16;
  typedef HashMatrix<int, double> HMat;

  SolverUmfpackNoRefine(HMat &A, const Data_Sparse_Solver &ds, Stack)
      : A_(&A), verbose_(ds.verb) {
    umfpack_di_defaults(control_);
    control_[kIrStep] = 0;
  }
  ~SolverUmfpackNoRefine() {
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
  }

  void UpdateState() {
    if (A_->GetReDoNumerics()) ++numeric_code_;
    if (A_->GetReDoSymbolic()) ++symbolic_code_;
    ChangeCodeState(A_->n, symbolic_code_, numeric_code_);
  }
  void fac_symbolic() {
    A_->CSC(Ap_, Ai_, Ax_);   // column pointers, row indices, values (owned by the HashMatrix)
    if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
    check(umfpack_di_symbolic(A_->n, A_->m, Ap_, Ai_, Ax_, &symbolic_, control_, info_), "symbolic");
  }
  void fac_numeric() {
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    check(umfpack_di_numeric(Ap_, Ai_, Ax_, symbolic_, &numeric_, control_, info_), "numeric");
  }
  void dosolver(double *x, double *b, int N, int trans) {
    const int sys = trans ? kSysAt : kSysA;
    for (int k = 0; k < std::max(N, 1); ++k)
      check(umfpack_di_solve(sys, Ap_, Ai_, Ax_, x + k * A_->n, b + k * A_->n, numeric_, control_,
                             info_), "solve");
  }

 private:
  void check(int status, const char *step) const {
    if (status != 0) {   // 0 = UMFPACK_OK; warnings (> 0: singular matrix) are errors here too
      cerr << "UMFPACKNR: umfpack_di_" << step << " returned status " << status << endl;
      ExecError("UMFPACKNR: UMFPACK failed");
    }
  }
  HMat *A_;
  long verbose_;
  void *symbolic_ = nullptr, *numeric_ = nullptr;
  int *Ap_ = nullptr, *Ai_ = nullptr;
  double *Ax_ = nullptr;
  int symbolic_code_ = 0, numeric_code_ = 0;
  double control_[kControlSize];
  double info_[kInfoSize];
};

}  // namespace

static void Load_Init() { addsolver<SolverUmfpackNoRefine>("UMFPACKNR", 10); }

LOADFUNC(Load_Init)
