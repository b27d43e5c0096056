#include "framework/mechanics/ReducedSystem.h"

#include "framework/base/Error.h"
#include "framework/base/HugePages.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <queue>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sutura {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}

// Per element of every term: the unknowns it touches (local numbering 0..u-1, in order of
// first appearance along the element's coordinates) and where its Hessian entries go in the
// CSC value array. Only the upper triangle (row <= column) is scattered; the lower triangle
// is copied from it after each assembly (`diagonal`, below), so H is exactly symmetric.
struct ReducedSystem::Plan {
  // How an element's coordinates map to its unknowns.
  enum Kind : unsigned char {
    // Node a's coordinates are unknowns j_a, j_a + 1, j_a + 2 (weight 1), and these three
    // columns have the same rows (a free node): one position per pair of nodes, the 3x3 block
    // at base + q * (column length) + p.
    Blocks,
    // Each coordinate has at most one unknown, weight 1, all distinct (e.g. fixed nodes): one
    // position per pair a <= b of local unknowns (index b(b+1)/2 + a).
    Selection,
    // Anything else (plane and follow nodes: rows of P with several entries or other weights):
    // hr = Tᵀ he T on the element's rows T of P, then one position per pair as for Selection.
    General,
  };
  struct TermPlan {
    const EnergyTerm* term = nullptr;
    int k = 0;                              // nodes per element
    std::vector<int> unknownStart;          // per element: range in `unknowns`
    std::vector<int> unknowns;              // global unknown indices, local order
    std::vector<unsigned char> coordOf;     // the coordinate of each local unknown (Selection)
    std::vector<unsigned char> kind;        // per element
    std::vector<int> general;               // per element: its index among General elements, or -1
    std::vector<int> coordinateStart;       // per coordinate of General elements: range in `entries`
    std::vector<int> entryLocal;            // local unknown index of each entry
    std::vector<double> entryWeight;        // P value of each entry
    std::vector<long long> positionStart;   // per element: range in `positions`
    std::vector<int> positions;             // CSC value indices (see Kind)
    std::vector<std::vector<int>> colours;  // blocks (of kBlockSize consecutive elements) per colour
    std::vector<std::vector<int>> serial;   // one list: the blocks in their order on one thread
    int maxUnknowns = 0;
    // The elements that touch each unknown (CSR), built on the first hessianBlock().
    std::vector<int> elementsOfUnknownStart, elementsOfUnknown;
  };
  std::vector<TermPlan> terms;
  // Position of each column's diagonal entry. The lower triangle is copied from the upper one
  // column by column: the upper entries (i, j), i < j, of column j, met for j = 0, 1, ..., go
  // to the lower entries (j, i) of column i in increasing row j, so a cursor per column
  // (starting below its diagonal) gives their positions: no list of pairs to build or read.
  std::vector<int> diagonal;
  std::vector<int> cursor;  // scratch of the mirror pass
  // The reduced Hessian's pattern (CSC, both triangles, rows sorted): column starts and rows.
  struct Free {
    void operator()(int* p) const { std::free(p); }
  };
  std::vector<int> outer;
  std::unique_ptr<int, Free> inner;
  int nonZeros = 0;
  std::vector<double> constantHessian;  // summed contributions of constant-Hessian terms
  bool constantHessianReady = false;
  bool constantHessianZero = true;  // all of them zero (gravity, or no such term): nothing to add
  int maxElementSize = 0;           // 3k over terms
  int maxUnknowns = 0;
};

