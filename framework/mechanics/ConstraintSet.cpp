#include "framework/mechanics/ConstraintSet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace sutura {

const char* conditionKindName(ConditionKind kind) {
  switch (kind) {
    case ConditionKind::Fix:
      return "fix";
    case ConditionKind::Plane:
      return "plane";
    case ConditionKind::Follow:
      return "follow";
  }
  return "?";
}

const char* nodeStatusName(NodeStatus status) {
  switch (status) {
    case NodeStatus::Free:
      return "free";
    case NodeStatus::Plane:
      return "plane";
    case NodeStatus::Line:
      return "line";
    case NodeStatus::Fixed:
      return "fixed";
    case NodeStatus::Follow:
      return "follow";
  }
  return "?";
}

// Affine subspace p0 + span(t[0..dim-1]), t orthonormal.
struct detail::Subspace {
  int dim = 3;
  Vec3 p0 = Vec3::Zero();
  Vec3 t[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
};

namespace {

using detail::Subspace;

constexpr double kCoefficientTolerance = 1e-9;  // dimensionless: weights, basis components
constexpr double kParallelTolerance = 1e-9;  // |projection of a unit normal| below which a plane is parallel

std::string vecText(const Vec3& v) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// Orthonormal basis (t1, t2) of the plane with unit normal n, from the coordinate axis
// least aligned with n: the best-conditioned choice among the axes.
void planeBasis(const Vec3& n, Vec3& t1, Vec3& t2) {
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(n[k]) < std::abs(n[axis])) axis = k;
  const Vec3 e = Vec3::Unit(axis);
  t1 = (e - n.dot(e) * n).normalized();
  t2 = n.cross(t1);
}

// S ∩ condition; false when empty (within tolerance).
bool intersect(const Subspace& s, const Condition& c, double tol, Subspace& out) {
  if (c.kind == ConditionKind::Fix) {
    Vec3 r = c.vector - s.p0;
    for (int i = 0; i < s.dim; ++i) r -= s.t[i].dot(r) * s.t[i];
    if (r.norm() > tol) return false;
    out = Subspace();
    out.dim = 0;
    out.p0 = c.vector;
    return true;
  }
  // Plane n·f = d, n unit.
  const Vec3& n = c.vector;
  double ns[3] = {0, 0, 0};
  double ns2 = 0;
  for (int i = 0; i < s.dim; ++i) {
    ns[i] = n.dot(s.t[i]);
    ns2 += ns[i] * ns[i];
  }
  const double gap = c.offset - n.dot(s.p0);
  if (std::sqrt(ns2) <= kParallelTolerance) {  // S parallel to the plane: inside it or disjoint
    if (std::abs(gap) > tol) return false;
    out = s;
    return true;
  }
  out = Subspace();
  out.p0 = s.p0;
  for (int i = 0; i < s.dim; ++i) out.p0 += gap / ns2 * ns[i] * s.t[i];
  if (s.dim == 3) {
    out.dim = 2;
    out.p0 = s.p0 + gap * n;  // ns = n when S is all of space
    planeBasis(n, out.t[0], out.t[1]);
  } else if (s.dim == 2) {
    out.dim = 1;
    const double len = std::sqrt(ns2);
    out.t[0] = (-ns[1] / len) * s.t[0] + (ns[0] / len) * s.t[1];
    out.t[0].normalize();
  } else {
    out.dim = 0;
  }
  return true;
}

// A row block of P for one node: f_n = Σ_key coef_key X_key + c, key = 3*owner + i.
struct Row {
  std::vector<std::pair<int, Vec3>> terms;  // sorted by key
  Vec3 c = Vec3::Zero();
};

Row rowOfSubspace(int node, const Subspace& s) {
  Row r;
  r.c = s.p0;
  for (int i = 0; i < s.dim; ++i) r.terms.emplace_back(3 * node + i, s.t[i]);
  return r;
}

bool rowSatisfies(const Row& r, const Condition& c, double tol) {
  if (c.kind == ConditionKind::Fix) {
    for (const auto& t : r.terms)
      if (t.second.lpNorm<Eigen::Infinity>() > kCoefficientTolerance) return false;
    return (r.c - c.vector).norm() <= tol;
  }
  for (const auto& t : r.terms)
    if (std::abs(c.vector.dot(t.second)) > kCoefficientTolerance) return false;
  return std::abs(c.vector.dot(r.c) - c.offset) <= tol;
}

bool rowsAgree(const Row& a, const Row& b, double tol) {
  if ((a.c - b.c).norm() > tol) return false;
  size_t i = 0, j = 0;
  while (i < a.terms.size() || j < b.terms.size()) {
    Vec3 d;
    if (j == b.terms.size() || (i < a.terms.size() && a.terms[i].first < b.terms[j].first)) {
      d = a.terms[i++].second;
    } else if (i == a.terms.size() || b.terms[j].first < a.terms[i].first) {
      d = b.terms[j++].second;
    } else {
      d = a.terms[i++].second - b.terms[j++].second;
    }
    if (d.lpNorm<Eigen::Infinity>() > kCoefficientTolerance) return false;
  }
  return true;
}

}  // namespace

