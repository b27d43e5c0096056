#pragma once
// A structured tetrahedral box (also a beam, when one side is long), for validation
// scenes, tests and benchmarks. Each of the nx × ny × nz cells is split into the six
// Kuhn tetrahedra around its main diagonal; the split is the same in every cell, so the
// mesh is conforming.
//
// Regions:
//   "all"                        Volume: every tetrahedron
//   "boundary"                   Surface: the whole outer surface, outward
//   "xmin" "xmax" "ymin" "ymax" "zmin" "zmax"
//                                Surface: one face each, outward, with its nodes
//   "xmin_ymin", ..., "ymax_zmax" Curve: the 12 box edges, named by the two faces they
//                                join (x before y before z), chained in increasing coordinate
//   "xmin_ymin_zmin", ...        Points: the 8 corners
#include <array>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

// `origin`: the corner of smallest coordinates (m); `size`: side lengths (m, > 0);
// `divisions`: cells per side (>= 1). Throws InputError for bad sizes or a mesh too large
// to index with int.
TetMesh makeBoxMesh(const Vec3& origin, const Vec3& size, const std::array<int, 3>& divisions);

}  // namespace sutura::mesh