namespace {

// Elements are grouped in blocks of consecutive elements (mesh order is roughly spatial
// order, so a block touches few distinct unknowns and its data stays in cache); blocks are
// coloured greedily so that no two blocks of one colour share an unknown. A colour's blocks
// run in parallel, each block's elements in order: every value slot receives its
// contributions in the same order whatever the thread count.
constexpr int kBlockSize = 256;
// Below this many elements a term is assembled on one thread: waking threads costs more
// than the work (and much more on a loaded machine).
constexpr int kParallelElements = 8192;

inline long long triangleIndex(int a, int b) { return static_cast<long long>(b) * (b + 1) / 2 + a; }

// The distinct unknowns of each block (block b's are touched[touchedStart[b] ..
// touchedStart[b + 1]), in order of first appearance.
struct BlockUnknowns {
  std::vector<int> touchedStart, touched;
};

BlockUnknowns blockUnknowns(const ReducedSystem::Plan::TermPlan& t, int unknownCount) {
  const int elements = static_cast<int>(t.unknownStart.size()) - 1;
  const int blocks = (elements + kBlockSize - 1) / kBlockSize;
  BlockUnknowns u;
  u.touchedStart.reserve(blocks + 1);
  u.touchedStart.push_back(0);
  std::vector<int> stamp(unknownCount, -1);
  for (int b = 0; b < blocks; ++b) {
    const int first = t.unknownStart[b * kBlockSize];
    const int last = t.unknownStart[std::min(elements, (b + 1) * kBlockSize)];
    for (int q = first; q < last; ++q) {
      const int j = t.unknowns[q];
      if (stamp[j] != b) {
        stamp[j] = b;
        u.touched.push_back(j);
      }
    }
    u.touchedStart.push_back(static_cast<int>(u.touched.size()));
  }
  return u;
}

// Greedy colouring of the blocks, first-fit in block order. The colours already used around
// each unknown are a 64-bit mask (one linear pass); more than 64 colours, which needs a
// pathological mesh order, falls back to lists.
std::vector<std::vector<int>> colourBlocks(const BlockUnknowns& u, int unknownCount) {
  const int blocks = static_cast<int>(u.touchedStart.size()) - 1;
  std::vector<std::vector<int>> colours;
  std::vector<std::uint64_t> mask(unknownCount, 0);
  bool overflow = false;
  for (int b = 0; b < blocks && !overflow; ++b) {
    std::uint64_t taken = 0;
    for (int q = u.touchedStart[b]; q < u.touchedStart[b + 1]; ++q) taken |= mask[u.touched[q]];
    if (~taken == 0) {
      overflow = true;
      break;
    }
    const int colour = __builtin_ctzll(~taken);
    if (colour == static_cast<int>(colours.size())) colours.emplace_back();
    colours[colour].push_back(b);
    for (int q = u.touchedStart[b]; q < u.touchedStart[b + 1]; ++q)
      mask[u.touched[q]] |= std::uint64_t(1) << colour;
  }
  if (!overflow) return colours;

  colours.clear();
  std::vector<std::vector<int>> coloursOfUnknown(unknownCount);
  std::vector<int> mark;  // mark[c] == b: colour c is taken for block b
  for (int b = 0; b < blocks; ++b) {
    for (int q = u.touchedStart[b]; q < u.touchedStart[b + 1]; ++q)
      for (int c : coloursOfUnknown[u.touched[q]]) mark[c] = b;
    int colour = 0;
    while (colour < static_cast<int>(colours.size()) && mark[colour] == b) ++colour;
    if (colour == static_cast<int>(colours.size())) {
      colours.emplace_back();
      mark.push_back(-1);
    }
    colours[colour].push_back(b);
    for (int q = u.touchedStart[b]; q < u.touchedStart[b + 1]; ++q)
      coloursOfUnknown[u.touched[q]].push_back(colour);
  }
  return colours;
}

// The order of the blocks on one thread: every unknown receives the contributions of the
// blocks touching it in the order the colours give (colour by colour, blocks in increasing
// order within a colour), so the results are the bits of the coloured, parallel order; but
// among the orders that do so, the one closest to block order (always the lowest-numbered
// block whose predecessors are done), so that consecutive blocks share their Hessian value
// lines instead of sweeping the whole value array once per colour. Kahn's algorithm without
// an explicit graph: per unknown, the list of its blocks in colour order and a cursor on the
// next one; a block is ready when it is the next block of each of its unknowns.
std::vector<int> serialOrder(const BlockUnknowns& u, const std::vector<std::vector<int>>& colours,
                             int unknownCount) {
  const int blocks = static_cast<int>(u.touchedStart.size()) - 1;
  std::vector<int> listStart(static_cast<std::size_t>(unknownCount) + 1, 0);
  for (int j : u.touched) ++listStart[j + 1];
  for (int j = 0; j < unknownCount; ++j) listStart[j + 1] += listStart[j];
  std::vector<int> list(u.touched.size());
  std::vector<int> next(listStart.begin(), listStart.end() - 1);  // per unknown: cursor in its list
  for (const std::vector<int>& colour : colours)
    for (int b : colour)
      for (int q = u.touchedStart[b]; q < u.touchedStart[b + 1]; ++q) list[next[u.touched[q]]++] = b;
  std::copy(listStart.begin(), listStart.end() - 1, next.begin());
  std::vector<int> waiting(blocks, 0);  // unknowns of the block whose next block it is not yet
  for (int b = 0; b < blocks; ++b)
    for (int q = u.touchedStart[b]; q < u.touchedStart[b + 1]; ++q)
      if (list[next[u.touched[q]]] != b) ++waiting[b];
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (int b = 0; b < blocks; ++b)
    if (waiting[b] == 0) ready.push(b);
  std::vector<int> order;
  order.reserve(blocks);
  while (!ready.empty()) {
    const int b = ready.top();
    ready.pop();
    order.push_back(b);
    for (int q = u.touchedStart[b]; q < u.touchedStart[b + 1]; ++q) {
      const int j = u.touched[q];
      if (++next[j] < listStart[j + 1] && --waiting[list[next[j]]] == 0) ready.push(list[next[j]]);
    }
  }
  if (static_cast<int>(order.size()) != blocks)
    throw std::logic_error("ReducedSystem: block order incomplete");
  return order;
}

// Prefetches (for writing) the Hessian value lines that Blocks element e scatters into:
// each 3x3 block is three column segments of three rows (the upper triangle of diagonal
// blocks touches the same lines).
inline void prefetchBlocks(const ReducedSystem::Plan::TermPlan& t, int e, const double* hessValues,
                           const int* outer) {
  const int* unknowns = t.unknowns.data() + t.unknownStart[e];
  const int* pos = t.positions.data() + t.positionStart[e];
  for (int B = 0; B < t.k; ++B) {
    const int jB = unknowns[3 * B];
    for (int A = 0; A <= B; ++A) {
      const int jA = unknowns[3 * A];
      const double* base = hessValues + *pos++;
      const int column = jA <= jB ? jB : jA;
      const int stride = outer[column + 1] - outer[column];
      __builtin_prefetch(base, 1);
      __builtin_prefetch(base + stride + 2, 1);
      __builtin_prefetch(base + 2 * stride + 2, 1);
    }
  }
}

// Scatters a Blocks element's gradient and the upper triangle of its Hessian (node a's
// coordinates are unknowns j_a + p: the element arrays scatter by 3x3 blocks). Entry i of the
// element's arrays is at [i S]: S = 1 for one element's arrays, EnergyTerm::kLanes when they
// are one lane of a lane kernel's output.
template <int S>
inline void scatterBlocks(const ReducedSystem::Plan::TermPlan& t, int e, const int* unknowns,
                          const double* ge, const double* he, Vector* g, double* hessValues,
                          const int* outer) {
  const int k = t.k, m = 3 * k;
  if (g)
    for (int a = 0; a < m; ++a) (*g)[unknowns[a]] += ge[a * S];
  if (!hessValues) return;
  const int* pos = t.positions.data() + t.positionStart[e];
  for (int B = 0; B < k; ++B) {
    const int jB = unknowns[3 * B];
    for (int A = 0; A <= B; ++A) {
      const int jA = unknowns[3 * A];
      double* base = hessValues + *pos++;
      const double* block = he + (static_cast<std::size_t>(3 * B) * m + 3 * A) * S;
      if (A == B) {  // the upper triangle of the diagonal block
        const int stride = outer[jB + 1] - outer[jB];
        base[0] += block[0];
        base[stride] += block[m * S];
        base[stride + 1] += block[(m + 1) * S];
        base[2 * stride] += block[2 * m * S];
        base[2 * stride + 1] += block[(2 * m + 1) * S];
        base[2 * stride + 2] += block[(2 * m + 2) * S];
      } else if (jA < jB) {  // rows of A in the columns of B: block(p, q) at q stride + p
        const int stride = outer[jB + 1] - outer[jB];
        for (int q = 0; q < 3; ++q)
          for (int p = 0; p < 3; ++p) base[q * stride + p] += block[(q * m + p) * S];
      } else {  // rows of B in the columns of A: block(p, q) at p stride + q
        const int stride = outer[jA + 1] - outer[jA];
        for (int q = 0; q < 3; ++q)
          for (int p = 0; p < 3; ++p) base[p * stride + q] += block[(q * m + p) * S];
      }
    }
  }
}

}  // namespace

