#pragma once
// Helpers for the force-field tests: tiny meshes built by hand, a dense assembler (the
// real one lives in framework/mechanics; these tests check the element kernels alone),
// central finite differences and random rotations.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura::test {

using DenseMatrix = Eigen::MatrixXd;

// Structured box [0,Lx]x[0,Ly]x[0,Lz] with n cells per side, each cube split into six
// positively oriented tetrahedra (Kuhn), and a Surface region "boundary" of its outward
// faces plus a Volume region "all".
inline TetMesh makeBox(int nx, int ny, int nz, double lx = 1.0, double ly = 1.0, double lz = 1.0) {
  TetMesh mesh;
  auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  mesh.points.resize(3, (nx + 1) * (ny + 1) * (nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        mesh.points.col(id(i, j, k)) = Vec3(lx * i / nx, ly * j / ny, lz * k / nz);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perms) {
          std::array<int, 3> c = {i, j, k};
          std::array<int, 4> tet;
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            tet[s + 1] = id(c[0], c[1], c[2]);
          }
          Mat3 dm;
          for (int s = 0; s < 3; ++s) dm.col(s) = mesh.points.col(tet[s + 1]) - mesh.points.col(tet[0]);
          if (dm.determinant() < 0) std::swap(tet[1], tet[2]);
          mesh.tets.push_back(tet);
        }
  // Boundary faces: faces met once, outward for a positively oriented tetrahedron.
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> faces;
  const int local[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (const auto& tet : mesh.tets)
    for (const auto& f : local) {
      std::array<int, 3> tri = {tet[f[0]], tet[f[1]], tet[f[2]]};
      std::array<int, 3> key = tri;
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      ++entry.first;
      entry.second = tri;
    }
  Region boundary;
  boundary.name = "boundary";
  boundary.kind = RegionKind::Surface;
  for (const auto& [key, entry] : faces)
    if (entry.first == 1) boundary.triangles.push_back(entry.second);
  std::vector<int> nodes;
  for (const auto& t : boundary.triangles) nodes.insert(nodes.end(), t.begin(), t.end());
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  boundary.nodes = nodes;
  mesh.regions["boundary"] = boundary;
  Region all;
  all.name = "all";
  all.kind = RegionKind::Volume;
  for (int t = 0; t < mesh.tetCount(); ++t) all.tets.push_back(t);
  mesh.regions["all"] = all;
  return mesh;
}

inline Vector flatten(const Eigen::Matrix3Xd& points) {
  return Eigen::Map<const Vector>(points.data(), points.size());
}

inline Vector elementPositions(const EnergyTerm& term, int e, const Vector& x) {
  const int k = term.nodesPerElement();
  Vector xe(3 * k);
  const int* nodes = term.elementNodes(e);
  for (int a = 0; a < k; ++a) xe.segment<3>(3 * a) = x.segment<3>(3 * nodes[a]);
  return xe;
}

struct Assembled {
  bool feasible = true;
  double value = 0;
  Vector gradient;
  DenseMatrix hessian;
};

// Sum over elements into dense global arrays (small meshes only).
inline Assembled assemble(const EnergyTerm& term, const Vector& x, bool withHessian = true) {
  Assembled out;
  const int k = term.nodesPerElement(), m = 3 * k;
  out.gradient = Vector::Zero(x.size());
  if (withHessian) out.hessian = DenseMatrix::Zero(x.size(), x.size());
  Vector g(m);
  DenseMatrix h(m, m);
  for (int e = 0; e < term.elementCount(); ++e) {
    const Vector xe = elementPositions(term, e, x);
    double v = 0;
    if (!term.evaluateElement(e, xe.data(), v, g.data(), withHessian ? h.data() : nullptr)) {
      out.feasible = false;
      continue;
    }
    out.value += v;
    const int* nodes = term.elementNodes(e);
    for (int a = 0; a < k; ++a) {
      out.gradient.segment<3>(3 * nodes[a]) += g.segment<3>(3 * a);
      if (withHessian)
        for (int b = 0; b < k; ++b)
          out.hessian.block<3, 3>(3 * nodes[a], 3 * nodes[b]) += h.block<3, 3>(3 * a, 3 * b);
    }
  }
  return out;
}

struct DerivativeErrors {
  double gradient = 0;   // |g − g_fd| / max(|g|, floor)
  double hessian = 0;    // |H − H_fd|_F / max(|H|_F, floor)
  double asymmetry = 0;  // max |H − Hᵀ|
};

// Element derivatives vs central differences of the value (gradient) and of the analytic
// gradient (Hessian), with step h.
inline DerivativeErrors checkElementDerivatives(const EnergyTerm& term, int e, const Vector& xe, double h) {
  const int m = static_cast<int>(xe.size());
  double v = 0;
  Vector g(m);
  DenseMatrix H(m, m);
  DerivativeErrors err;
  if (!term.evaluateElement(e, xe.data(), v, g.data(), H.data())) {
    err.gradient = err.hessian = INFINITY;
    return err;
  }
  Vector gfd(m);
  DenseMatrix Hfd(m, m);
  for (int i = 0; i < m; ++i) {
    Vector xp = xe, xm = xe;
    xp[i] += h;
    xm[i] -= h;
    double vp = 0, vm = 0;
    Vector gp(m), gm(m);
    const bool ok = term.evaluateElement(e, xp.data(), vp, gp.data(), nullptr) &&
                    term.evaluateElement(e, xm.data(), vm, gm.data(), nullptr);
    if (!ok) {
      err.gradient = err.hessian = INFINITY;
      return err;
    }
    gfd[i] = (vp - vm) / (2 * h);
    Hfd.col(i) = (gp - gm) / (2 * h);
  }
  err.gradient = (g - gfd).norm() / std::max(g.norm(), 1e-300);
  err.hessian = (H - Hfd).norm() / std::max(H.norm(), 1e-300);
  err.asymmetry = (H - H.transpose()).cwiseAbs().maxCoeff();
  return err;
}

inline Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// x' = R x + t for every node.
inline Vector transformed(const Vector& x, const Mat3& R, const Vec3& t) {
  Vector y(x.size());
  for (int n = 0; n < x.size() / 3; ++n) y.segment<3>(3 * n) = R * x.segment<3>(3 * n) + t;
  return y;
}

// Block-diagonal I ⊗ R acting on node-major vectors of k nodes.
inline DenseMatrix blockRotation(const Mat3& R, int nodes) {
  DenseMatrix Q = DenseMatrix::Zero(3 * nodes, 3 * nodes);
  for (int a = 0; a < nodes; ++a) Q.block<3, 3>(3 * a, 3 * a) = R;
  return Q;
}

// Virial stress (1/V) Σ_i g_i X_iᵀ: for a homogeneous deformation of any linear mesh it
// equals the first Piola stress P, since Σ_i g_i X_iᵀ = ∫ P ∇(Σ_i N_i X_i) dV = V P.
inline Mat3 virialStress(const Vector& gradient, const TetMesh& rest, double volume) {
  Mat3 P = Mat3::Zero();
  for (int n = 0; n < rest.nodeCount(); ++n) P += gradient.segment<3>(3 * n) * rest.points.col(n).transpose();
  return P / volume;
}

}  // namespace sutura::test
