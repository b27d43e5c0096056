#pragma once
// An energy term is a sum over elements (tetrahedra, triangles, nodes) of an element
// energy that depends on the positions of the element's k nodes. The term gives the
// element's value, gradient and Hessian; the assembler (ReducedSystem) owns the loops,
// the threads and the scatter into the reduced system, so a term is only its kernel.
#include <limits>
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura {

class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;

  // Short label for reports ("NeoHookean", "SkinMembrane", ...).
  virtual std::string label() const = 0;

  // Nodes per element (4 tetrahedra, 3 triangles, 1 node) and the element count.
  virtual int nodesPerElement() const = 0;
  virtual int elementCount() const = 0;
  // Global node indices of element e: nodesPerElement() entries.
  virtual const int* elementNodes(int e) const = 0;

  // Element energy at the element's node positions `xe` (3k values, node-major).
  // When `grad` (3k) or `hess` (3k x 3k, column-major, symmetric) are non-null they
  // are written too. Returns false when the configuration is infeasible for this
  // element (det F <= 0): the outputs are then unspecified and must not be used.
  virtual bool evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const = 0;

  // The same for elements first, first + 1, ..., first + count − 1 at once (1 <= count <=
  // kLanes), for kernels that run one element per SIMD lane. Every array is interleaved by
  // lane: entry i of element first + l is at [i kLanes + l] (xe and grad 3k entries each, hess
  // (3k)², value 1), so lanes l >= count are padding and their outputs unspecified. Returns
  // false when some element is infeasible. Each element's outputs must have the bits that
  // evaluateElement gives it (the assembly's results must not depend on the path taken).
  // The default calls evaluateElement element by element; a term with a kernel of its own
  // says so by hasLaneKernel(), and only then does the assembler take this path.
  static constexpr int kLanes = 4;
  virtual bool hasLaneKernel() const { return false; }
  virtual bool evaluateLanes(int first, int count, const double* xe, double* value, double* grad,
                             double* hess) const;

  // Smallest det F of element e at `xe`, for reports and line searches; terms without
  // a deformation gradient return +infinity.
  virtual double elementJacobian(int /*e*/, const double* /*xe*/) const {
    return std::numeric_limits<double>::infinity();
  }

  // Replaces `hess`, the exact Hessian of element e at `xe` (as evaluateElement writes it), by a
  // positive semi-definite matrix that equals it wherever it already is PSD, for the projected
  // Newton matrices (KinsolSolver hessian projected / hybrid / fallback). Returns true when
  // it changed it. The default takes the nearest PSD matrix (ElementProjection.h: negative
  // eigenvalues of the element matrix clamped to zero); a term whose stress derivative has a
  // closed-form eigensystem overrides it with that, far cheaper (NeoHookean).
  virtual bool projectElementHessian(int e, const double* xe, double* hess) const;

  // True when the Hessian does not depend on x (gravity: zero; quadratic terms):
  // assemblers may skip re-evaluation.
  virtual bool hasConstantHessian() const { return false; }
};

}  // namespace sutura