// The setup runs in time linear in the number of element entries (docs/architecture.md,
// "Mechanics"): counting passes and stamp arrays, no per-entry search, little memory.
//   1. per element: its unknowns (a stamp array gives each unknown's local index), its kind,
//      and for General elements its coordinates' rows of P;
//   2. incidence: per unknown j, the (element, local index) pairs that touch it (a counting
//      sort); Blocks elements whose node columns turn out not to share their rows become
//      Selection elements;
//   3. per column j: the distinct rows of the elements touching j (stamp array), sorted (a few
//      dozen per column), the positions of the element pairs' upper entries in it and of
//      its diagonal. A free node's first column whose elements are all Blocks finds and sorts
//      its rows by node (a third of the entries); its second and third columns take its rows
//      and have no pair to place (their Blocks positions are the first column's);
//   4. the blocks of elements: their colours (parallel order) and their serial order (one
//      thread), see serialOrder().
ReducedSystem::ReducedSystem(std::vector<const EnergyTerm*> terms, const AffineMap& map)
    : terms_(std::move(terms)), map_(map), plan_(std::make_unique<Plan>()) {
  const int n = map_.reducedSize();
  const Eigen::SparseMatrix<double, Eigen::RowMajor, int> rows = map_.P;
  Plan& plan = *plan_;

  // 1. Per element: unknowns, kind, rows of P of General elements. One pass over the
  //    element's rows of P finds its unknowns and whether it is a Selection (or Blocks)
  //    element; only General elements (a few: plane and follow nodes) go over their rows
  //    again to record their entries.
  const int* rowStart = rows.outerIndexPtr();
  const int* rowColumn = rows.innerIndexPtr();
  const double* rowValue = rows.valuePtr();
  std::vector<int> localStamp(n, -1), localOf(n, 0);
  int stamp = 0;  // element number over all terms
  constexpr int kMaxUnknowns = 255;
  int local[kMaxUnknowns];
  unsigned char localCoordinate[kMaxUnknowns];
  for (const EnergyTerm* term : terms_) {
    if (!term) throw std::logic_error("ReducedSystem: null energy term");
    Plan::TermPlan t;
    t.term = term;
    t.k = term->nodesPerElement();
    const int m = 3 * t.k;
    if (m > 255) throw std::logic_error("ReducedSystem: element too large");
    const int elements = term->elementCount();
    t.unknownStart.reserve(elements + 1);
    t.unknownStart.push_back(0);
    t.unknowns.reserve(static_cast<std::size_t>(m) * elements);
    t.coordOf.reserve(static_cast<std::size_t>(m) * elements);
    adviseHugePages(t.unknowns.data(), sizeof(int) * t.unknowns.capacity());  // before the first touch
    adviseHugePages(t.coordOf.data(), t.coordOf.capacity());
    t.kind.reserve(elements);
    t.general.reserve(elements);
    t.coordinateStart.push_back(0);
    for (int e = 0; e < elements; ++e, ++stamp) {
      const int* nodes = term->elementNodes(e);
      bool selection = true;
      int u = 0;
      for (int a = 0; a < t.k; ++a)
        for (int d = 0; d < 3; ++d) {
          const int row = 3 * nodes[a] + d;
          const int q0 = rowStart[row], q1 = rowStart[row + 1];
          if (q1 - q0 > 1) selection = false;
          for (int q = q0; q < q1; ++q) {
            const int j = rowColumn[q];
            if (rowValue[q] != 1.0) selection = false;
            if (localStamp[j] == stamp) {
              selection = false;  // an unknown shared by two coordinates
              continue;
            }
            if (u == kMaxUnknowns) throw std::logic_error("ReducedSystem: element with too many unknowns");
            localStamp[j] = stamp;
            localOf[j] = u;
            local[u] = j;
            localCoordinate[u] = static_cast<unsigned char>(3 * a + d);
            ++u;
          }
        }
      const int u0 = static_cast<int>(t.unknowns.size());
      t.unknowns.insert(t.unknowns.end(), local, local + u);
      t.coordOf.insert(t.coordOf.end(), localCoordinate, localCoordinate + u);
      t.unknownStart.push_back(u0 + u);
      t.maxUnknowns = std::max(t.maxUnknowns, u);
      bool blocks = selection && u == m;
      for (int a = 0; blocks && a < t.k; ++a)
        blocks = local[3 * a + 1] == local[3 * a] + 1 && local[3 * a + 2] == local[3 * a] + 2;
      t.kind.push_back(!selection ? Plan::General : blocks ? Plan::Blocks : Plan::Selection);
      if (selection) {
        t.general.push_back(-1);
        continue;
      }
      t.general.push_back(static_cast<int>(t.coordinateStart.size() - 1) / m);
      for (int a = 0; a < t.k; ++a)
        for (int d = 0; d < 3; ++d) {
          const int row = 3 * nodes[a] + d;
          for (int q = rowStart[row]; q < rowStart[row + 1]; ++q) {
            t.entryLocal.push_back(localOf[rowColumn[q]]);
            t.entryWeight.push_back(rowValue[q]);
          }
          t.coordinateStart.push_back(static_cast<int>(t.entryLocal.size()));
        }
    }
    plan.maxElementSize = std::max(plan.maxElementSize, m);
    plan.maxUnknowns = std::max(plan.maxUnknowns, t.maxUnknowns);
    plan.terms.push_back(std::move(t));
  }
  std::vector<int>().swap(localStamp);
  std::vector<int>().swap(localOf);

  // 2. Incidence (counting sort): for unknown j, entries incidenceStart[j] .. [j+1] hold the
  //    element (numbered over all terms) and local index of every element unknown equal to j,
  //    in element order.
  const int termCount = static_cast<int>(plan.terms.size());
  std::vector<int> termStart(termCount + 1, 0);
  for (int ti = 0; ti < termCount; ++ti)
    termStart[ti + 1] = termStart[ti] + static_cast<int>(plan.terms[ti].unknownStart.size()) - 1;
  std::vector<long long> incidenceStart(static_cast<std::size_t>(n) + 1, 0);
  for (const Plan::TermPlan& t : plan.terms)
    for (int j : t.unknowns) ++incidenceStart[j + 1];
  for (int j = 0; j < n; ++j) incidenceStart[j + 1] += incidenceStart[j];
  // Every entry is written by the fill below: allocated without zeroing, huge pages asked for.
  std::unique_ptr<int[]> incidenceElement(new int[incidenceStart[n]]);
  std::unique_ptr<unsigned char[]> incidenceLocal(new unsigned char[incidenceStart[n]]);
  adviseHugePages(incidenceElement.get(), sizeof(int) * incidenceStart[n]);
  adviseHugePages(incidenceLocal.get(), incidenceStart[n]);
  {
    std::vector<long long> fill(incidenceStart.begin(), incidenceStart.end() - 1);
    for (int ti = 0; ti < termCount; ++ti) {
      const Plan::TermPlan& t = plan.terms[ti];
      const int elements = static_cast<int>(t.unknownStart.size()) - 1;
      for (int e = 0; e < elements; ++e)
        for (int q = t.unknownStart[e]; q < t.unknownStart[e + 1]; ++q) {
          const long long slot = fill[t.unknowns[q]]++;
          incidenceElement[slot] = termStart[ti] + e;
          incidenceLocal[slot] = static_cast<unsigned char>(q - t.unknownStart[e]);
        }
    }
  }
  // Unknowns j, j + 1, j + 2 touched by exactly the same elements have the same rows.
  std::vector<unsigned char> sameRows(n, 0);
  for (int j = 0; j + 2 < n; ++j) {
    const long long c = incidenceStart[j + 1] - incidenceStart[j];
    if (incidenceStart[j + 2] - incidenceStart[j + 1] != c ||
        incidenceStart[j + 3] - incidenceStart[j + 2] != c)
      continue;
    const int* e0 = incidenceElement.get() + incidenceStart[j];
    sameRows[j] = std::equal(e0, e0 + c, e0 + c) && std::equal(e0, e0 + c, e0 + 2 * c);
  }
  for (Plan::TermPlan& t : plan.terms) {
    const int elements = static_cast<int>(t.unknownStart.size()) - 1;
    t.positionStart.reserve(elements + 1);
    t.positionStart.push_back(0);
    for (int e = 0; e < elements; ++e) {
      const int u0 = t.unknownStart[e], u = t.unknownStart[e + 1] - u0;
      if (t.kind[e] == Plan::Blocks)
        for (int a = 0; a < t.k; ++a)
          if (!sameRows[t.unknowns[u0 + 3 * a]]) t.kind[e] = Plan::Selection;
      const long long count =
          t.kind[e] == Plan::Blocks ? t.k * (t.k + 1) / 2 : static_cast<long long>(u) * (u + 1) / 2;
      t.positionStart.push_back(t.positionStart.back() + count);
    }
    t.positions.reserve(t.positionStart.back());
    adviseHugePages(t.positions.data(), sizeof(int) * t.positions.capacity());
    t.positions.assign(t.positionStart.back(), -1);
  }

  // 3. The pattern column by column: column j holds every unknown that shares an element
  //    with j. The element pairs get the positions of their upper entries (row <= column).
  // The pattern's arrays are written in place: the inner array is allocated for an upper
  // bound (pages that are never written cost nothing).
  long long bound = 0;
  for (const Plan::TermPlan& t : plan.terms) {
    const int elements = static_cast<int>(t.unknownStart.size()) - 1;
    for (int e = 0; e < elements; ++e) {
      const long long u = t.unknownStart[e + 1] - t.unknownStart[e];
      bound += u * u;
    }
  }
  bound = std::min(bound, static_cast<long long>(n) * n);
  if (bound > std::numeric_limits<int>::max()) throw std::length_error("ReducedSystem: Hessian too large");
  plan.outer.assign(static_cast<std::size_t>(n) + 1, 0);
  plan.inner.reset(static_cast<int*>(std::malloc(sizeof(int) * std::max<long long>(bound, 1))));
  if (!plan.inner) throw std::bad_alloc();
  adviseHugePages(plan.inner.get(), sizeof(int) * static_cast<std::size_t>(bound));
  int* outer = plan.outer.data();
  int* inner = plan.inner.get();
  plan.diagonal.resize(n);
  {
    std::vector<int> rowStamp(n, -1), slotOf(n, 0), column, heads;
    auto element = [&](long long q, int& ti) -> Plan::TermPlan& {
      while (incidenceElement[q] >= termStart[ti + 1]) ++ti;  // entries are in term order
      return plan.terms[ti];
    };
    int reuseUntil = -1;  // columns up to this one have the rows of the previous column
    int skipUntil = -1;   // columns up to this one have no element pair to place (see below)
    for (int j = 0; j < n; ++j) {
      int ti = 0;
      const bool reuse = j <= reuseUntil;
      if (sameRows[j]) reuseUntil = std::max(reuseUntil, j + 2);
      // A node column with the same elements as the next two (sameRows): those columns are the
      // node's second and third unknowns in Blocks elements, whose blocks are placed with the
      // node column's; they only take its rows.
      const bool skip = j <= skipUntil;
      // Column j's elements all Blocks, j the first unknown of its node in each: the rows are
      // whole nodes (triples i, i + 1, i + 2), found and sorted by their first unknowns only.
      bool nodeColumn = !skip;
      for (long long q = incidenceStart[j]; nodeColumn && q < incidenceStart[j + 1]; ++q) {
        const Plan::TermPlan& t = element(q, ti);
        nodeColumn =
            incidenceLocal[q] % 3 == 0 && t.kind[incidenceElement[q] - termStart[ti]] == Plan::Blocks;
      }
      ti = 0;
      if (!reuse) {
        column.clear();
        if (nodeColumn) {
          heads.clear();
          for (long long q = incidenceStart[j]; q < incidenceStart[j + 1]; ++q) {
            const Plan::TermPlan& t = element(q, ti);
            const int e = incidenceElement[q] - termStart[ti];
            const int* unknowns = t.unknowns.data() + t.unknownStart[e];
            for (int a = 0; a < t.k; ++a) {
              const int i = unknowns[3 * a];
              if (rowStamp[i] != j) {
                rowStamp[i] = j;
                heads.push_back(i);
              }
            }
          }
          std::sort(heads.begin(), heads.end());
          for (int i : heads) column.insert(column.end(), {i, i + 1, i + 2});
        } else {
          for (long long q = incidenceStart[j]; q < incidenceStart[j + 1]; ++q) {
            const Plan::TermPlan& t = element(q, ti);
            const int e = incidenceElement[q] - termStart[ti];
            const int* unknowns = t.unknowns.data() + t.unknownStart[e];
            const int u = t.unknownStart[e + 1] - t.unknownStart[e];
            for (int a = 0; a < u; ++a) {
              const int i = unknowns[a];
              if (rowStamp[i] != j) {
                rowStamp[i] = j;
                column.push_back(i);
              }
            }
          }
          std::sort(column.begin(), column.end());
        }
      }
      const int first = outer[j];
      int r = 0;
      for (; r < static_cast<int>(column.size()) && column[r] < j; ++r) {
        const int i = column[r];
        slotOf[i] = first + r;
      }
      slotOf[j] = first + r;  // the diagonal
      plan.diagonal[j] = first + r;
      std::copy(column.begin(), column.end(), inner + first);
      outer[j + 1] = first + static_cast<int>(column.size());
      if (nodeColumn && sameRows[j]) skipUntil = j + 2;
      if (skip) continue;
      ti = 0;
      for (long long q = incidenceStart[j]; q < incidenceStart[j + 1]; ++q) {
        Plan::TermPlan& t = element(q, ti);
        const int e = incidenceElement[q] - termStart[ti], b = incidenceLocal[q];
        const int* unknowns = t.unknowns.data() + t.unknownStart[e];
        const int u = t.unknownStart[e + 1] - t.unknownStart[e];
        int* pos = t.positions.data() + t.positionStart[e];
        if (t.kind[e] == Plan::Blocks) {
          if (b % 3) continue;  // a block's position is that of its first row and column
          for (int a = 0; a < u; a += 3) {
            const int i = unknowns[a];
            const int A = a / 3, B = b / 3;
            if (i < j || a == b) pos[A <= B ? triangleIndex(A, B) : triangleIndex(B, A)] = slotOf[i];
          }
          continue;
        }
        for (int a = 0; a < u; ++a) {
          const int i = unknowns[a];
          if (i < j || a == b) pos[a <= b ? triangleIndex(a, b) : triangleIndex(b, a)] = slotOf[i];
        }
      }
    }
  }
  std::vector<unsigned char>().swap(sameRows);
  std::vector<long long>().swap(incidenceStart);
  incidenceElement.reset();
  incidenceLocal.reset();

  // The inner array keeps its upper-bound allocation: the pages beyond outer[n] were never
  // touched and cost nothing, where a realloc to the exact size copied the whole array (twice
  // the setup at 10k tetrahedra). No value array: the pattern has none, hessian() gives H its own.
  plan.nonZeros = outer[n];
  for (Plan::TermPlan& t : plan.terms) {
    const BlockUnknowns u = blockUnknowns(t, n);
    t.colours = colourBlocks(u, n);
    t.serial.assign(1, serialOrder(u, t.colours, n));
  }
}

