#include "components/forcefields/Gravity.h"

#include <cassert>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

namespace sutura {

namespace {

std::vector<int> allTetrahedra(const TetMesh& mesh) {
  std::vector<int> tets(mesh.tetCount());
  std::iota(tets.begin(), tets.end(), 0);
  return tets;
}

}  // namespace

GravityTerm::GravityTerm(const TetMesh& rest, double density, const Vec3& acceleration)
    : GravityTerm(rest, density, acceleration, allTetrahedra(rest)) {}

GravityTerm::GravityTerm(const TetMesh& rest, double density, const Vec3& acceleration,
                         const std::vector<int>& tets)
    : density_(density), acceleration_(acceleration) {
  assert(std::isfinite(density) && density > 0 && acceleration.allFinite());
  nodes_.resize(tets.size());
  nodeForce_.resize(tets.size());
  restSum_.resize(tets.size());
  for (size_t e = 0; e < tets.size(); ++e) {
    assert(tets[e] >= 0 && tets[e] < rest.tetCount());
    const auto& tet = rest.tets[tets[e]];
    Mat3 dm;
    for (int k = 0; k < 3; ++k) dm.col(k) = rest.points.col(tet[k + 1]) - rest.points.col(tet[0]);
    const double volume = dm.determinant() / 6.0;
    assert(volume > 0 && std::isfinite(volume));
    nodes_[e] = tet;
    totalVolume_ += volume;
    nodeForce_[e] = (0.25 * volume * density) * acceleration;
    restSum_[e] = Vec3::Zero();
    for (int n : tet) restSum_[e] += rest.points.col(n);
  }
}

double GravityTerm::totalMass() const { return density_ * totalVolume_; }

bool GravityTerm::evaluateElement(int e, const double* xe, double& value, double* grad, double* hess) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 4>> x(xe);
  const Vec3& f = nodeForce_[e];
  // Relative to the rest shape: −ρ a·u, u = x − X (the same minimiser as −ρ a·x, and
  // independent of where the origin is).
  value = -f.dot(x.rowwise().sum() - restSum_[e]);
  if (!std::isfinite(value)) return false;
  if (grad)
    for (int a = 0; a < 4; ++a) Eigen::Map<Vec3>(grad + 3 * a) = -f;
  if (hess) Eigen::Map<Eigen::Matrix<double, 12, 12>>(hess).setZero();
  return true;
}

}  // namespace sutura
