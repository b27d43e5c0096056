#pragma once
// Sparse direct factorisation of a symmetric matrix (both triangles stored, pattern fixed
// between calls): CHOLMOD Cholesky, or KLU LU. The symbolic analysis is done once per
// sparsity pattern and redone only when the pattern changes.
#include <memory>
#include <string>

#include "framework/mechanics/Types.h"

namespace sutura {

enum class LinearSolverKind { Cholmod, Klu };

class SparseDirectSolver {
 public:
  explicit SparseDirectSolver(LinearSolverKind kind);
  ~SparseDirectSolver();
  SparseDirectSolver(const SparseDirectSolver&) = delete;
  SparseDirectSolver& operator=(const SparseDirectSolver&) = delete;

  // Factorises A (compressed, square). With CHOLMOD, a matrix that is not positive definite
  // is factorised by KLU instead (usedFallback() then says so). Returns false when A
  // cannot be factorised (singular); lastError() says why.
  bool factorize(const SparseMatrix& A);
  // Solves A x = b with the last factorisation. Returns false when the solve fails.
  bool solve(const Vector& b, Vector& x);

  LinearSolverKind kind() const { return kind_; }
  bool usedFallback() const { return usedFallback_; }          // last factorisation
  int fallbackCount() const { return fallbackCount_; }          // since construction
  int symbolicAnalyses() const { return analyses_; }            // pattern analyses done
  const std::string& lastError() const { return lastError_; }

 private:
  struct Cholmod;
  struct Klu;
  LinearSolverKind kind_;
  std::unique_ptr<Cholmod> cholmod_;
  std::unique_ptr<Klu> klu_;
  bool usedFallback_ = false;
  int fallbackCount_ = 0;
  int analyses_ = 0;
  std::string lastError_;
};

const char* toString(LinearSolverKind k);

}  // namespace sutura
