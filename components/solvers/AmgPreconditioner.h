#pragma once
// One V-cycle of algebraic multigrid (Hypre's BoomerAMG) as the preconditioner of CG for a
// symmetric positive definite matrix (both triangles stored). setup() builds the hierarchy
// (coarsening, interpolation, coarse operators): the analogue of a factorisation; apply()
// is one V-cycle with a symmetric smoother, so that it is a symmetric operator as CG needs.
//
// Elasticity has three unknowns per node. Given each unknown's displacement component
// (0, 1, 2: x, y, z; `components`), BoomerAMG's "unknown" systems approach coarsens and
// interpolates each component separately (couplings between components are kept in the
// operators but not in interpolation): without it, scalar AMG mixes components and
// converges several times slower on elasticity. Empty `components`: scalar AMG.
//
// Hypre is built with MPI: the first setup() initialises MPI as a singleton (one process,
// no mpirun; MPI_COMM_SELF) and Hypre, and both are finalised at exit.
#include <memory>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura {

struct AmgStatistics {
  int levels = 0;
  long hierarchyNonzeros = 0;     // operators A_l (all levels) and interpolations P_l
  double operatorComplexity = 0;  // sum nnz(A_l) / nnz(A_0)
};

class AmgPreconditioner {
 public:
  AmgPreconditioner();
  ~AmgPreconditioner();
  AmgPreconditioner(const AmgPreconditioner&) = delete;
  AmgPreconditioner& operator=(const AmgPreconditioner&) = delete;

  // Builds the hierarchy of A (square, compressed, symmetric). `components` as above (its
  // size is A's, or empty). False (lastError() says why) when Hypre fails.
  bool setup(const SparseMatrix& A, const std::vector<int>& components);
  // z = one V-cycle applied to r (z ~ A^-1 r).
  bool apply(const Vector& r, Vector& z);

  bool ready() const { return ready_; }
  const AmgStatistics& statistics() const { return stats_; }
  const std::string& lastError() const { return lastError_; }

 private:
  struct Hypre;
  std::unique_ptr<Hypre> hypre_;
  bool ready_ = false;
  AmgStatistics stats_;
  std::string lastError_;
};

// The displacement component (0, 1, 2) of each reduced unknown X_j, from the constraint
// map x = P X + c: the component of the full coordinates that column j of P moves, when
// they all share one. Empty when some unknown moves coordinates of two components (a
// constraint that mixes x, y and z, e.g. sliding on a slanted plane), or a column is empty:
// then scalar AMG. `nodeBlocks` tells whether the unknowns also come in node blocks
// (3k, 3k+1, 3k+2 moving the x, y, z of the same nodes), which BoomerAMG's unknown approach
// does not need but which is reported.
std::vector<int> unknownComponents(const SparseMatrix& P, bool* nodeBlocks = nullptr);

}  // namespace sutura