ReducedSystem::~ReducedSystem() = default;

SparseMatrix ReducedSystem::hessianPattern() const {
  const int n = size();
  SparseMatrix pattern(n, n);
  pattern.resizeNonZeros(plan_->nonZeros);
  std::copy(plan_->outer.begin(), plan_->outer.end(), pattern.outerIndexPtr());
  std::copy(plan_->inner.get(), plan_->inner.get() + plan_->nonZeros, pattern.innerIndexPtr());
  std::fill(pattern.valuePtr(), pattern.valuePtr() + plan_->nonZeros, 0.0);
  return pattern;
}

int ReducedSystem::size() const { return map_.reducedSize(); }

int ReducedSystem::colourCount() const {
  int count = 0;
  for (const auto& t : plan_->terms) count = std::max<int>(count, t.colours.size());
  return count;
}

// One pass over every element: energy, reduced gradient, reduced Hessian values (each
// optional). Returns false when some element is infeasible.
bool ReducedSystem::assemble(const Vector& X, double* value, Vector* g, double* hessValues, TermFilter filter,
                             const Subset* subset) {
  if (X.size() != size()) throw std::invalid_argument("ReducedSystem: X has the wrong size");
  const Vector x = map_.apply(X);
  Plan& plan = *plan_;
  const int nnz = plan.nonZeros;
  const int* outer = plan.outer.data();
  if (g) g->setZero(size());
  if (hessValues && !subset) std::fill(hessValues, hessValues + nnz, 0.0);

  bool feasible = true;
  double total = 0;

  for (std::size_t ti = 0; ti < plan.terms.size(); ++ti) {
    const Plan::TermPlan& t = plan.terms[ti];
    const int k = t.k, m = 3 * k;
    if (filter == TermFilter::ConstantHessianOnly && !t.term->hasConstantHessian()) continue;
    if (filter == TermFilter::VariableHessianOnly && t.term->hasConstantHessian()) continue;
    const bool wantHessian = hessValues != nullptr;
    const bool projectTerm = wantHessian && ti < projectTerm_.size() && projectTerm_[ti];
    long projected = 0;
    const int elements = static_cast<int>(t.unknownStart.size()) - 1;
    std::vector<double> elementValue(value ? elements : 0, 0.0);
    bool termFeasible = true;
    const bool lanes = t.term->hasLaneKernel();

    // One thread (a small term, or OMP_NUM_THREADS=1): the blocks in their serial order, which
    // gives every value the bits of the coloured order (serialOrder()) with fewer cache misses.
    bool serial = elements < kParallelElements;
#ifdef _OPENMP
    serial = serial || omp_get_max_threads() == 1;
#else
    serial = true;
#endif
    for (const std::vector<int>& colour : serial ? t.serial : t.colours) {
      const int count = static_cast<int>(colour.size());
#pragma omp parallel reduction(&& : termFeasible) reduction(+ : projected) if (!serial && count > 1)
      {
        std::vector<double> xe(m), ge(m), he(wantHessian ? m * m : 0);
        std::vector<double> gr(t.maxUnknowns), hr(wantHessian ? t.maxUnknowns * t.maxUnknowns : 0);
        // A lane kernel's inputs and outputs, interleaved by lane (EnergyTerm::evaluateLanes).
        constexpr int L = EnergyTerm::kLanes;
        std::vector<double> xl(lanes ? L * m : 0), vl(L), gl(lanes ? L * m : 0),
            hl(lanes && wantHessian ? L * m * m : 0);
        bool lanesFeasible = true;
#pragma omp for schedule(dynamic, 1)
        for (int c = 0; c < count; ++c) {
          if (subset && !subset->blocks[ti][colour[c]]) continue;
          const int blockStart = colour[c] * kBlockSize;
          const int blockEnd = std::min(elements, (colour[c] + 1) * kBlockSize);
          const char* wanted = subset ? subset->elements[ti].data() : nullptr;
          for (int e = blockStart; e < blockEnd; ++e) {
            if (wanted) {  // a subset: skip the elements (lane groups) it does not want
              if (!lanes) {
                if (!wanted[e]) continue;
              } else if ((e - blockStart) % L == 0) {
                const int n = std::min(L, blockEnd - e);
                if (std::none_of(wanted + e, wanted + e + n, [](char w) { return w != 0; })) {
                  e += n - 1;
                  continue;
                }
              }
            }
            double v = 0;
            const double* gp = ge.data();  // the element's gradient and Hessian, entry i at [i S]
            const double* hp = he.data();
            bool strided = false;  // S = L (one lane of the lane kernel's output), else S = 1
            if (lanes) {
              const int lane = (e - blockStart) % L;
              if (lane == 0) {
                // The next L elements at once. The scatter waits on the cache lines of the Hessian
                // values (an array far larger than the caches): ask for the next group's while this
                // group's kernel and scatter run (for the first group of a block, its own too).
                const int n = std::min(L, blockEnd - e);
                for (int l = (e == blockStart ? 0 : L); l < std::min(2 * L, blockEnd - e); ++l)
                  if (wantHessian && t.kind[e + l] == Plan::Blocks)
                    prefetchBlocks(t, e + l, hessValues, outer);
                for (int l = 0; l < L; ++l) {  // padding lanes repeat the last element
                  const int* nodes = t.term->elementNodes(e + std::min(l, n - 1));
                  for (int a = 0; a < k; ++a)
                    for (int d = 0; d < 3; ++d) xl[(3 * a + d) * L + l] = x[3 * nodes[a] + d];
                }
                lanesFeasible = t.term->evaluateLanes(e, n, xl.data(), vl.data(),
                                                      (g || wantHessian) ? gl.data() : nullptr,
                                                      wantHessian ? hl.data() : nullptr);
              }
              if (!lanesFeasible) {
                termFeasible = false;
                continue;
              }
              v = vl[lane];
              gp = gl.data() + lane;
              hp = hl.data() + lane;
              strided = true;
            } else {
              if (wantHessian && e + 1 < blockEnd && t.kind[e + 1] == Plan::Blocks)
                prefetchBlocks(t, e + 1, hessValues, outer);  // while this element's kernel runs
              const int* nodes = t.term->elementNodes(e);
              for (int a = 0; a < k; ++a)
                for (int d = 0; d < 3; ++d) xe[3 * a + d] = x[3 * nodes[a] + d];
              if (!t.term->evaluateElement(e, xe.data(), v, (g || wantHessian) ? ge.data() : nullptr,
                                           wantHessian ? he.data() : nullptr)) {
                termFeasible = false;
                continue;
              }
            }
            if (!std::isfinite(v)) {
              termFeasible = false;
              continue;
            }
            if (value) elementValue[e] = v;
            const int kind = t.kind[e];
            if (strided && (kind != Plan::Blocks || projectTerm)) {
              // The paths below read one element's arrays: take this lane's out of the interleaving.
              if (g || wantHessian)
                for (int i = 0; i < m; ++i) ge[i] = gp[i * L];
              if (wantHessian)
                for (int i = 0; i < m * m; ++i) he[i] = hp[i * L];
              if (projectTerm) {  // the projection reads the element's positions too
                const int lane = (e - blockStart) % L;
                for (int i = 0; i < m; ++i) xe[i] = xl[i * L + lane];
              }
              gp = ge.data();
              hp = he.data();
              strided = false;
            }
            if (wantHessian && projectTerm && t.term->projectElementHessian(e, xe.data(), he.data()))
              ++projected;
            const int u0 = t.unknownStart[e], u = t.unknownStart[e + 1] - u0;
            if (u == 0) continue;
            const int* unknowns = t.unknowns.data() + u0;
            if (kind == Plan::Blocks) {
              double* hv = wantHessian ? hessValues : nullptr;
              if (strided)
                scatterBlocks<L>(t, e, unknowns, gp, hp, g, hv, outer);
              else
                scatterBlocks<1>(t, e, unknowns, gp, hp, g, hv, outer);
              continue;
            }
            if (kind == Plan::Selection) {
              const unsigned char* coord = t.coordOf.data() + u0;
              if (g)
                for (int a = 0; a < u; ++a) (*g)[unknowns[a]] += ge[coord[a]];
              if (wantHessian) {
                const int* pos = t.positions.data() + t.positionStart[e];
                for (int b = 0; b < u; ++b) {
                  const double* column = he.data() + static_cast<std::size_t>(coord[b]) * m;
                  for (int a = 0; a <= b; ++a) hessValues[*pos++] += column[coord[a]];
                }
              }
              continue;
            }
            const int* cs = t.coordinateStart.data() + static_cast<std::size_t>(m) * t.general[e];
            if (g) {
              std::fill(gr.begin(), gr.begin() + u, 0.0);
              for (int i = 0; i < m; ++i)
                for (int q = cs[i]; q < cs[i + 1]; ++q) gr[t.entryLocal[q]] += t.entryWeight[q] * ge[i];
              for (int a = 0; a < u; ++a) (*g)[unknowns[a]] += gr[a];
            }
            if (wantHessian) {
              // hr = Tᵀ he T with T the element's rows of P (sparse: mostly one entry per row).
              std::fill(hr.begin(), hr.begin() + u * u, 0.0);
              for (int j = 0; j < m; ++j)
                for (int qj = cs[j]; qj < cs[j + 1]; ++qj) {
                  const int b = t.entryLocal[qj];
                  const double wb = t.entryWeight[qj];
                  const double* column = he.data() + static_cast<std::size_t>(j) * m;
                  for (int i = 0; i < m; ++i) {
                    const double hij = column[i] * wb;
                    if (hij == 0) continue;
                    for (int qi = cs[i]; qi < cs[i + 1]; ++qi)
                      hr[b * u + t.entryLocal[qi]] += t.entryWeight[qi] * hij;
                  }
                }
              const int* pos = t.positions.data() + t.positionStart[e];
              for (int b = 0; b < u; ++b)
                for (int a = 0; a <= b; ++a) hessValues[*pos++] += hr[b * u + a];
            }
          }
        }
      }
    }
    if (wantHessian) projectedElements_ += projected;
    if (!termFeasible) {
      feasible = false;
      if (value) *value = kInfinity;
      return false;
    }
    if (value)
      for (double v : elementValue) total += v;  // in element order: independent of threads
  }

  if (hessValues && !subset) {  // the lower triangle: copies of the upper one, so H is exactly symmetric
    const int n = size();
    const int* inner = plan.inner.get();
    const int* diagonal = plan.diagonal.data();
    plan.cursor.resize(n);
    int* cursor = plan.cursor.data();
    for (int j = 0; j < n; ++j) cursor[j] = diagonal[j] + 1;
    for (int j = 0; j < n; ++j)
      for (int q = outer[j]; q < diagonal[j]; ++q) hessValues[cursor[inner[q]]++] = hessValues[q];
  }
  if (value) *value = feasible ? total : kInfinity;
  return feasible;
}

