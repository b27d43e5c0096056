#pragma once
// Boundary surfaces of tetrahedral meshes, and measures of surface and curve regions.
#include <array>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

using Triangle = std::array<int, 3>;
using Edge = std::array<int, 2>;

// Faces that belong to exactly one of the given tetrahedra, oriented outward (normal
// (b-a)×(c-a) points out of the tetrahedron). Order: by tetrahedron, then local face.
std::vector<Triangle> boundaryOfTets(const TetMesh& mesh, const std::vector<int>& tets);
// The same for every tetrahedron of the mesh.
std::vector<Triangle> boundaryOfMesh(const TetMesh& mesh);

// Flips the triangles that lie on the mesh boundary so that they face outward; triangles
// inside the mesh (interfaces) keep their orientation. Returns how many lie on the boundary.
int orientOutward(const TetMesh& mesh, std::vector<Triangle>& triangles);
// orientOutward() for every surface region (one boundary extraction for all of them).
void orientSurfaceRegionsOutward(TetMesh& mesh);

// (b-a)×(c-a)/2: area times unit normal.
Vec3 areaVector(const TetMesh& mesh, const Triangle& tri);
double surfaceArea(const TetMesh& mesh, const std::vector<Triangle>& triangles);
double curveLength(const TetMesh& mesh, const std::vector<Edge>& edges);

}  // namespace sutura::mesh
