#include "framework/mechanics/ReducedSystem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sutura {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}

// Per element of every term: the unknowns it touches (local numbering 0..u-1), for each of
// its 3k coordinates the (local unknown, weight) pairs of its row of P, and the positions
// in the CSC value array of every (row a, column b) pair of local unknowns.
struct ReducedSystem::Plan {
  struct TermPlan {
    const EnergyTerm* term = nullptr;
    int k = 0;                              // nodes per element
    std::vector<int> unknownStart;          // per element: range in `unknowns`
    std::vector<int> unknowns;              // global unknown indices, sorted per element
    std::vector<int> coordinateStart;       // per element coordinate (3k per element): range in `entries`
    std::vector<int> entryLocal;            // local unknown index of each entry
    std::vector<double> entryWeight;        // P value of each entry
    std::vector<int> positionStart;         // per element: range in `positions` (u*u)
    std::vector<int> positions;             // CSC value index of (a, b), column-major in (a, b)
    std::vector<std::vector<int>> colours;  // blocks (of kBlockSize consecutive elements) per colour
    int maxUnknowns = 0;
  };
  std::vector<TermPlan> terms;
  std::vector<double> constantHessian;  // summed contributions of constant-Hessian terms
  bool constantHessianReady = false;
  int maxElementSize = 0;  // 3k over terms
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

std::vector<std::vector<int>> colourBlocks(const ReducedSystem::Plan::TermPlan& t, int unknownCount) {
  const int elements = static_cast<int>(t.unknownStart.size()) - 1;
  const int blocks = (elements + kBlockSize - 1) / kBlockSize;
  std::vector<std::vector<int>> coloursOfUnknown(unknownCount);
  std::vector<std::vector<int>> colours;
  std::vector<int> mark;  // mark[c] == b: colour c is taken for block b
  std::vector<int> touched;
  for (int b = 0; b < blocks; ++b) {
    const int first = t.unknownStart[b * kBlockSize];
    const int last = t.unknownStart[std::min(elements, (b + 1) * kBlockSize)];
    touched.assign(t.unknowns.begin() + first, t.unknowns.begin() + last);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (int j : touched)
      for (int c : coloursOfUnknown[j]) mark[c] = b;
    int colour = 0;
    while (colour < static_cast<int>(colours.size()) && mark[colour] == b) ++colour;
    if (colour == static_cast<int>(colours.size())) {
      colours.emplace_back();
      mark.push_back(-1);
    }
    colours[colour].push_back(b);
    for (int j : touched) coloursOfUnknown[j].push_back(colour);
  }
  return colours;
}

}  // namespace