ConstraintSet::ConstraintSet(int nodeCount) : nodeCount_(nodeCount) {
  if (nodeCount < 0) throw std::invalid_argument("ConstraintSet: negative node count");
}

ConstraintSet::ConstraintSet(const TetMesh& rest) : nodeCount_(rest.nodeCount()), restPoints_(rest.points) {}

void ConstraintSet::setPrecedence(const std::string& component, int priority) {
  priorities_[component] = priority;
  built_ = false;
}

int ConstraintSet::precedence(const std::string& component) const {
  auto it = priorities_.find(component);
  return it == priorities_.end() ? 0 : it->second;
}

void ConstraintSet::setTolerance(double metres) {
  if (!(metres > 0) || !std::isfinite(metres))
    throw std::invalid_argument("ConstraintSet: tolerance must be positive");
  tolerance_ = metres;
  built_ = false;
}

int ConstraintSet::componentIndex(const std::string& component) {
  auto it = componentIds_.find(component);
  if (it != componentIds_.end()) return it->second;
  const int id = static_cast<int>(components_.size());
  components_.push_back(component);
  componentIds_.emplace(component, id);
  return id;
}

void ConstraintSet::checkNode(int node, const std::string& component, const char* what) const {
  if (node < 0 || node >= nodeCount_)
    throw InputError(std::string(what) + ": node index " + std::to_string(node) + " out of range [0, " +
                         std::to_string(nodeCount_) + ")",
                     {}, component);
}

std::string ConstraintSet::describeNode(int node) const {
  std::string s = "node " + std::to_string(node);
  if (restPoints_.cols() == nodeCount_ && node >= 0 && node < nodeCount_)
    s += " (rest position " + vecText(restPoints_.col(node)) + ")";
  return s;
}

void ConstraintSet::fix(int node, const Vec3& position, const std::string& component) {
  checkNode(node, component, "fixed node");
  if (!position.allFinite())
    throw InputError("fixed position of node " + std::to_string(node) + " is not finite", {}, component);
  Condition c;
  c.kind = ConditionKind::Fix;
  c.node = node;
  c.component = componentIndex(component);
  c.vector = position;
  conditions_.push_back(c);
  built_ = false;
}

void ConstraintSet::plane(int node, const Vec3& normal, double offset, const std::string& component) {
  checkNode(node, component, "plane node");
  const double len = normal.norm();
  if (!normal.allFinite() || !std::isfinite(offset))
    throw InputError("plane of node " + std::to_string(node) + " is not finite", {}, component);
  if (len < 1e-12) throw InputError("plane normal is zero", {}, component);
  Condition c;
  c.kind = ConditionKind::Plane;
  c.node = node;
  c.component = componentIndex(component);
  c.vector = normal / len;
  c.offset = offset / len;
  conditions_.push_back(c);
  built_ = false;
}

