#pragma once
// Region selection and parameter checks shared by the force fields: an energy term names
// the mesh region it acts on; a wrong name or kind is an input error that lists what the
// mesh offers, so the user can fix the scene without reading code.
#include <array>
#include <string>
#include <vector>

#include "framework/mechanics/TetMesh.h"

namespace sutura {

// The region `name` of `mesh`, which must be of `kind`. Throws InputError (field
// `field` of component `component`) naming the region and listing the known regions
// (with their kinds) when it is missing or of another kind.
const Region& requireRegion(const TetMesh& mesh, const std::string& name, RegionKind kind,
                            const std::string& component, const std::string& field = "region");

// Tetrahedron indices of a Volume region, or of every tetrahedron when `name` is empty.
std::vector<int> selectTetrahedra(const TetMesh& mesh, const std::string& name, const std::string& component);

// Triangles of a Surface region (node triples); the region must exist and be non-empty.
std::vector<std::array<int, 3>> selectTriangles(const TetMesh& mesh, const std::string& name,
                                                const std::string& component);

// Parameter checks: throw InputError naming `component` and `field` with the value
// received. Non-finite values are rejected by all of them.
void requirePositive(double value, const std::string& component, const std::string& field);
void requireNonNegative(double value, const std::string& component, const std::string& field);
void requireFinite(double value, const std::string& component, const std::string& field);

}  // namespace sutura
