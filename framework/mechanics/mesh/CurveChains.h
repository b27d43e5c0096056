#pragma once
// Curves as ordered chains of edges. Files list a curve's edges in any order and
// orientation; knitting and arc-length computations need them head to tail.
#include <optional>
#include <vector>

#include "framework/mechanics/TetMesh.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"

namespace sutura::mesh {

struct CurveChain {
  std::vector<int> nodes;  // in order; for a closed chain the first node is not repeated at the end
  bool closed = false;
};

// Splits edges into chains ordered head to tail. Each chain runs in the direction most of
// its input edges agree with (ties: the direction of its first input edge); chains come in
// the order of their first input edge. Nothing when the edges do not form simple chains
// (a node with three or more edges, a repeated edge, an edge from a node to itself).
std::optional<std::vector<CurveChain>> orderIntoChains(const std::vector<Edge>& edges);

// The chains' edges concatenated (each edge oriented along its chain); the input unchanged
// when it does not form simple chains.
std::vector<Edge> orderedEdges(const std::vector<Edge>& edges);

// The node sequence of a curve region that is a single chain (open or closed). Throws
// MeshError naming the region when it is empty, branches or has several pieces.
CurveChain singleChain(const Region& curve);

// Cumulative arc length at each node of the chain (0 at the first node; a closed chain
// gets one more entry, the full length back at the first node).
std::vector<double> arcLengths(const TetMesh& mesh, const CurveChain& chain);

}  // namespace sutura::mesh