void ConstraintSet::follow(int node, const std::vector<int>& masters, const std::vector<double>& weights,
                           const std::string& component) {
  checkNode(node, component, "follower node");
  if (masters.empty())
    throw InputError("follow condition of node " + std::to_string(node) + " has no master", {}, component);
  if (masters.size() != weights.size())
    throw InputError("follow condition of node " + std::to_string(node) + ": " +
                         std::to_string(masters.size()) + " masters but " + std::to_string(weights.size()) +
                         " weights",
                     {}, component);
  // Merge repeated masters so that rows stay small and comparisons exact.
  std::vector<std::pair<int, double>> mw;
  double sum = 0;
  for (size_t j = 0; j < masters.size(); ++j) {
    checkNode(masters[j], component, "master node");
    if (!std::isfinite(weights[j]))
      throw InputError("follow weight of node " + std::to_string(node) + " is not finite", {}, component);
    if (masters[j] == node)
      throw InputError("node " + std::to_string(node) + " cannot follow itself", {}, component);
    mw.emplace_back(masters[j], weights[j]);
    sum += weights[j];
  }
  if (std::abs(sum - 1.0) > 1e-9)
    throw InputError("follow weights of node " + std::to_string(node) + " sum to " + std::to_string(sum) +
                         ", not 1 (barycentric weights expected)",
                     {}, component);
  std::sort(mw.begin(), mw.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Condition c;
  c.kind = ConditionKind::Follow;
  c.node = node;
  c.component = componentIndex(component);
  c.firstMaster = static_cast<int>(masters_.size());
  for (size_t j = 0; j < mw.size(); ++j) {
    if (!masters_.empty() && static_cast<int>(masters_.size()) > c.firstMaster &&
        masters_.back() == mw[j].first) {
      weights_.back() += mw[j].second;
    } else {
      masters_.push_back(mw[j].first);
      weights_.push_back(mw[j].second);
    }
  }
  c.masterCount = static_cast<int>(masters_.size()) - c.firstMaster;
  conditions_.push_back(c);
  built_ = false;
}

void ConstraintSet::fixAt(const std::vector<int>& nodes, const Vector& positions,
                          const std::string& component) {
  if (positions.size() != 3 * static_cast<Eigen::Index>(nodeCount_))
    throw InputError("fixAt: positions have " + std::to_string(positions.size()) + " entries, expected " +
                         std::to_string(3 * nodeCount_),
                     {}, component);
  for (int n : nodes) {
    checkNode(n, component, "fixed node");
    fix(n, positions.segment<3>(3 * n), component);
  }
}

void ConstraintSet::planeAll(const std::vector<int>& nodes, const Vec3& normal, double offset,
                             const std::string& component) {
  for (int n : nodes) plane(n, normal, offset, component);
}

const AffineMap& ConstraintSet::map() const {
  if (!built_) throw std::logic_error("ConstraintSet::map() before build()");
  return map_;
}

NodeStatus ConstraintSet::status(int node) const {
  if (!built_) throw std::logic_error("ConstraintSet::status() before build()");
  return status_.at(node);
}
int ConstraintSet::firstUnknown(int node) const {
  if (!built_) throw std::logic_error("ConstraintSet::firstUnknown() before build()");
  return firstUnknown_.at(node);
}
int ConstraintSet::unknownCount(int node) const {
  if (!built_) throw std::logic_error("ConstraintSet::unknownCount() before build()");
  return unknownCount_.at(node);
}

// ---------------------------------------------------------------------------------------
// build(): the steps, in the order they run.
//   1. PriorityOrder      each node's conditions, highest priority first
//   2. composeGeometric   fix/plane conditions of a node intersected into a Subspace
//   3. FollowResolver     follow conditions substituted in dependency order
//   4. numberUnknowns     columns of X for the nodes that keep own unknowns
//   5. assembleMap        P and c from every node's row
//   6. DropLog::notes     one info line per (loser, winner, kind)
// ---------------------------------------------------------------------------------------

// Conditions per node, in decreasing priority, declaration order among equals: the order
// in which every later step weighs them, so that the result does not depend on how the
// components happened to be listed beyond what the priorities leave open.
struct ConstraintSet::PriorityOrder {
  std::vector<int> start;  // node n's conditions are order[start[n] .. start[n+1])
  std::vector<int> order;  // condition indices

  explicit PriorityOrder(const ConstraintSet& set) {
    const int N = set.nodeCount_;
    const auto& conditions = set.conditions_;
    start.assign(N + 1, 0);
    for (const auto& c : conditions) ++start[c.node + 1];
    for (int n = 0; n < N; ++n) start[n + 1] += start[n];
    order.resize(conditions.size());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < static_cast<int>(conditions.size()); ++i) order[fill[conditions[i].node]++] = i;
    for (int n = 0; n < N; ++n)
      std::stable_sort(order.begin() + start[n], order.begin() + start[n + 1], [&](int a, int b) {
        return set.priorityOf(conditions[a]) > set.priorityOf(conditions[b]);
      });
  }
  int begin(int node) const { return start[node]; }
  int end(int node) const { return start[node + 1]; }
};

