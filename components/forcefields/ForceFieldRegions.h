#pragma once
// What force-field components check once, so that their energy terms need not: the mesh
// region a term acts on (a wrong name or kind is an error of the component's `region`
// field that lists what the mesh offers), and the rest elements of the stage (an inverted
// or degenerate one is a MeshError of the component). The terms (NeoHookean.h, ...) take
// the selected elements and only assert.
#include <array>
#include <string>
#include <vector>

#include "framework/core/Component.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

// Tetrahedron indices of the Volume region named by `region`, or of every tetrahedron
// when it is empty. Fails (field `region` of `owner`) when the region is missing, of
// another kind, or empty.
std::vector<int> selectTetrahedra(const Component& owner, const TetMesh& mesh,
                                  const Data<std::string>& region);

// Triangles (node triples) of the Surface region named by `region`, which must exist and
// be non-empty.
std::vector<std::array<int, 3>> selectTriangles(const Component& owner, const TetMesh& mesh,
                                                const Data<std::string>& region);

// Every tetrahedron of `tets` has a positive, finite rest volume in `rest`: else a
// MeshError of `owner` naming the tetrahedron.
void requirePositiveVolumes(const Component& owner, const TetMesh& rest, const std::vector<int>& tets);

// Every triangle has a rest area above round-off of its edge lengths: else a MeshError of
// `owner` (field `region`) naming the triangle.
void requirePositiveAreas(const Component& owner, const TetMesh& rest,
                          const std::vector<std::array<int, 3>>& triangles, const Data<std::string>& region);

// Every triangle of the Surface region `region` is a boundary face of the volume mesh (a
// face of exactly one tetrahedron), unless `allowInterior` is true: else an error of field
// `region` that says how many are not and where the first one is.
void requireBoundaryTriangles(const Component& owner, const TetMesh& mesh, const Data<std::string>& region,
                              const Data<bool>& allowInterior);

}  // namespace sutura