double ReducedSystem::value(const Vector& X) {
  double v = kInfinity;
  assemble(X, &v, nullptr, nullptr, TermFilter::All);
  return v;
}

bool ReducedSystem::gradient(const Vector& X, Vector& g) {
  return assemble(X, nullptr, &g, nullptr, TermFilter::All);
}

bool ReducedSystem::valueAndGradient(const Vector& X, double& value, Vector& g) {
  return assemble(X, &value, &g, nullptr, TermFilter::All);
}

bool ReducedSystem::hessian(const Vector& X, SparseMatrix& H) {
  Plan& plan = *plan_;
  const int n = size();
  if (H.rows() != n || H.cols() != n || H.nonZeros() != plan.nonZeros || !H.isCompressed()) {
    // The pattern's indices; the values are written by the assembly below.
    H.resize(n, n);
    H.resizeNonZeros(plan.nonZeros);
    adviseHugePages(H.valuePtr(), sizeof(double) * plan.nonZeros);  // before the first touch
    adviseHugePages(H.innerIndexPtr(), sizeof(int) * plan.nonZeros);
    std::copy(plan.outer.begin(), plan.outer.end(), H.outerIndexPtr());
    std::copy(plan.inner.get(), plan.inner.get() + plan.nonZeros, H.innerIndexPtr());
  }
  if (!plan.constantHessianReady &&
      std::none_of(terms_.begin(), terms_.end(), [](const EnergyTerm* t) { return t->hasConstantHessian(); }))
    plan.constantHessianReady = true;  // no such term: constantHessianZero stays true
  if (!plan.constantHessianReady) {
    // Constant-Hessian terms (gravity: zero; quadratic terms) are assembled once.
    plan.constantHessian.assign(plan.nonZeros, 0.0);
    if (!assemble(X, nullptr, nullptr, plan.constantHessian.data(), TermFilter::ConstantHessianOnly))
      return false;
    plan.constantHessianReady = true;
    plan.constantHessianZero = std::all_of(plan.constantHessian.begin(), plan.constantHessian.end(),
                                           [](double v) { return v == 0; });
    if (plan.constantHessianZero) std::vector<double>().swap(plan.constantHessian);
  }
  projectedElements_ = 0;
  if (!assemble(X, nullptr, nullptr, H.valuePtr(), TermFilter::VariableHessianOnly)) return false;
  if (plan.constantHessianZero) return true;
  const int nnz = plan.nonZeros;
  double* values = H.valuePtr();
  for (int q = 0; q < nnz; ++q) values[q] += plan.constantHessian[q];
  return true;
}