// Conditions dropped by precedence, grouped for the notes: (loser component, winner
// component, kind) -> nodes, in the order they were dropped.
class ConstraintSet::DropLog {
 public:
  void drop(Condition& loser, const Condition& winner) {
    loser.dropped = true;
    loser.droppedBy = winner.component;
    groups_[{loser.component, winner.component, static_cast<int>(loser.kind)}].push_back(loser.node);
  }

  // One line per group, naming at most five nodes.
  std::vector<std::string> notes(const ConstraintSet& set) const {
    std::vector<std::string> lines;
    for (const auto& [key, nodes] : groups_) {
      const auto& [loser, winner, kind] = key;
      const std::string& loserName = set.components_[loser];
      const std::string& winnerName = set.components_[winner];
      std::string s = loserName + ": " + conditionKindName(static_cast<ConditionKind>(kind)) +
                      " condition dropped on " + std::to_string(nodes.size()) + " node(s) (";
      for (size_t i = 0; i < nodes.size() && i < 5; ++i) s += (i ? ", " : "") + std::to_string(nodes[i]);
      if (nodes.size() > 5) s += ", ...";
      s += ") where " + winnerName + " (priority " + std::to_string(set.precedence(winnerName)) +
           ") wins over priority " + std::to_string(set.precedence(loserName));
      lines.push_back(s);
    }
    return lines;
  }

 private:
  std::map<std::tuple<int, int, int>, std::vector<int>> groups_;
};

int ConstraintSet::priorityOf(const Condition& c) const { return precedence(components_[c.component]); }

std::string ConstraintSet::describeCondition(const Condition& c) const {
  std::string s = std::string(conditionKindName(c.kind)) + " ";
  if (c.kind == ConditionKind::Fix) {
    s += "at " + vecText(c.vector);
  } else if (c.kind == ConditionKind::Plane) {
    std::ostringstream o;
    o.precision(9);
    o << "n=" << vecText(c.vector) << " d=" << c.offset;
    s += o.str();
  } else {
    s += "of nodes";
    for (int j = 0; j < c.masterCount; ++j) s += " " + std::to_string(masters_[c.firstMaster + j]);
  }
  return s + " from " + components_[c.component] + " (priority " + std::to_string(priorityOf(c)) + ")";
}

// Two conditions of equal priority that disagree: nothing says which should win, so the
// user must (by a priority). Names a's component, since a is the one being added.
void ConstraintSet::throwConflict(const Condition& a, const Condition& b, const std::string& why) const {
  throw InputError("conflicting constraints on " + describeNode(a.node) + ": " + describeCondition(b) +
                       " and " + describeCondition(a) + (why.empty() ? std::string() : " (" + why + ")") +
                       "; give the one that should win a higher priority",
                   {}, components_[a.component], "priority");
}

