#pragma once
// The displacement of a solved configuration of one mesh, carried over to another mesh of
// the same body (usually a finer one): at each rest node of the target, the source's
// displacement from its own rest shape, interpolated linearly in the source tetrahedron
// that holds the node (TetLocator). A target node just outside the source mesh (a finer
// mesh's boundary node outside a coarser polyhedron) gets the displacement extrapolated
// linearly from the tetrahedron it is least outside of. What grid sequencing starts a fine
// stage from.
#include <string>

#include "framework/mechanics/TetMesh.h"

namespace sutura::mesh {

struct TransferReport {
  double sourceVolume = 0, targetVolume = 0;  // rest volumes, m^3
  int outsideNodes = 0;                       // target nodes outside the source mesh (extrapolated)
  double worstOutside = 0;                    // their largest -min barycentric coordinate
  int worstNode = -1;                         // where it occurs
};

// Target positions (3N, node-major): target rest + interpolated source displacement.
// `sourcePositions` are the source's solved positions (3 per source node).
Vector transferDisplacement(const TetMesh& sourceRest, const Vector& sourcePositions,
                            const TetMesh& targetRest, TransferReport& report);

// How far outside the source a target node may lie, as -min barycentric coordinate in the
// nearest source tetrahedron: one tetrahedron's height over the face it is outside of. Breast
// meshes of resolutions 13 and 25 (and their sutured shapes) stay within 0.11, and 5 and 10,
// whose flat tetrahedra at the pole are thin, within 0.3; a node further out means another
// body or other units.
constexpr double kDefaultMaxOutside = 1.0;

// "" when every target node is within maxOutside; otherwise why the transfer is refused,
// naming the node, its position and `sourceName`.
std::string transferProblem(const TransferReport& report, const TetMesh& targetRest,
                            const std::string& sourceName, double maxOutside);
// "" when the two rest volumes agree within a quarter; otherwise a warning that the source
// may be another body (a larger one holds every target node, so the outside test cannot tell).
std::string transferVolumeWarning(const TransferReport& report, const std::string& sourceName);
// One line for the log: where the guess comes from and how many nodes were extrapolated.
std::string transferNote(const TransferReport& report, const TetMesh& targetRest,
                         const std::string& sourceName);

}  // namespace sutura::mesh
