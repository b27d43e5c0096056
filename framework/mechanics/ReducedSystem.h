#pragma once
// The energy of the free unknowns X: E(X) = Σ_terms Σ_elements W_e((P X + c)_e), with
// gradient Pᵀ∇E and Hessian PᵀHP assembled directly (docs/architecture.md, "Mechanics"): a scatter plan is
// computed once (per element: the unknowns it touches, each of its coordinates' row of P
// as (unknown, weight) pairs, and, per pair of those unknowns, the position of their
// entry in the CSC value array of the reduced Hessian). No sparse matrix product per
// iteration.
//
// Threads: OpenMP, for terms of at least kParallelElements elements (ReducedSystem.cpp;
// smaller terms run on one thread). Each term's elements are grouped in blocks of
// consecutive elements, and the blocks are coloured so that no two blocks of one colour
// share an unknown; colours run in sequence, the blocks of a colour in parallel and the
// elements of a block in order, so every gradient and Hessian entry receives its
// contributions in the same order and is bitwise identical for any thread count. On one
// thread the blocks run in a serial order that gives each unknown its blocks in that same
// order but stays close to block order (no sweep of the value array per colour). The
// energy keeps one value per element, summed in element order after the term: also
// bitwise independent of the thread count.
//
// Infeasible configurations (an element returns false or a non-finite value): value()
// is +inf, gradient()/hessian() return false; never NaN.
#include <memory>
#include <string>
#include <vector>

#include "framework/mechanics/AffineMap.h"
#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/MinimizationProblem.h"

namespace sutura {

class ReducedSystem : public MinimizationProblem {
 public:
  // Terms are not owned and must outlive the system; the map is copied.
  ReducedSystem(std::vector<const EnergyTerm*> terms, const AffineMap& map);
  ~ReducedSystem() override;

  int size() const override;
  double value(const Vector& X) override;
  bool gradient(const Vector& X, Vector& g) override;
  bool valueAndGradient(const Vector& X, double& value, Vector& g) override;
  // H gets the fixed pattern (both triangles) on first use or when its shape differs;
  // afterwards only its values are overwritten.
  bool hessian(const Vector& X, SparseMatrix& H) override;
  // Only the elements that touch one of the unknowns (and the rest of their lane groups): the
  // entries of the block's columns come out bitwise as in hessian().
  bool hessianBlock(const Vector& X, const std::vector<int>& unknowns, SparseMatrix& H) override;
  double minJacobian(const Vector& X) override;
  // Element Hessians of the chosen terms projected onto PSD matrices in hessian().
  bool setHessianProjection(bool project, const std::vector<std::string>& terms = {}) override;
  // Elements whose Hessian the last hessian() call changed by the projection.
  long projectedElements() const { return projectedElements_; }

  const AffineMap& map() const { return map_; }
  Vector positions(const Vector& X) const { return map_.apply(X); }
  // The reduced Hessian's pattern (values zero), built on each call (the system keeps only
  // its indices).
  SparseMatrix hessianPattern() const;
  int colourCount() const;

  // Outputs at full positions x (3N): per-term energy (J, +inf when infeasible), per
  // element energy and det F (EnergyTerm::elementJacobian) of term `term`.
  std::vector<double> termEnergies(const Vector& x) const;
  std::vector<double> elementEnergies(int term, const Vector& x) const;
  std::vector<double> elementJacobians(int term, const Vector& x) const;
  const std::vector<const EnergyTerm*>& terms() const { return terms_; }

 public:
  struct Plan;  // the scatter plan (opaque)

 private:
  enum class TermFilter { All, ConstantHessianOnly, VariableHessianOnly };
  // Subset (optional, Hessian only): per term, the elements to assemble; a lane kernel's group
  // is assembled whole when one of its elements is wanted. With it the values are neither
  // zeroed first nor copied to the lower triangle.
  struct Subset {
    std::vector<std::vector<char>> elements, blocks;  // per term: per element, per element block
  };
  bool assemble(const Vector& X, double* value, Vector* g, double* hessValues, TermFilter filter,
                const Subset* subset = nullptr);

  std::vector<const EnergyTerm*> terms_;
  AffineMap map_;
  std::unique_ptr<Plan> plan_;
  std::vector<char> projectTerm_;  // per term: project its element Hessians
  long projectedElements_ = 0;
};

}  // namespace sutura