// Step 2: intersects the fix and plane conditions of every node, in priority order. A
// condition that empties the intersection loses to the first kept condition that makes
// it empty if that one has a higher priority; otherwise the conflict is the user's.
std::vector<Subspace> ConstraintSet::composeGeometric(const PriorityOrder& order, DropLog& drops) {
  std::vector<Subspace> space(nodeCount_);
  for (int n = 0; n < nodeCount_; ++n) {
    std::vector<int> kept;
    Subspace s;
    for (int k = order.begin(n); k < order.end(n); ++k) {
      Condition& g = conditions_[order.order[k]];
      if (g.kind == ConditionKind::Follow) continue;
      Subspace next;
      if (intersect(s, g, tolerance_, next)) {
        s = next;
        kept.push_back(order.order[k]);
        continue;
      }
      const Condition& w = conditions_[firstDisagreeing(kept, g)];
      if (priorityOf(w) > priorityOf(g)) {
        drops.drop(g, w);
      } else {
        throwConflict(g, w,
                      g.kind == ConditionKind::Fix ? "the fixed position is off the other condition"
                                                   : "the planes have no common point with it");
      }
    }
    space[n] = s;
  }
  return space;
}

// The first of the (mutually agreeing) kept conditions after which adding g leaves an
// empty intersection: the one g is in conflict with, named in messages.
int ConstraintSet::firstDisagreeing(const std::vector<int>& kept, const Condition& g) const {
  Subspace partial, tmp;
  for (int idx : kept) {
    if (!intersect(partial, conditions_[idx], tolerance_, tmp)) break;  // cannot happen: kept ones agree
    partial = tmp;
    if (!intersect(partial, g, tolerance_, tmp)) return idx;
  }
  return kept.back();
}

// Step 3: every follow condition replaced by the substituted row of its masters, masters
// first. Iterative, with an explicit stack of the nodes being resolved (a chain of
// follows may be as long as the mesh), the stack giving the cycle's path when a node
// turns up again while it is still being resolved.
//
// For each node, its kept follows are weighed in priority order: the first is checked
// against the node's fix/plane conditions (the higher priority wins; equal and
// disagreeing is a conflict); later ones must give the same row or lose by priority.
class ConstraintSet::FollowResolver {
 public:
  FollowResolver(ConstraintSet& set, const PriorityOrder& order, const std::vector<Subspace>& space,
                 DropLog& drops)
      : set_(set), order_(order), space_(space), drops_(drops) {
    const int N = set.nodeCount_;
    state_.assign(N, State::Unvisited);
    followRow_.resize(N);
    isFollow_.assign(N, 0);
  }

  void resolveAll() {
    for (int n = 0; n < set_.nodeCount_; ++n) resolve(n);
  }

  bool isFollow(int n) const { return isFollow_[n] != 0; }
  // Node n's row of P: its follow row, or the row of its own unknowns.
  Row rowOf(int n) const { return isFollow_[n] ? followRow_[n] : rowOfSubspace(n, space_[n]); }
  // The same without a copy: a follow node's row, or the subspace of a node with its own unknowns.
  const Row& followRow(int n) const { return followRow_[n]; }
  const Subspace& space(int n) const { return space_[n]; }

 private:
  enum class State : char { Unvisited, InProgress, Done };

  // A node being resolved: where it stands in the weighing of its follows.
  struct Frame {
    int node = -1;
    std::vector<int> follows, geometric;  // its kept conditions, in priority order
    size_t next = 0;                      // the follow being weighed
    int master = -1;                      // its next master to substitute; -1 before it starts
    Row row;                              // that follow's row, while it is being substituted
    std::vector<std::pair<int, Vec3>> terms;
    int chosen = -1;  // the follow kept so far
    Row chosenRow;
  };

