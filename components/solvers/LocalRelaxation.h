#pragma once
// Local relaxation (nonlinear elimination: X.-C. Cai and X. Li, "Inexact Newton methods with
// restricted additive Schwarz based nonlinear elimination for problems with high local
// nonlinearity", SIAM J. Sci. Comput. 33, 2011): a few Newton steps on the few unknowns where
// the residual of the whole problem sits, all others held, between two global Newton steps.
//
// Why: where a membrane skin is compressed (the lower rim of a hanging breast), its Hessian is
// indefinite and its energy far from quadratic over a fraction of a millimetre. The global
// Newton model then holds only for short steps, and the trust region (or the line search) cuts
// every step of the whole body to the length the few rim nodes can take: many iterations,
// each a large linear solve. After such a step the residual is concentrated on a few hundred
// unknowns; relaxing them alone (a small sparse Cholesky per sweep) lets the next global step
// be long again.
//
// Each sweep: the unknowns i with |g_i| >= residualFraction |g|_inf, with every unknown their
// Hessian rows couple to (the one-ring of their nodes), at most maxUnknownFraction of all (the
// fraction is raised until they fit); the Newton step on that block of the Hessian (shifted
// by tau diag|H| until positive definite); a backtracking line search on the whole energy.
// The energy falls at every sweep, so the outer method keeps its convergence proof; the
// converged point is a stationary point of the same energy, where a sweep finds nothing to
// do.
#include "components/solvers/SolverSupport.h"
#include "components/solvers/SparseDirectSolver.h"

namespace sutura {

// When to relax (docs/studies/speed.md, "Local relaxation"): after a step the globalisation cut
// (trust region) or after which the residual is concentrated (energy line search: at most
// kConcentratedShare of the unknowns carry |g_i| >= residualFraction |g|_inf), and after the
// steps that follow while the last relaxation paid: lowered the energy by at least
// kRelaxationPays of what its global step did.
constexpr double kRelaxationPays = 0.1;
constexpr double kConcentratedShare = 0.01;

struct LocalRelaxationOptions {
  double residualFraction = 0.1;    // seeds: |g_i| >= this |g|_inf; 0: no relaxation
  int maxSweeps = 6;                // sweeps after one global step
  double maxUnknownFraction = 0.1;  // largest block, as a fraction of the unknowns
  double detFFraction = 0.5;        // line search: det F kept above this fraction of X's
};

struct LocalRelaxationStatistics {
  long sweeps = 0;        // sweeps that lowered the energy
  long largestBlock = 0;  // unknowns
  double seconds = 0;     // wall time, assembly and factorisations included
};

class LocalRelaxation {
 public:
  explicit LocalRelaxation(LocalRelaxationOptions options);
  bool enabled() const { return options_.residualFraction > 0 && options_.maxSweeps > 0; }
  // True when at most kConcentratedShare of the unknowns of g carry |g_i| >= residualFraction
  // |g|_inf: the residual sits on a few nodes, and relaxing them alone costs little.
  bool concentrated(const Vector& g) const;
  // Up to maxSweeps sweeps from X (energy E, gradient g), stopping early when |g|_inf <=
  // tolerance or a sweep cannot lower the energy. X, E and g are updated in place and stay
  // consistent. H is the caller's storage for the Hessian (the whole problem's, of a large
  // mesh: not held twice), with its pattern (or empty); each sweep overwrites the block's
  // columns (MinimizationProblem::hessianBlock) and leaves the rest unspecified, so the caller
  // assembles it afresh before using it. Returns the sweeps taken.
  int relax(TimedProblem& problem, Vector& X, double& E, Vector& g, double tolerance, SparseMatrix& H);
  const LocalRelaxationStatistics& statistics() const { return statistics_; }
  // "N local relaxation sweeps (largest block M unknowns, S s)", for a solver's message.
  std::string summary() const;

 private:
  // The block of unknowns (sorted) for gradient g and Hessian pattern H.
  std::vector<int> block(const Vector& g, const SparseMatrix& H) const;
  bool sweep(TimedProblem& problem, Vector& X, double& E, Vector& g, SparseMatrix& H);

  LocalRelaxationOptions options_;
  LocalRelaxationStatistics statistics_;
  SparseDirectSolver cholesky_{LinearSolverKind::Cholmod};
  double detF_ = 0;  // the current X's smallest det F during a relax() (NaN: unknown)
};

}  // namespace sutura
