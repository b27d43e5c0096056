#pragma once
// Conditions on node positions, declared by constraint components, composed by build()
// into one affine map x = P X + c (AffineMap.h; docs/constraints.md; the paper's operators B
// and C, §3.2 and §5.1).
//
// Conditions (each tagged with the path of the component that declares it):
//   fix(n, p)            f_n = p                                   (0 unknowns)
//   plane(n, normal, d)  normal·f_n = d                            (2 unknowns)
//                        two independent planes: a line            (1 unknown)
//                        three independent planes: a point         (0 unknowns)
//   follow(n, m[], w[])  f_n = Σ_j w_j f_{m_j}, Σ_j w_j = 1        (0 own unknowns)
//                        (knitting, stick). A master may itself be fixed, on planes,
//                        free or following others: its row of P is substituted
//                        (chains resolved by substitution; cycles are an InputError).
// A node with no condition is free: 3 unknowns (its x, y, z).
//
// Unknowns: free node -> its coordinates (X = x, c = 0); plane node -> 2 coordinates in
// an orthonormal basis of the plane (well conditioned: built from the coordinate axis
// least aligned with the normal), origin at the plane's point nearest to the origin;
// line node -> 1 coordinate along the unit direction. Unknowns are numbered in node
// order (node n's unknowns come before node n+1's), so the numbering is deterministic.
//
// Composition and precedence (several conditions on one node):
//   - Every component has a priority, default 0, set by setPrecedence(path, priority)
//     (constraint components expose it as their `priority` field).
//   - Conditions that AGREE are composed whatever their priorities: duplicate fixes at
//     the same point, duplicate or intersecting planes (plane ∩ plane = line, ...), a
//     fixed point that lies on a plane, a follow whose substituted row already satisfies
//     the node's planes/fix (e.g. a knitted node on a cut face whose masters are on the
//     same plane), two follows giving the same row. "Agree" means within tolerance()
//     (length, default 1e-9 m; dimensionless coefficients 1e-9).
//   - When a condition DISAGREES with the conditions already kept on the node (empty
//     intersection: parallel planes with different offsets, a fixed point off a plane,
//     two different fixed points, a follow whose row violates a plane or fix, two
//     different follows), the one of HIGHER priority wins and the lower one is dropped
//     for that node only, with an info message (notes()). Conditions are considered in
//     decreasing priority (declaration order among equal priorities); a follow is
//     weighed against the node's fix/plane conditions after those have been composed
//     among themselves.
//   - EQUAL priorities that disagree: build() throws InputError naming the node (index
//     and rest position when known) and both components, and suggesting to set a
//     priority.
//   - A follow dropped for a node makes that node an ordinary (fixed/plane/free) node;
//     nodes that follow it then substitute its new row.
//
// After build(), residuals(x) evaluates every declared condition at positions x and
// summarises them per component (the numbers to print after a solve).
#include <map>
#include <string>
#include <vector>

#include "framework/base/Error.h"
#include "framework/base/Types.h"
#include "framework/mechanics/AffineMap.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

namespace detail {
struct Subspace;  // what a node's fix/plane conditions leave of space (ConstraintSet.cpp)
}

enum class ConditionKind { Fix, Plane, Follow };
const char* conditionKindName(ConditionKind kind);

// What a node became after build().
enum class NodeStatus { Free, Plane, Line, Fixed, Follow };
const char* nodeStatusName(NodeStatus status);

// One declared condition, as kept for reports.
struct Condition {
  ConditionKind kind = ConditionKind::Fix;
  int node = -1;
  int component = -1;          // index into ConstraintSet::components()
  Vec3 vector = Vec3::Zero();  // Fix: the position (m); Plane: the unit normal
  double offset = 0;           // Plane: d in normal·f = d (m), normalised with the normal
  int firstMaster = 0;         // Follow: range [firstMaster, firstMaster + masterCount) of
  int masterCount = 0;         //   ConstraintSet::masters() / weights()
  bool dropped = false;        // lost against a higher-priority condition on this node
  int droppedBy = -1;          // component index of the winner when dropped
};

struct ComponentResidual {
  std::string component;
  int conditions = 0;      // declared (kept + dropped)
  int nodes = 0;           // distinct nodes with a kept condition
  int dropped = 0;         // conditions dropped by precedence
  double maxResidual = 0;  // m, over kept conditions
  int worstNode = -1;      // node of maxResidual (-1 when none)
};