  void resolve(int root) {
    if (state_[root] == State::Done) return;
    enter(root);
    while (!stack_.empty()) {
      const int pending = advance(stack_.back());
      if (pending >= 0)
        enter(pending);  // a master not yet resolved: it first
      else
        leave();
    }
  }

  void enter(int n) {
    if (state_[n] == State::InProgress) throwCycle(n);
    state_[n] = State::InProgress;
    Frame f;
    f.node = n;
    for (int k = order_.begin(n); k < order_.end(n); ++k) {
      const Condition& c = set_.conditions_[order_.order[k]];
      if (c.dropped) continue;
      (c.kind == ConditionKind::Follow ? f.follows : f.geometric).push_back(order_.order[k]);
    }
    stack_.push_back(std::move(f));
  }

  void leave() {
    Frame& f = stack_.back();
    if (f.chosen >= 0) {
      isFollow_[f.node] = 1;
      followRow_[f.node] = std::move(f.chosenRow);
    }
    state_[f.node] = State::Done;
    stack_.pop_back();
  }

  // Weighs the frame's follows until one needs a master that is not resolved yet (its
  // index is returned) or all are weighed (-1).
  int advance(Frame& fr) {
    while (fr.next < fr.follows.size()) {
      Condition& f = set_.conditions_[fr.follows[fr.next]];
      if (fr.master < 0) {
        if (fr.chosen < 0 && droppedBeforeSubstitution(fr, f)) {
          ++fr.next;
          continue;
        }
        fr.master = 0;
        fr.row = Row();
        fr.terms.clear();
      }
      for (; fr.master < f.masterCount; ++fr.master) {
        const int m = set_.masters_[f.firstMaster + fr.master];
        if (state_[m] != State::Done) return m;
        const double w = set_.weights_[f.firstMaster + fr.master];
        const Row mr = rowOf(m);
        fr.row.c += w * mr.c;
        for (const auto& t : mr.terms) fr.terms.emplace_back(t.first, w * t.second);
      }
      mergeTerms(fr.row, fr.terms);
      weigh(fr, fr.follows[fr.next]);
      fr.master = -1;
      ++fr.next;
    }
    return -1;
  }

  // A node fixed by strictly higher-priority conditions drops its first follow without
  // substituting the masters, so that such a node never takes part in a cycle.
  bool droppedBeforeSubstitution(const Frame& fr, Condition& f) {
    Subspace hi, tmp;
    int firstHi = -1;
    for (int gi : fr.geometric) {
      if (set_.priorityOf(set_.conditions_[gi]) <= set_.priorityOf(f)) break;
      if (firstHi < 0) firstHi = gi;
      intersect(hi, set_.conditions_[gi], set_.tolerance_, tmp);
      hi = tmp;
    }
    if (firstHi < 0 || hi.dim != 0) return false;
    drops_.drop(f, set_.conditions_[firstHi]);
    return true;
  }

  // Sums the masters' terms by unknown (sorted by key), as a row needs them.
  static void mergeTerms(Row& r, std::vector<std::pair<int, Vec3>>& acc) {
    std::sort(acc.begin(), acc.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& t : acc) {
      if (!r.terms.empty() && r.terms.back().first == t.first)
        r.terms.back().second += t.second;
      else
        r.terms.push_back(t);
    }
  }

