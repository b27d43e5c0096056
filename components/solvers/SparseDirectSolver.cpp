#include "components/solvers/SparseDirectSolver.h"

#include "components/solvers/HugePageMemory.h"
#include "components/solvers/SignalDispositions.h"

#include <cholmod.h>
#include <klu.h>

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cstring>
#include <vector>

namespace sutura {

namespace {
// Remembers a sparsity pattern to tell when the symbolic analysis must be redone.
struct Pattern {
  std::vector<int> outer, inner;
  bool same(const SparseMatrix& A) const {
    return int(outer.size()) == A.cols() + 1 && int(inner.size()) == A.nonZeros() &&
           std::equal(outer.begin(), outer.end(), A.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), A.innerIndexPtr());
  }
  void set(const SparseMatrix& A) {
    outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.cols() + 1);
    inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  }
};
}  // namespace

struct SparseDirectSolver::Cholmod {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  Pattern pattern;
  Cholmod() {
    useHugePagesInSuiteSparse();  // the factor's pages: fewer page faults (HugePageMemory.h)
    cholmod_start(&c);
    c.print = 0;                       // failures are reported by us, not printed by CHOLMOD
    c.quick_return_if_not_posdef = 1;  // indefinite: stop early, we fall back to KLU
    // Orderings: AMD and METIS nested dissection, the one with less fill kept. CHOLMOD's
    // default tries METIS only when AMD's flops/nnz(L) >= 500; a 10k-tetrahedron box gave
    // 496, and METIS then needs 30% fewer flops (0.59e9 against 0.85e9).
    c.nmethods = 2;
    c.method[0].ordering = CHOLMOD_AMD;
    c.method[1].ordering = CHOLMOD_METIS;
  }
  ~Cholmod() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
  // A view of an Eigen matrix; stype = 1: CHOLMOD reads the upper triangle only.
  static cholmod_sparse view(const SparseMatrix& A) {
    cholmod_sparse s;
    std::memset(&s, 0, sizeof s);
    s.nrow = A.rows();
    s.ncol = A.cols();
    s.nzmax = A.nonZeros();
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = 1;
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
};

// A simplicial LDL' factor (CHOLMOD's choice for small or very sparse matrices) succeeds
// on indefinite matrices too, without pivoting: demand D > 0, as a Cholesky factor would.
static bool positiveDiagonal(const cholmod_factor& L) {
  if (L.is_super || L.is_ll) return true;  // LL' factorisations fail on their own when not SPD
  const int* p = static_cast<const int*>(L.p);
  const double* x = static_cast<const double*>(L.x);
  for (std::size_t j = 0; j < L.n; ++j)
    if (!(x[p[j]] > 0)) return false;
  return true;
}

struct SparseDirectSolver::Klu {
  klu_common c;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  Pattern pattern;
  Klu() { klu_defaults(&c); }
  ~Klu() {
    if (numeric) klu_free_numeric(&numeric, &c);
    if (symbolic) klu_free_symbolic(&symbolic, &c);
  }
  bool factorize(const SparseMatrix& A, int& analyses, std::string& error) {
    int* Ap = const_cast<int*>(A.outerIndexPtr());
    int* Ai = const_cast<int*>(A.innerIndexPtr());
    double* Ax = const_cast<double*>(A.valuePtr());
    if (!symbolic || !pattern.same(A)) {
      if (numeric) klu_free_numeric(&numeric, &c);
      if (symbolic) klu_free_symbolic(&symbolic, &c);
      symbolic = klu_analyze(int(A.cols()), Ap, Ai, &c);
      ++analyses;
      if (!symbolic) {
        error = "KLU symbolic analysis failed (status " + std::to_string(c.status) + ")";
        return false;
      }
      pattern.set(A);
    }
    if (numeric) {
      // Same pivot order as before; redo the factorisation with pivoting when it degrades.
      if (klu_refactor(Ap, Ai, Ax, symbolic, numeric, &c) && klu_rcond(symbolic, numeric, &c) &&
          c.rcond > 1e-12)
        return true;
      klu_free_numeric(&numeric, &c);
    }
    numeric = klu_factor(Ap, Ai, Ax, symbolic, &c);
    if (!numeric || c.status == KLU_SINGULAR) {
      if (numeric) klu_free_numeric(&numeric, &c);
      error = "KLU: matrix is singular";
      return false;
    }
    return true;
  }
  bool solve(Vector& x) {
    return numeric && klu_solve(symbolic, numeric, int(x.size()), 1, x.data(), &c) && x.allFinite();
  }
};

struct SparseDirectSolver::Ldlt {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt;  // reads the lower triangle
  Pattern pattern;
  bool analysed = false;
};

SparseDirectSolver::SparseDirectSolver(LinearSolverKind kind) : kind_(kind) {}
SparseDirectSolver::~SparseDirectSolver() = default;

bool SparseDirectSolver::factorize(const SparseMatrix& A) {
  lastError_.clear();
  usedFallback_ = false;
  notPositiveDefinite_ = false;
  if (A.rows() != A.cols() || !A.isCompressed()) {
    lastError_ = "matrix must be square and compressed";
    return false;
  }
  if (kind_ == LinearSolverKind::Cholmod) {
    if (!cholmod_) cholmod_ = std::make_unique<Cholmod>();
    Cholmod& ch = *cholmod_;
    cholmod_sparse s = Cholmod::view(A);
    if (!ch.L || !ch.pattern.same(A)) {
      if (ch.L) cholmod_free_factor(&ch.L, &ch.c);
      {
        const SignalDispositions keep;  // METIS swaps SIGTERM's and SIGABRT's handlers
        ch.L = cholmod_analyze(&s, &ch.c);
      }
      ++analyses_;
      if (!ch.L) {
        lastError_ = "CHOLMOD analysis failed (status " + std::to_string(ch.c.status) + ")";
        return false;
      }
      ch.pattern.set(A);
    }
    cholmod_factorize(&s, ch.L, &ch.c);
    if (ch.c.status == CHOLMOD_OK && ch.L->minor == ch.L->n && positiveDiagonal(*ch.L)) return true;
    if (!fallback_) return failNotPositiveDefinite();
    // Not positive definite (or numerically so): LU with partial pivoting of the same matrix.
    usedFallback_ = true;
    ++fallbackCount_;
  }
  if (kind_ == LinearSolverKind::Ldlt) {
    if (!ldlt_) ldlt_ = std::make_unique<Ldlt>();
    Ldlt& l = *ldlt_;
    if (!l.analysed || !l.pattern.same(A)) {
      l.ldlt.analyzePattern(A);
      ++analyses_;
      l.pattern.set(A);
      l.analysed = true;
    }
    l.ldlt.factorize(A);
    // LDLT without pivoting: a zero pivot fails; an indefinite D is fine, but we want the
    // same behaviour as CHOLMOD for non-positive-definite Hessians, so check D > 0.
    if (l.ldlt.info() == Eigen::Success && (l.ldlt.vectorD().array() > 0).all()) return true;
    if (!fallback_) return failNotPositiveDefinite();
    usedFallback_ = true;
    ++fallbackCount_;
  }
  if (!klu_) klu_ = std::make_unique<Klu>();
  return klu_->factorize(A, analyses_, lastError_);
}

long SparseDirectSolver::factorNonzeros() const {
  if (usedFallback_ || kind_ == LinearSolverKind::Klu) {
    if (!klu_ || !klu_->numeric) return 0;
    return long(klu_->numeric->lnz) + long(klu_->numeric->unz);
  }
  if (kind_ == LinearSolverKind::Cholmod) return cholmod_ && cholmod_->L ? long(cholmod_->c.lnz) : 0;
  if (kind_ == LinearSolverKind::Ldlt)
    return ldlt_ && ldlt_->analysed ? long(ldlt_->ldlt.matrixL().nestedExpression().nonZeros()) : 0;
  return 0;
}

bool SparseDirectSolver::failNotPositiveDefinite() {
  lastError_ = std::string(toString(kind_)) + ": matrix not positive definite";
  notPositiveDefinite_ = true;
  return false;
}

bool SparseDirectSolver::solve(const Vector& b, Vector& x) {
  if (kind_ == LinearSolverKind::Cholmod && !usedFallback_) {
    Cholmod& ch = *cholmod_;
    cholmod_dense B;
    std::memset(&B, 0, sizeof B);
    B.nrow = b.size();
    B.ncol = 1;
    B.nzmax = b.size();
    B.d = b.size();
    B.x = const_cast<double*>(b.data());
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, ch.L, &B, &ch.c);
    if (!X) return false;
    x = Eigen::Map<const Vector>(static_cast<const double*>(X->x), b.size());
    cholmod_free_dense(&X, &ch.c);
    return x.allFinite();
  }
  if (kind_ == LinearSolverKind::Ldlt && !usedFallback_) {
    x = ldlt_->ldlt.solve(b);
    return x.allFinite();
  }
  x = b;
  return klu_ && klu_->solve(x);
}

}  // namespace sutura
