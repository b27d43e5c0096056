#include "components/solvers/LocalRelaxation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "components/solvers/EnergyLineSearch.h"

namespace sutura {

namespace {

// Shifts tried, as multiples of diag|H|, when the block is not positive definite.
constexpr double kFirstShift = 1e-3, kShiftGrowth = 10, kLargestShift = 1e3;

// The block of H on the sorted unknowns `index` (where[i]: position of unknown i, or -1), from
// the upper triangle of its columns (what hessianBlock() assembles), mirrored.
SparseMatrix submatrix(const SparseMatrix& H, const std::vector<int>& index, const std::vector<int>& where) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int a = 0; a < static_cast<int>(index.size()); ++a)
    for (SparseMatrix::InnerIterator e(H, index[a]); e; ++e) {
      const int b = where[e.row()];
      if (b < 0 || e.row() > index[a]) continue;
      entries.emplace_back(b, a, e.value());
      if (b != a) entries.emplace_back(a, b, e.value());
    }
  SparseMatrix B(static_cast<int>(index.size()), static_cast<int>(index.size()));
  B.setFromTriplets(entries.begin(), entries.end());
  return B;
}

}  // namespace

LocalRelaxation::LocalRelaxation(LocalRelaxationOptions options) : options_(options) {
  cholesky_.setFallback(false);
}

std::string LocalRelaxation::summary() const {
  return std::to_string(statistics_.sweeps) + " local relaxation sweeps (largest block " +
         std::to_string(statistics_.largestBlock) + " unknowns, " + fixed(statistics_.seconds, 2) + " s)";
}

bool LocalRelaxation::concentrated(const Vector& g) const {
  const double threshold = options_.residualFraction * maxNorm(g);
  const long seeds = (g.array().abs() >= threshold).count();
  return seeds <= kConcentratedShare * static_cast<double>(g.size());
}

std::vector<int> LocalRelaxation::block(const Vector& g, const SparseMatrix& H) const {
  const int n = static_cast<int>(g.size());
  const double largest = maxNorm(g);
  const long cap = std::max<long>(1, std::lround(options_.maxUnknownFraction * n));
  std::vector<char> in(n);
  std::vector<int> index;
  // The seeds' threshold doubles until the block fits; at 1 only the largest residuals seed it.
  for (double fraction = options_.residualFraction;; fraction = std::min(1.0, 2 * fraction)) {
    std::fill(in.begin(), in.end(), 0);
    index.clear();
    for (int j = 0; j < n; ++j) {
      if (std::abs(g[j]) < fraction * largest) continue;
      for (SparseMatrix::InnerIterator e(H, j); e; ++e)  // the seed's one-ring (itself included)
        if (!in[e.row()]) {
          in[e.row()] = 1;
          index.push_back(static_cast<int>(e.row()));
        }
    }
    if (static_cast<long>(index.size()) <= cap || fraction >= 1) break;
  }
  std::sort(index.begin(), index.end());
  return index;
}

bool LocalRelaxation::sweep(TimedProblem& problem, Vector& X, double& E, Vector& g, SparseMatrix& H) {
  // The block from the Hessian's pattern (of the caller's last Hessian, or a first one), then
  // the Hessian of the elements around it only.
  if (H.rows() != g.size() && !problem.hessian(X, H)) return false;
  const std::vector<int> index = block(g, H);
  const int m = static_cast<int>(index.size());
  if (m == 0 || !problem.hessianBlock(X, index, H)) return false;
  std::vector<int> where(g.size(), -1);
  for (int a = 0; a < m; ++a) where[index[a]] = a;
  SparseMatrix B = submatrix(H, index, where);
  Vector rhs(m), diagonal = B.diagonal().cwiseAbs();
  for (int a = 0; a < m; ++a) rhs[a] = -g[index[a]];
  Vector local;
  bool solved = false;
  for (double tau = 0; tau <= kLargestShift; tau = tau == 0 ? kFirstShift : tau * kShiftGrowth) {
    SparseMatrix A = B;
    if (tau > 0)
      for (int a = 0; a < m; ++a) A.coeffRef(a, a) += tau * diagonal[a];
    if (cholesky_.factorize(A) && cholesky_.solve(rhs, local)) {
      solved = true;
      break;
    }
  }
  if (!solved) return false;
  Vector p = Vector::Zero(g.size());
  for (int a = 0; a < m; ++a) p[index[a]] = local[a];
  // Trials with their gradient: the first is nearly always taken, and the next sweep needs it.
  Vector trialG;
  const LineSearchResult search =
      backtrackOnEnergy(problem, X, E, g, p, options_.detFFraction, 1e-10, detF_, &trialG);
  if (!search.accepted || !(search.energy < E)) return false;
  X = X + search.alpha * p;  // the line search's expression: the point its gradient is of
  g.swap(trialG);
  E = search.energy;
  detF_ = search.minJacobian;  // of the new X (NaN when not computed: then recomputed)
  statistics_.largestBlock = std::max<long>(statistics_.largestBlock, m);
  return true;
}

int LocalRelaxation::relax(TimedProblem& problem, Vector& X, double& E, Vector& g, double tolerance,
                           SparseMatrix& H) {
  if (!enabled()) return 0;
  Stopwatch clock;
  int sweeps = 0;
  detF_ = std::numeric_limits<double>::quiet_NaN();  // X's smallest det F: not known yet
  while (sweeps < options_.maxSweeps && maxNorm(g) > tolerance && sweep(problem, X, E, g, H)) ++sweeps;
  statistics_.sweeps += sweeps;
  statistics_.seconds += clock.seconds();
  return sweeps;
}

}  // namespace sutura