ReducedSystem::ReducedSystem(std::vector<const EnergyTerm*> terms, const AffineMap& map)
    : terms_(std::move(terms)), map_(map), plan_(std::make_unique<Plan>()) {
  const int n = map_.reducedSize();
  const Eigen::SparseMatrix<double, Eigen::RowMajor, int> rows = map_.P;
  Plan& plan = *plan_;

  // Column adjacency of the reduced Hessian, gathered per element.
  std::vector<std::vector<int>> adjacency(n);
  for (const EnergyTerm* term : terms_) {
    if (!term) throw std::logic_error("ReducedSystem: null energy term");
    Plan::TermPlan t;
    t.term = term;
    t.k = term->nodesPerElement();
    const int elements = term->elementCount();
    t.unknownStart.reserve(elements + 1);
    t.unknownStart.push_back(0);
    t.coordinateStart.reserve(3 * t.k * elements + 1);
    t.coordinateStart.push_back(0);
    std::vector<int> local;
    for (int e = 0; e < elements; ++e) {
      const int* nodes = term->elementNodes(e);
      local.clear();
      for (int a = 0; a < t.k; ++a)
        for (int d = 0; d < 3; ++d)
          for (decltype(rows)::InnerIterator it(rows, 3 * nodes[a] + d); it; ++it) local.push_back(it.col());
      std::sort(local.begin(), local.end());
      local.erase(std::unique(local.begin(), local.end()), local.end());
      t.unknowns.insert(t.unknowns.end(), local.begin(), local.end());
      t.unknownStart.push_back(static_cast<int>(t.unknowns.size()));
      t.maxUnknowns = std::max<int>(t.maxUnknowns, local.size());
      for (int a = 0; a < t.k; ++a)
        for (int d = 0; d < 3; ++d) {
          for (decltype(rows)::InnerIterator it(rows, 3 * nodes[a] + d); it; ++it) {
            t.entryLocal.push_back(
                static_cast<int>(std::lower_bound(local.begin(), local.end(), it.col()) - local.begin()));
            t.entryWeight.push_back(it.value());
          }
          t.coordinateStart.push_back(static_cast<int>(t.entryLocal.size()));
        }
      for (int b : local) adjacency[b].insert(adjacency[b].end(), local.begin(), local.end());
      // Keep the temporary lists short on large meshes.
      if ((e & 1023) == 1023)
        for (int b : local) {
          auto& column = adjacency[b];
          if (column.size() > 256) {
            std::sort(column.begin(), column.end());
            column.erase(std::unique(column.begin(), column.end()), column.end());
          }
        }
    }
    plan.maxElementSize = std::max(plan.maxElementSize, 3 * t.k);
    plan.maxUnknowns = std::max(plan.maxUnknowns, t.maxUnknowns);
    plan.terms.push_back(std::move(t));
  }

  // The pattern, both triangles, sorted rows per column.
  std::vector<int> outer(n + 1, 0);
  for (int j = 0; j < n; ++j) {
    auto& column = adjacency[j];
    std::sort(column.begin(), column.end());
    column.erase(std::unique(column.begin(), column.end()), column.end());
    outer[j + 1] = outer[j] + static_cast<int>(column.size());
  }
  pattern_.resize(n, n);
  pattern_.resizeNonZeros(outer[n]);
  std::copy(outer.begin(), outer.end(), pattern_.outerIndexPtr());
  for (int j = 0; j < n; ++j) {
    std::copy(adjacency[j].begin(), adjacency[j].end(), pattern_.innerIndexPtr() + outer[j]);
    std::vector<int>().swap(adjacency[j]);
  }
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + outer[n], 0.0);

  // Value positions of every element's (a, b) pairs.
  const int* inner = pattern_.innerIndexPtr();
  for (Plan::TermPlan& t : plan.terms) {
    const int elements = static_cast<int>(t.unknownStart.size()) - 1;
    t.positionStart.reserve(elements + 1);
    t.positionStart.push_back(0);
    for (int e = 0; e < elements; ++e) {
      const int u0 = t.unknownStart[e], u = t.unknownStart[e + 1] - u0;
      for (int b = 0; b < u; ++b) {
        const int column = t.unknowns[u0 + b];
        const int* first = inner + outer[column];
        const int* last = inner + outer[column + 1];
        for (int a = 0; a < u; ++a)
          t.positions.push_back(static_cast<int>(std::lower_bound(first, last, t.unknowns[u0 + a]) - inner));
      }
      t.positionStart.push_back(static_cast<int>(t.positions.size()));
    }
    t.colours = colourBlocks(t, n);
  }
}

ReducedSystem::~ReducedSystem() = default;

int ReducedSystem::size() const { return map_.reducedSize(); }

int ReducedSystem::colourCount() const {
  int count = 0;
  for (const auto& t : plan_->terms) count = std::max<int>(count, t.colours.size());
  return count;
}

