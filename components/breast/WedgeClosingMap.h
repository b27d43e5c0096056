#pragma once
// A first guess for the suture stage (docs/model.md, "First guess"): close the frontal wedge by turning
// every node around the y axis, so that the guess already satisfies the constraints
// (cut faces on the suture plane Πθ, back fixed, rear faces on the trunk plane) without
// inverting elements.
//
// With φ measured as in BreastShape.h, the kept range [αR, 2π - αL] is mapped affinely
// onto [θ, θ + 2π]:
//     φ̂(φ) = θ + (φ - αR) · 2π / Θ,   Θ = 2π - αL - αR,   δ(φ) = φ̂(φ) - φ,
// and a node moves to φ + b δ(φ) at its own radius ρ and height y, with the blend
//     b = 1                                   on the cut faces (any height: the cut-face
//                                             plane wins over the fixed back, docs/model.md "Stage 1:
//                                             suture"),
//     b = s(y) + (1 - s(y)) w(φ, ρ)           elsewhere,
// s(y) = smootherstep(y / blendHeight) (0, with zero slope, on the trunk plane: the back
// stays fixed and the nodes just above it barely turn) and
// w = 1 → 0 across each rear sector (smoothstep from its cut face to its far edge), 0
// outside: rear faces slide with the closing, the fixed back does not move.
// Why it does not invert: the map only changes φ, so its Jacobian is ∂φ'/∂φ =
// 1 + b δ' + δ ∂b/∂φ with δ' = 2π/Θ - 1 > 0, δ <= 0 where w decreases (right sector) and
// δ >= 0 where w increases (left sector), as long as -αL <= θ <= αR. Nodes on a cut face
// jump to Πθ while their back neighbours stay, which stretches (never folds) the first
// layer of elements along the base line of each face. Discretely, tetrahedra at the fold
// corner of a face fold when the nodes just above the back turn part-way (chords across a
// large angle) and the face turns far (|δ| near 60°): a taller blend keeps those nodes
// nearly in place. But a taller blend also concentrates the closing next to the faces, a
// worse start for Newton. automaticBlendHeight() takes the shortest of a few heights whose
// guess is clearly not inverted (tests/unit/breast/test_wedge_closing.cpp).
#include <vector>

#include "framework/base/Types.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura::breast {

struct WedgeClosing {
  double alphaLeftDeg = 30, alphaRightDeg = 30, thetaDeg = 0;
  double blendHeight = 0.02;  // m, > 0
};

// Which nodes play which part (indices into the mesh).
struct ClosingNodes {
  std::vector<int> cutLeft, cutRight;          // turned fully onto Πθ
  std::vector<int> slidingLeft, slidingRight;  // rear faces: define the sectors where w > 0
};

// Angle φ of a point around the y axis (from -z, positive towards -x), in [-π, π].
double angleAroundAxis(const Vec3& p);

// Positions (3N, node-major). Throws std::invalid_argument when θ is outside [-αL, αR]
// or blendHeight <= 0.
Vector closeWedge(const TetMesh& rest, const WedgeClosing& closing, const ClosingNodes& nodes);

// The turn of each node around the y axis (rad, signed, φ increasing) that closeWedge()
// applies: closeWedge(rest) = turnAroundAxis(rest.positions(), closingTurns(rest), 1).
std::vector<double> closingTurns(const TetMesh& rest, const WedgeClosing& closing, const ClosingNodes& nodes);
// Positions x (3N) with node n turned around the y axis by fraction * turn[n]: a part of
// the closing applied to any configuration (the continuation steps of the suture stage).
Vector turnAroundAxis(const Vector& x, const std::vector<double>& turn, double fraction);

// Smallest det F over the tetrahedra of positions x (3N) against the rest mesh.
double minJacobian(const TetMesh& rest, const Vector& x);

// The blend height used when none is given: the first of H, 1.5 H, 2 H, 3 H, 4 H (H the
// largest y of the mesh) whose guess has min det F >= minJacobianWanted; else the one with
// the largest min det F.
double automaticBlendHeight(const TetMesh& rest, WedgeClosing closing, const ClosingNodes& nodes,
                            double minJacobianWanted = 0.3);

}  // namespace sutura::breast