bool ReducedSystem::hessianBlock(const Vector& X, const std::vector<int>& unknowns, SparseMatrix& H) {
  Plan& plan = *plan_;
  if (H.rows() != size() || H.nonZeros() != plan.nonZeros || !plan.constantHessianReady) return hessian(X, H);
  // The elements that touch the block: every element that adds to an entry whose row and
  // column are both in it.
  const int n = size();
  Subset subset;
  subset.elements.resize(plan.terms.size());
  subset.blocks.resize(plan.terms.size());
  for (std::size_t ti = 0; ti < plan.terms.size(); ++ti) {
    Plan::TermPlan& t = plan.terms[ti];
    const int elements = static_cast<int>(t.unknownStart.size()) - 1;
    if (t.elementsOfUnknownStart.empty()) {  // counting sort of (unknown, element) by unknown
      t.elementsOfUnknownStart.assign(n + 1, 0);
      for (int u : t.unknowns) ++t.elementsOfUnknownStart[u + 1];
      for (int u = 0; u < n; ++u) t.elementsOfUnknownStart[u + 1] += t.elementsOfUnknownStart[u];
      t.elementsOfUnknown.resize(t.unknowns.size());
      std::vector<int> next(t.elementsOfUnknownStart.begin(), t.elementsOfUnknownStart.end() - 1);
      for (int e = 0; e < elements; ++e)
        for (int q = t.unknownStart[e]; q < t.unknownStart[e + 1]; ++q)
          t.elementsOfUnknown[next[t.unknowns[q]]++] = e;
    }
    subset.elements[ti].assign(elements, 0);
    subset.blocks[ti].assign((elements + kBlockSize - 1) / kBlockSize, 0);
    for (int u : unknowns)
      for (int q = t.elementsOfUnknownStart[u]; q < t.elementsOfUnknownStart[u + 1]; ++q) {
        const int e = t.elementsOfUnknown[q];
        subset.elements[ti][e] = 1;
        subset.blocks[ti][e / kBlockSize] = 1;
      }
  }
  double* values = H.valuePtr();
  const int* diagonal = plan.diagonal.data();
  for (int j : unknowns)  // the upper triangle of the block's columns, diagonal included
    for (int q = plan.outer[j]; q <= diagonal[j]; ++q) values[q] = 0;
  projectedElements_ = 0;
  if (!assemble(X, nullptr, nullptr, values, TermFilter::VariableHessianOnly, &subset)) return false;
  if (!plan.constantHessianZero)
    for (int j : unknowns)
      for (int q = plan.outer[j]; q <= diagonal[j]; ++q) values[q] += plan.constantHessian[q];
  return true;
}