  // The follow fi's row (fr.row) against what the node already has.
  void weigh(Frame& fr, int fi) {
    Condition& f = set_.conditions_[fi];
    const double tol = set_.tolerance_;
    if (fr.chosen >= 0) {  // a second follow: must give the same row, or lose by priority
      if (rowsAgree(fr.row, fr.chosenRow, tol)) return;
      const Condition& kept = set_.conditions_[fr.chosen];
      if (set_.priorityOf(kept) > set_.priorityOf(f))
        drops_.drop(f, kept);
      else
        set_.throwConflict(f, kept, "the two follow conditions give different positions");
      return;
    }
    std::vector<int> disagree;
    for (int gi : fr.geometric)
      if (!rowSatisfies(fr.row, set_.conditions_[gi], tol)) disagree.push_back(gi);
    int winner = -1;
    for (int gi : disagree) {
      const Condition& g = set_.conditions_[gi];
      if (set_.priorityOf(g) == set_.priorityOf(f))
        set_.throwConflict(f, g, "the followed point does not satisfy it");
      if (set_.priorityOf(g) > set_.priorityOf(f) && winner < 0) winner = gi;
    }
    if (winner >= 0) {
      drops_.drop(f, set_.conditions_[winner]);
      return;
    }
    for (int gi : disagree) drops_.drop(set_.conditions_[gi], f);
    fr.chosen = fi;
    fr.chosenRow = std::move(fr.row);
  }

  // n was met again while still being resolved: the path from its first visit.
  [[noreturn]] void throwCycle(int n) const {
    std::string chain;
    auto it = std::find_if(stack_.begin(), stack_.end(), [n](const Frame& f) { return f.node == n; });
    for (; it != stack_.end(); ++it) chain += std::to_string(it->node) + " -> ";
    chain += std::to_string(n);
    std::string comps;
    for (int k = order_.begin(n); k < order_.end(n); ++k) {
      const Condition& c = set_.conditions_[order_.order[k]];
      if (c.kind == ConditionKind::Follow) comps += " " + set_.components_[c.component];
    }
    throw InputError("follow conditions form a cycle: " + chain + " (declared by" + comps + ")", {},
                     set_.components_[set_.conditions_[order_.order[order_.begin(n)]].component]);
  }

  ConstraintSet& set_;
  const PriorityOrder& order_;
  const std::vector<Subspace>& space_;
  DropLog& drops_;
  std::vector<State> state_;
  std::vector<Row> followRow_;
  std::vector<char> isFollow_;
  std::vector<Frame> stack_;
};

// Step 4: the own unknowns of the nodes that do not follow, numbered in node order, so
// that the numbering depends only on the mesh and the conditions.
int ConstraintSet::numberUnknowns(const FollowResolver& follows, const std::vector<Subspace>& space) {
  const int N = nodeCount_;
  status_.assign(N, NodeStatus::Free);
  firstUnknown_.assign(N, -1);
  unknownCount_.assign(N, 0);
  int columns = 0;
  for (int n = 0; n < N; ++n) {
    if (follows.isFollow(n)) {
      status_[n] = NodeStatus::Follow;
      continue;
    }
    const int dim = space[n].dim;
    status_[n] = dim == 3   ? NodeStatus::Free
                 : dim == 2 ? NodeStatus::Plane
                 : dim == 1 ? NodeStatus::Line
                            : NodeStatus::Fixed;
    unknownCount_[n] = static_cast<unsigned char>(dim);
    if (dim > 0) {
      firstUnknown_[n] = columns;
      columns += dim;
    }
  }
  return columns;
}

