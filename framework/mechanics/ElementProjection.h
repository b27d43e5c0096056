#pragma once
// Projection of one element's Hessian onto the positive semi-definite matrices: the
// symmetric m x m matrix H = Q diag(lambda) Q^T is replaced by Q diag(max(lambda, 0)) Q^T,
// the nearest PSD matrix in the Frobenius norm (eigenvectors kept, negative eigenvalues
// clamped to zero). Summed over elements, the projected Hessians give a positive
// semi-definite global Hessian, so that a Newton step on it goes downhill without a global
// shift (the practice of robust quasistatic finite elements and of incremental-potential
// codes). Only the Newton matrix changes: the gradient, hence the converged answer, is
// the same.
//
// Cost: a symmetric eigendecomposition of the element matrix (Eigen SelfAdjointEigenSolver,
// fixed sizes 3, 6, 9 and 12; dynamic otherwise), skipped when an LDLT of the matrix shows
// it is already positive semi-definite.
namespace sutura {

// Projects the column-major symmetric m x m matrix h in place. Returns true when it was
// changed (some eigenvalue was negative), false when it was already PSD (h untouched).
bool projectPositiveSemidefinite(double* h, int m);

}  // namespace sutura