// One pass over every element: energy, reduced gradient, reduced Hessian values (each
// optional). Returns false when some element is infeasible.
bool ReducedSystem::assemble(const Vector& X, double* value, Vector* g, double* hessValues,
                             TermFilter filter) {
  if (X.size() != size()) throw std::invalid_argument("ReducedSystem: X has the wrong size");
  const Vector x = map_.apply(X);
  Plan& plan = *plan_;
  const int nnz = static_cast<int>(pattern_.nonZeros());
  if (g) g->setZero(size());
  if (hessValues) std::fill(hessValues, hessValues + nnz, 0.0);

  bool feasible = true;
  double total = 0;

  for (std::size_t ti = 0; ti < plan.terms.size(); ++ti) {
    const Plan::TermPlan& t = plan.terms[ti];
    const int k = t.k, m = 3 * k;
    if (filter == TermFilter::ConstantHessianOnly && !t.term->hasConstantHessian()) continue;
    if (filter == TermFilter::VariableHessianOnly && t.term->hasConstantHessian()) continue;
    const bool wantHessian = hessValues != nullptr;
    const int elements = static_cast<int>(t.unknownStart.size()) - 1;
    std::vector<double> elementValue(value ? elements : 0, 0.0);
    bool termFeasible = true;

    for (const std::vector<int>& colour : t.colours) {
      const int count = static_cast<int>(colour.size());
#pragma omp parallel reduction(&& : termFeasible) if (count > 1 && elements >= kParallelElements)
      {
        std::vector<double> xe(m), ge(m), he(wantHessian ? m * m : 0);
        std::vector<double> gr(t.maxUnknowns), hr(wantHessian ? t.maxUnknowns * t.maxUnknowns : 0);
#pragma omp for schedule(dynamic, 1)
        for (int c = 0; c < count; ++c) {
          const int blockEnd = std::min(elements, (colour[c] + 1) * kBlockSize);
          for (int e = colour[c] * kBlockSize; e < blockEnd; ++e) {
            const int* nodes = t.term->elementNodes(e);
            for (int a = 0; a < k; ++a)
              for (int d = 0; d < 3; ++d) xe[3 * a + d] = x[3 * nodes[a] + d];
            double v = 0;
            const bool ok = t.term->evaluateElement(e, xe.data(), v, (g || wantHessian) ? ge.data() : nullptr,
                                                    wantHessian ? he.data() : nullptr);
            if (!ok || !std::isfinite(v)) {
              termFeasible = false;
              continue;
            }
            if (value) elementValue[e] = v;
            const int u0 = t.unknownStart[e], u = t.unknownStart[e + 1] - u0;
            if (u == 0) continue;
            const int* cs = t.coordinateStart.data() + static_cast<std::size_t>(m) * e;
            if (g) {
              std::fill(gr.begin(), gr.begin() + u, 0.0);
              for (int i = 0; i < m; ++i)
                for (int q = cs[i]; q < cs[i + 1]; ++q) gr[t.entryLocal[q]] += t.entryWeight[q] * ge[i];
              for (int a = 0; a < u; ++a) (*g)[t.unknowns[u0 + a]] += gr[a];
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
              for (int q = 0; q < u * u; ++q) hessValues[pos[q]] += hr[q];
            }
          }
        }
      }
    }
    if (!termFeasible) {
      feasible = false;
      if (value) *value = kInfinity;
      return false;
    }
    if (value)
      for (double v : elementValue) total += v;  // in element order: independent of threads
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
  if (H.rows() != pattern_.rows() || H.cols() != pattern_.cols() || H.nonZeros() != pattern_.nonZeros())
    H = pattern_;
  if (!plan.constantHessianReady) {
    // Constant-Hessian terms (gravity: zero; quadratic terms) are assembled once.
    plan.constantHessian.assign(pattern_.nonZeros(), 0.0);
    if (!assemble(X, nullptr, nullptr, plan.constantHessian.data(), TermFilter::ConstantHessianOnly))
      return false;
    plan.constantHessianReady = true;
  }
  if (!assemble(X, nullptr, nullptr, H.valuePtr(), TermFilter::VariableHessianOnly)) return false;
  const int nnz = static_cast<int>(pattern_.nonZeros());
  double* values = H.valuePtr();
  for (int q = 0; q < nnz; ++q) values[q] += plan.constantHessian[q];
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