bool ReducedSystem::setHessianProjection(bool project, const std::vector<std::string>& terms) {
  projectTerm_.assign(terms_.size(), 0);
  if (!project) return true;
  // A label that names no term would silently project nothing: refused, with the labels there are.
  for (const std::string& wanted : terms)
    if (std::none_of(terms_.begin(), terms_.end(),
                     [&](const EnergyTerm* t) { return t->label() == wanted; })) {
      std::string known;
      for (const EnergyTerm* t : terms_) known += (known.empty() ? "" : ", ") + t->label();
      throw InputError("no energy term of this stage is labelled '" + wanted + "' (its terms: " + known + ")",
                       {}, {}, "projectedTerms");
    }
  for (std::size_t i = 0; i < terms_.size(); ++i)
    projectTerm_[i] =
        terms.empty() || std::find(terms.begin(), terms.end(), terms_[i]->label()) != terms.end();
  return true;
}

double ReducedSystem::minJacobian(const Vector& X) {
  const Vector x = map_.apply(X);
  double smallest = kInfinity;
  for (int i = 0; i < static_cast<int>(terms_.size()); ++i) {
    const std::vector<double> j = elementJacobians(i, x);
    for (double v : j) smallest = std::min(smallest, v);
  }
  return smallest;
}

std::vector<double> ReducedSystem::termEnergies(const Vector& x) const {
  std::vector<double> energies;
  for (int i = 0; i < static_cast<int>(terms_.size()); ++i) {
    const std::vector<double> e = elementEnergies(i, x);
    double sum = 0;
    for (double v : e) sum += v;
    energies.push_back(sum);
  }
  return energies;
}

