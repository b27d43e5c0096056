#pragma once
// What every solver minimises: a smooth energy of the unknowns X, with exact gradient
// and Hessian, that can be infeasible (+infinity) where an element inverts. Solvers
// know nothing else of the mechanics.
#include <limits>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura {

class MinimizationProblem {
 public:
  virtual ~MinimizationProblem() = default;
  virtual int size() const = 0;
  // Energy in J; +infinity when infeasible (some det F <= 0).
  virtual double value(const Vector& X) = 0;
  // Gradient (N, or J per unit of X). Returns false when infeasible.
  virtual bool gradient(const Vector& X, Vector& g) = 0;
  // Both at once, cheaper than separately. Returns false when infeasible.
  virtual bool valueAndGradient(const Vector& X, double& value, Vector& g) {
    value = this->value(X);
    return value < std::numeric_limits<double>::infinity() && gradient(X, g);
  }
  // Hessian, symmetric, both triangles stored, with a sparsity pattern that is the same
  // at every call (solvers may analyse it once). Returns false when infeasible.
  virtual bool hessian(const Vector& X, SparseMatrix& H) = 0;
  // The Hessian where a solve on the block of unknowns `unknowns` (sorted) needs it: its
  // upper triangle (row <= column) in those columns, exact at least where the row is one of
  // them too. H must already have the pattern of hessian(); its other entries are left
  // unspecified (the next hessian() overwrites them all). A problem that can assemble only the
  // elements touching the block makes this far cheaper than hessian(); by default it is
  // hessian(). Returns false when infeasible.
  virtual bool hessianBlock(const Vector& X, const std::vector<int>& /*unknowns*/, SparseMatrix& H) {
    return hessian(X, H);
  }
  // Smallest det F over all elements (+infinity when no term has one).
  virtual double minJacobian(const Vector& X) = 0;

  // Optional: from now on, hessian() gives the sum of element Hessians each projected onto
  // the positive semi-definite matrices (ElementProjection.h) in the terms whose label is
  // in `terms` (every term when empty), or the exact Hessian when `project` is false.
  // Returns false when the problem cannot (then hessian() stays exact). The gradient and
  // the energy never change.
  virtual bool setHessianProjection(bool /*project*/, const std::vector<std::string>& /*terms*/ = {}) {
    return false;
  }
};

// Optional second base of a problem whose external loads (gravity, ...) can be scaled, for
// solvers with load stepping (continuation): they solve at scales 1/n, 2/n, ..., 1, each
// from the previous solution. Solvers find it with dynamic_cast; a problem without it is
// solved at full load in one go.
class LoadScaling {
 public:
  virtual ~LoadScaling() = default;
  // Scales the loads by s in [0, 1]; 1 is the problem as given.
  virtual void setLoadScale(double s) = 0;
};

}  // namespace sutura