// Step 5: P (3N x columns) and c from every node's row, the row's keys turned into
// columns by the numbering. P is written in place in two passes over the nodes (entries per
// column, then the entries): a column's rows come in node order, so they are sorted, and a
// row's keys are distinct, so there is nothing to sum; no triplets, no transposed copy.
void ConstraintSet::assembleMap(const FollowResolver& follows, int columns) {
  const int N = nodeCount_;
  map_.c = Vector::Zero(3 * static_cast<Eigen::Index>(N));
  // f(column, coefficients) for each term of node n's row.
  auto forEachTerm = [&](int n, auto&& f) {
    if (follows.isFollow(n)) {
      for (const auto& t : follows.followRow(n).terms) f(firstUnknown_[t.first / 3] + t.first % 3, t.second);
    } else {
      const Subspace& s = follows.space(n);
      for (int i = 0; i < s.dim; ++i) f(firstUnknown_[n] + i, s.t[i]);
    }
  };
  map_.P = SparseMatrix(3 * static_cast<Eigen::Index>(N), columns);
  SparseMatrix& P = map_.P;
  int* outer = P.outerIndexPtr();
  std::fill(outer, outer + columns + 1, 0);
  for (int n = 0; n < N; ++n)
    forEachTerm(n, [&](int col, const Vec3& coef) {
      for (int k = 0; k < 3; ++k)
        if (coef[k] != 0.0) ++outer[col + 1];
    });
  for (int col = 0; col < columns; ++col) outer[col + 1] += outer[col];
  P.resizeNonZeros(outer[columns]);
  int* rows = P.innerIndexPtr();
  double* values = P.valuePtr();
  std::vector<int> next(outer, outer + columns);
  for (int n = 0; n < N; ++n) {
    map_.c.segment<3>(3 * n) = follows.isFollow(n) ? follows.followRow(n).c : follows.space(n).p0;
    forEachTerm(n, [&](int col, const Vec3& coef) {
      for (int k = 0; k < 3; ++k)
        if (coef[k] != 0.0) {
          rows[next[col]] = 3 * n + k;
          values[next[col]++] = coef[k];
        }
    });
  }
}

const AffineMap& ConstraintSet::build() {
  built_ = false;
  notes_.clear();
  for (auto& c : conditions_) {  // a rebuild weighs every condition afresh
    c.dropped = false;
    c.droppedBy = -1;
  }
  DropLog drops;
  const PriorityOrder order(*this);
  const std::vector<Subspace> space = composeGeometric(order, drops);
  FollowResolver follows(*this, order, space, drops);
  follows.resolveAll();
  const int columns = numberUnknowns(follows, space);
  assembleMap(follows, columns);
  notes_ = drops.notes(*this);
  built_ = true;
  return map_;
}

ResidualReport ConstraintSet::residuals(const Vector& x) const {
  if (x.size() != 3 * static_cast<Eigen::Index>(nodeCount_))
    throw std::invalid_argument("ConstraintSet::residuals: position vector has the wrong size");
  ResidualReport report;
  report.perCondition.resize(conditions_.size());
  report.perComponent.resize(components_.size());
  for (size_t i = 0; i < components_.size(); ++i) report.perComponent[i].component = components_[i];
  std::vector<std::pair<int, int>> keptNodes;
  for (size_t i = 0; i < conditions_.size(); ++i) {
    const Condition& c = conditions_[i];
    const Vec3 f = x.segment<3>(3 * c.node);
    double r = 0;
    if (c.kind == ConditionKind::Fix) {
      r = (f - c.vector).norm();
    } else if (c.kind == ConditionKind::Plane) {
      r = std::abs(c.vector.dot(f) - c.offset);
    } else {
      Vec3 g = Vec3::Zero();
      for (int j = 0; j < c.masterCount; ++j)
        g += weights_[c.firstMaster + j] * x.segment<3>(3 * masters_[c.firstMaster + j]);
      r = (f - g).norm();
    }
    if (!std::isfinite(r)) r = std::numeric_limits<double>::infinity();
    report.perCondition[i] = r;
    ComponentResidual& cr = report.perComponent[c.component];
    ++cr.conditions;
    if (c.dropped) {
      ++cr.dropped;
      continue;
    }
    keptNodes.emplace_back(c.component, c.node);
    if (cr.worstNode < 0 || r > cr.maxResidual) {
      cr.maxResidual = r;
      cr.worstNode = c.node;
    }
    report.maxResidual = std::max(report.maxResidual, r);
  }
  std::sort(keptNodes.begin(), keptNodes.end());
  keptNodes.erase(std::unique(keptNodes.begin(), keptNodes.end()), keptNodes.end());
  for (const auto& kn : keptNodes) ++report.perComponent[kn.first].nodes;
  return report;
}

}  // namespace sutura