namespace {

// f(term, e, xe) for every element of a term, at full positions x; in parallel.
template <class PerElement>
std::vector<double> perElement(const EnergyTerm& t, const Vector& x, PerElement f) {
  const int k = t.nodesPerElement(), elements = t.elementCount();
  std::vector<double> out(elements);
#pragma omp parallel if (elements >= kParallelElements)
  {
    std::vector<double> xe(3 * k);
#pragma omp for schedule(static)
    for (int e = 0; e < elements; ++e) {
      const int* nodes = t.elementNodes(e);
      for (int a = 0; a < k; ++a)
        for (int d = 0; d < 3; ++d) xe[3 * a + d] = x[3 * nodes[a] + d];
      out[e] = f(e, xe.data());
    }
  }
  return out;
}

}  // namespace

std::vector<double> ReducedSystem::elementEnergies(int term, const Vector& x) const {
  const EnergyTerm& t = *terms_.at(term);
  return perElement(t, x, [&](int e, const double* xe) {
    double v = 0;
    const bool ok = t.evaluateElement(e, xe, v, nullptr, nullptr);
    return ok && std::isfinite(v) ? v : kInfinity;
  });
}

std::vector<double> ReducedSystem::elementJacobians(int term, const Vector& x) const {
  const EnergyTerm& t = *terms_.at(term);
  return perElement(t, x, [&](int e, const double* xe) { return t.elementJacobian(e, xe); });
}

}  // namespace sutura
