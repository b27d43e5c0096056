#include "framework/mechanics/mesh/CurveChains.h"

#include <algorithm>
#include <set>
#include <unordered_map>

#include "framework/base/Error.h"

namespace sutura::mesh {

namespace {

using Incidence = std::unordered_map<int, std::vector<int>>;  // node -> edge indices

// The edges at each node; nothing when the edges are not simple chains (an edge from a
// node to itself, a repeated edge, a node with three or more edges).
std::optional<Incidence> incidentEdges(const std::vector<Edge>& edges) {
  Incidence incident;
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
  return incident;
}

// Collects chains one at a time, marking the edges it has taken.
class ChainTracer {
 public:
  ChainTracer(const std::vector<Edge>& edges, const Incidence& incident)
      : edges_(edges), incident_(incident), used_(edges.size(), 0) {}

  bool used(int edge) const { return used_[edge] != 0; }

  // The whole chain through edge `first` (not yet used), in the direction of `first`;
  // `chainEdges` gets the chain's edges.
  CurveChain trace(int first, std::vector<int>& chainEdges) {
    chainEdges.assign(1, first);
    used_[first] = 1;
    std::vector<int> forward{edges_[first][0], edges_[first][1]};
    CurveChain chain;
    chain.closed = walk(first, edges_[first][1], first, forward, chainEdges);
    if (chain.closed) {
      forward.pop_back();  // the walk ended back on the start node
      chain.nodes = forward;
    } else {
      std::vector<int> backward;
      walk(first, edges_[first][0], first, backward, chainEdges);
      chain.nodes.assign(backward.rbegin(), backward.rend());
      chain.nodes.insert(chain.nodes.end(), forward.begin(), forward.end());
    }
    return chain;
  }

 private:
  // Walks from `startNode`, arrived at through `viaEdge`, along unused edges, appending
  // the nodes reached to `nodesOut`; true when it came back around to edge `first`.
  bool walk(int first, int startNode, int viaEdge, std::vector<int>& nodesOut, std::vector<int>& chainEdges) {
    int node = startNode, edge = viaEdge;
    while (true) {
      const std::vector<int>& list = incident_.at(node);
      int next = -1;
      for (int e : list)
        if (e != edge && !used_[e]) next = e;
      if (next < 0) {
        for (int e : list)
          if (e != edge && e == first) return true;  // closed the loop
        return false;
      }
      used_[next] = 1;
      chainEdges.push_back(next);
      node = edges_[next][0] == node ? edges_[next][1] : edges_[next][0];
      edge = next;
      nodesOut.push_back(node);
    }
  }

  const std::vector<Edge>& edges_;
  const Incidence& incident_;
  std::vector<char> used_;
};

// Direction: the one most input edges agree with; ties keep the first edge's direction.
void orientByMajority(CurveChain& chain, const std::vector<int>& chainEdges, const std::vector<Edge>& edges) {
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
}

}  // namespace

std::optional<std::vector<CurveChain>> orderIntoChains(const std::vector<Edge>& edges) {
  const std::optional<Incidence> incident = incidentEdges(edges);
  if (!incident) return std::nullopt;
  ChainTracer tracer(edges, *incident);
  std::vector<CurveChain> chains;
  std::vector<int> chainEdges;
  for (int first = 0; first < static_cast<int>(edges.size()); ++first) {
    if (tracer.used(first)) continue;
    CurveChain chain = tracer.trace(first, chainEdges);
    orientByMajority(chain, chainEdges, edges);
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