struct ResidualReport {
  std::vector<double> perCondition;             // m, aligned with ConstraintSet::conditions()
  std::vector<ComponentResidual> perComponent;  // in order of first declaration
  double maxResidual = 0;                       // m, over kept conditions of every component
};

class ConstraintSet {
 public:
  explicit ConstraintSet(int nodeCount);
  // Also keeps the rest positions to name nodes by position in messages.
  explicit ConstraintSet(const TetMesh& rest);

  int nodeCount() const { return nodeCount_; }

  // Priority of a component for conflicts (higher wins); default 0. May be called
  // before or after the component's conditions are added, but before build().
  void setPrecedence(const std::string& component, int priority);
  int precedence(const std::string& component) const;

  // Length tolerance for agreement of conditions (m); default 1e-9.
  void setTolerance(double metres);
  double tolerance() const { return tolerance_; }

  // Declarations. Throw InputError (naming `component`) for a node index out of range,
  // a non-finite value, a zero normal, or follow weights that are empty, of the wrong
  // count, non-finite, not summing to 1 (within 1e-9) or naming the node itself.
  void fix(int node, const Vec3& position, const std::string& component);
  void plane(int node, const Vec3& normal, double offset, const std::string& component);
  void follow(int node, const std::vector<int>& masters, const std::vector<double>& weights,
              const std::string& component);
  // Convenience: fix each node at its position in `positions` (node-major, 3N).
  void fixAt(const std::vector<int>& nodes, const Vector& positions, const std::string& component);
  void planeAll(const std::vector<int>& nodes, const Vec3& normal, double offset,
                const std::string& component);

  // Composes every condition into the affine map (see the precedence rules above).
  // Throws InputError on conflicts of equal priority and follow cycles. May be called
  // again after more declarations (rebuilds from scratch).
  const AffineMap& build();
  bool built() const { return built_; }
  const AffineMap& map() const;  // throws std::logic_error before build()

  // Info messages from build(): dropped conditions, grouped per (loser, winner, kind).
  const std::vector<std::string>& notes() const { return notes_; }

  // Per-node result of build().
  NodeStatus status(int node) const;
  int firstUnknown(int node) const;  // column of the node's first own unknown, -1 if none
  int unknownCount(int node) const;  // 0..3

  const std::vector<Condition>& conditions() const { return conditions_; }
  const std::vector<std::string>& components() const { return components_; }
  const std::vector<int>& masters() const { return masters_; }
  const std::vector<double>& weights() const { return weights_; }

  // Residual of every declared condition at positions x (3N), m: |f - p| for a fix,
  // |n·f - d| for a plane, |f - Σ w f_m| for a follow; and the per-component summary.
  ResidualReport residuals(const Vector& x) const;

 private:
  int componentIndex(const std::string& component);
  void checkNode(int node, const std::string& component, const char* what) const;
  std::string describeNode(int node) const;

  // The steps of build() (ConstraintSet.cpp).
  struct PriorityOrder;
  class DropLog;
  class FollowResolver;
  int priorityOf(const Condition& c) const;
  std::string describeCondition(const Condition& c) const;
  [[noreturn]] void throwConflict(const Condition& a, const Condition& b, const std::string& why) const;
  std::vector<detail::Subspace> composeGeometric(const PriorityOrder& order, DropLog& drops);
  int firstDisagreeing(const std::vector<int>& kept, const Condition& g) const;
  int numberUnknowns(const FollowResolver& follows, const std::vector<detail::Subspace>& space);
  void assembleMap(const FollowResolver& follows, int columns);

  int nodeCount_ = 0;
  Eigen::Matrix3Xd restPoints_;  // empty when unknown
  double tolerance_ = 1e-9;
  std::vector<std::string> components_;
  std::map<std::string, int> componentIds_;
  std::map<std::string, int> priorities_;
  std::vector<Condition> conditions_;
  std::vector<int> masters_;
  std::vector<double> weights_;

  bool built_ = false;
  AffineMap map_;
  std::vector<NodeStatus> status_;
  std::vector<int> firstUnknown_;
  std::vector<unsigned char> unknownCount_;
  std::vector<std::string> notes_;
};

}  // namespace sutura
