#pragma once
// Sparse direct factorisation of a symmetric matrix (both triangles stored, pattern fixed
// between calls): CHOLMOD Cholesky, KLU LU, or Eigen's SimplicialLDLT (no SuiteSparse
// supernodes; the portable reference). The symbolic analysis is done once per sparsity
// pattern and redone only when the pattern changes.
#include <memory>
#include <string>

#include "framework/base/EnumWords.h"
#include "framework/base/Types.h"

namespace sutura {

// The linear solver of the Newton systems (NewtonStepSolver): the three direct ones of
// SparseDirectSolver, conjugate gradients preconditioned by algebraic multigrid
// (AmgPreconditioner), or auto: cholmod below kAutoAmgUnknowns unknowns, amg from there on.
enum class LinearSolverKind { Cholmod, Klu, Ldlt, Amg, Auto };
SUTURA_ENUM_WORDS(LinearSolverKind, {LinearSolverKind::Cholmod, "cholmod"}, {LinearSolverKind::Klu, "klu"},
                  {LinearSolverKind::Ldlt, "ldlt"}, {LinearSolverKind::Amg, "amg"},
                  {LinearSolverKind::Auto, "auto"})
// auto: AMG-preconditioned CG from this many unknowns (reduced system size) on, CHOLMOD
// below. At 10k unknowns the two are at par, from 20k AMG is faster on every mesh measured
// (breast and cap, generated and Gmsh: 1.2x at 20k, 1.7x to 2x at 45k to 48k) with a tenth of
// the memory (docs/studies/speed.md, "Where AMG starts to pay", "A million tetrahedra").
constexpr long kAutoAmgUnknowns = 20000;
inline bool isDirect(LinearSolverKind k) {
  return k == LinearSolverKind::Cholmod || k == LinearSolverKind::Klu || k == LinearSolverKind::Ldlt;
}
// What `auto` means for a nonlinear solver: AMG-CG needs positive definite systems, so only a
// solver that shifts indefinite Hessians (KinsolSolver strategy energy) may take it; for
// the others `auto` is cholmod. Any other kind is kept.
inline LinearSolverKind autoForStrategy(LinearSolverKind k, bool shiftsIndefinite) {
  return k == LinearSolverKind::Auto && !shiftsIndefinite ? LinearSolverKind::Cholmod : k;
}

// What `auto` (or any kind) resolves to for a system of n unknowns.
inline LinearSolverKind resolveLinearSolver(LinearSolverKind k, long n) {
  if (k != LinearSolverKind::Auto) return k;
  return n >= kAutoAmgUnknowns ? LinearSolverKind::Amg : LinearSolverKind::Cholmod;
}

class SparseDirectSolver {
 public:
  // kind: cholmod, klu or ldlt (not amg or auto).
  explicit SparseDirectSolver(LinearSolverKind kind);
  ~SparseDirectSolver();
  SparseDirectSolver(const SparseDirectSolver&) = delete;
  SparseDirectSolver& operator=(const SparseDirectSolver&) = delete;

  // Factorises A (compressed, square). With CHOLMOD (or LDLT), a matrix that is not positive
  // definite (or that LDLT without pivoting cannot factorise) is factorised by KLU instead
  // (usedFallback() then says so). Returns false when A
  // cannot be factorised (singular); lastError() says why.
  bool factorize(const SparseMatrix& A);
  // Solves A x = b with the last factorisation. Returns false when the solve fails.
  bool solve(const Vector& b, Vector& x);

  // false: factorize() returns false for a matrix that is not positive definite (then
  // notPositiveDefinite() is true) instead of handing it to KLU. KLU itself cannot tell.
  void setFallback(bool allowed) { fallback_ = allowed; }
  bool notPositiveDefinite() const { return notPositiveDefinite_; }

  LinearSolverKind kind() const { return kind_; }
  bool usedFallback() const { return usedFallback_; }   // last factorisation
  int fallbackCount() const { return fallbackCount_; }  // since construction
  int symbolicAnalyses() const { return analyses_; }    // pattern analyses done
  // Nonzeros of the last factor (L for Cholesky and LDL', L + U for KLU); 0 before any.
  long factorNonzeros() const;
  const std::string& lastError() const { return lastError_; }

 private:
  struct Cholmod;
  struct Klu;
  struct Ldlt;
  LinearSolverKind kind_;
  std::unique_ptr<Cholmod> cholmod_;
  std::unique_ptr<Klu> klu_;
  std::unique_ptr<Ldlt> ldlt_;
  bool failNotPositiveDefinite();  // records the failure, returns false
  bool usedFallback_ = false;
  bool fallback_ = true;
  bool notPositiveDefinite_ = false;
  int fallbackCount_ = 0;
  int analyses_ = 0;
  std::string lastError_;
};

inline const char* toString(LinearSolverKind k) { return enumWord(k); }

}  // namespace sutura
