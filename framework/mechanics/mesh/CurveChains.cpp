#include "framework/mechanics/mesh/CurveChains.h"

#include <algorithm>
#include <set>
#include <unordered_map>

#include "framework/base/Error.h"

namespace sutura::mesh {

std::optional<std::vector<CurveChain>> orderIntoChains(const std::vector<Edge>& edges) {
  std::unordered_map<int, std::vector<int>> incident;  // node -> edge indices
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
    const auto [a, b] = edges[e];
    if (a == b) return std::nullopt;
    if (!seen.insert({std::min(a, b), std::max(a, b)}).second) return std::nullopt;
    incident[a].push_back(e);
    incident[b].push_back(e);
  }
  for (const auto& [node, list] : incident)
    if (list.size() > 2) return std::nullopt;

  std::vector<char> used(edges.size(), 0);
  std::vector<CurveChain> chains;
  for (int first = 0; first < static_cast<int>(edges.size()); ++first) {
    if (used[first]) continue;
    // Walk from the first edge forward and backward to collect the whole chain.
    std::vector<int> chainEdges;
    auto walk = [&](int startNode, int viaEdge,
                    std::vector<int>& nodesOut) -> bool {  // returns true if it came back around
      int node = startNode, edge = viaEdge;
      while (true) {
        const auto& list = incident[node];
        int next = -1;
        for (int e : list)
          if (e != edge && !used[e]) next = e;
        if (next < 0) {
          for (int e : list)
            if (e != edge && e == first) return true;  // closed the loop
          return false;
        }
        used[next] = 1;
        chainEdges.push_back(next);
        node = edges[next][0] == node ? edges[next][1] : edges[next][0];
        edge = next;
        nodesOut.push_back(node);
      }
    };
    chainEdges.push_back(first);
    used[first] = 1;
    std::vector<int> forward{edges[first][0], edges[first][1]};
    CurveChain chain;
    chain.closed = walk(edges[first][1], first, forward);
    if (chain.closed) {
      forward.pop_back();  // the walk ended back on the start node
      chain.nodes = forward;
    } else {
      std::vector<int> backward;
      walk(edges[first][0], first, backward);
      chain.nodes.assign(backward.rbegin(), backward.rend());
      chain.nodes.insert(chain.nodes.end(), forward.begin(), forward.end());
    }
    // Direction: the one most input edges agree with; ties keep the first edge's direction.
    std::set<std::pair<int, int>> directed;
    const int n = static_cast<int>(chain.nodes.size());
    const int segments = chain.closed ? n : n - 1;
    for (int i = 0; i < segments; ++i) directed.insert({chain.nodes[i], chain.nodes[(i + 1) % n]});
    int agree = 0, disagree = 0;
    for (int e : chainEdges) {
      if (directed.count({edges[e][0], edges[e][1]}))
        ++agree;
      else if (directed.count({edges[e][1], edges[e][0]}))
        ++disagree;
    }
    if (disagree > agree) {
      if (chain.closed)
        std::reverse(chain.nodes.begin() + 1, chain.nodes.end());  // keep the start node
      else
        std::reverse(chain.nodes.begin(), chain.nodes.end());
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

std::vector<Edge> orderedEdges(const std::vector<Edge>& edges) {
  auto chains = orderIntoChains(edges);
  if (!chains) return edges;
  std::vector<Edge> out;
  out.reserve(edges.size());
  for (const auto& c : *chains) {
    const int n = static_cast<int>(c.nodes.size());
    for (int i = 0; i + 1 < n; ++i) out.push_back({c.nodes[i], c.nodes[i + 1]});
    if (c.closed) out.push_back({c.nodes[n - 1], c.nodes[0]});
  }
  return out;
}

CurveChain singleChain(const Region& curve) {
  if (curve.edges.empty()) throw MeshError("curve region '" + curve.name + "' has no edges");
  auto chains = orderIntoChains(curve.edges);
  if (!chains)
    throw MeshError("curve region '" + curve.name +
                    "' is not a simple chain (a node has three or more edges, or an edge repeats)");
  if (chains->size() != 1)
    throw MeshError("curve region '" + curve.name + "' has " + std::to_string(chains->size()) +
                    " separate pieces; one chain expected");
  return chains->front();
}

std::vector<double> arcLengths(const TetMesh& mesh, const CurveChain& chain) {
  std::vector<double> s{0.0};
  const int n = static_cast<int>(chain.nodes.size());
  const int segments = chain.closed ? n : n - 1;
  for (int i = 0; i < segments; ++i)
    s.push_back(s.back() +
                (mesh.points.col(chain.nodes[i]) - mesh.points.col(chain.nodes[(i + 1) % n])).norm());
  return s;
}

}  // namespace sutura::mesh
