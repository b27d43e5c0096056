#include "components/solvers/AmgPreconditioner.h"

// MPI's C interface only (not OpenMPI's deprecated C++ bindings, another library).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>

#include <cstdlib>

namespace sutura {

namespace {

// MPI (a singleton: this process alone) and Hypre, once per process, finalised at exit
// unless the program had initialised MPI itself.
void finalizeHypre() {
  HYPRE_Finalize();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void initializeHypre() {
  static const bool done = [] {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      // One process, no mpirun: no daemon (OpenMPI's singleton would fork an orted, left a
      // zombie where nothing reaps it), and only messages to itself (no network probing).
      // 0.1 s instead of 0.5 s. Settings from the environment win.
      setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
      setenv("OMPI_MCA_pml", "ob1", 0);
      setenv("OMPI_MCA_btl", "self", 0);
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    }
    HYPRE_Init();
    if (!initialized) std::atexit(finalizeHypre);
    return true;
  }();
  (void)done;
}

long parcsrNonzeros(hypre_ParCSRMatrix* A) {
  if (!A) return 0;
  return long(hypre_CSRMatrixNumNonzeros(hypre_ParCSRMatrixDiag(A))) +
         long(hypre_CSRMatrixNumNonzeros(hypre_ParCSRMatrixOffd(A)));
}

}  // namespace

struct AmgPreconditioner::Hypre {
  HYPRE_IJMatrix A = nullptr;
  HYPRE_IJVector b = nullptr, x = nullptr;
  HYPRE_Solver amg = nullptr;
  int n = 0;
  void release() {
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (A) HYPRE_IJMatrixDestroy(A);
    if (b) HYPRE_IJVectorDestroy(b);
    if (x) HYPRE_IJVectorDestroy(x);
    amg = nullptr;
    A = nullptr;
    b = x = nullptr;
  }
  ~Hypre() { release(); }
  static HYPRE_IJVector vector(int n) {
    HYPRE_IJVector v;
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &v);
    HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(v);
    HYPRE_IJVectorAssemble(v);
    return v;
  }
  static double* data(HYPRE_IJVector v) {
    HYPRE_ParVector p;
    HYPRE_IJVectorGetObject(v, reinterpret_cast<void**>(&p));
    return hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(p)));
  }
};

AmgPreconditioner::AmgPreconditioner() = default;
AmgPreconditioner::~AmgPreconditioner() = default;

bool AmgPreconditioner::setup(const SparseMatrix& A, const std::vector<int>& components) {
  ready_ = false;
  lastError_.clear();
  const int n = int(A.rows());
  if (A.rows() != A.cols() || !A.isCompressed() || n == 0) {
    lastError_ = "AMG: matrix must be square, compressed and not empty";
    return false;
  }
  if (!components.empty() && int(components.size()) != n) {
    lastError_ = "AMG: one component per unknown expected";
    return false;
  }
  initializeHypre();
  if (!hypre_) hypre_ = std::make_unique<Hypre>();
  Hypre& h = *hypre_;
  h.release();
  h.n = n;

  // The matrix is symmetric and both triangles are stored: its CSC arrays are its CSR ones.
  HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &h.A);
  HYPRE_IJMatrixSetObjectType(h.A, HYPRE_PARCSR);
  std::vector<HYPRE_Int> sizes(n), rows(n);
  for (int i = 0; i < n; ++i) {
    sizes[i] = A.outerIndexPtr()[i + 1] - A.outerIndexPtr()[i];
    rows[i] = i;
  }
  HYPRE_IJMatrixSetRowSizes(h.A, sizes.data());
  HYPRE_IJMatrixInitialize(h.A);
  static_assert(sizeof(HYPRE_Int) == sizeof(int), "Hypre built with 32-bit indices expected");
  HYPRE_IJMatrixSetValues(h.A, n, sizes.data(), rows.data(), A.innerIndexPtr(), A.valuePtr());
  if (HYPRE_IJMatrixAssemble(h.A) != 0) {
    lastError_ = "AMG: Hypre could not assemble the matrix";
    HYPRE_ClearAllErrors();
    return false;
  }
  h.b = Hypre::vector(n);
  h.x = Hypre::vector(n);
  HYPRE_ParCSRMatrix parA;
  HYPRE_ParVector parB, parX;
  HYPRE_IJMatrixGetObject(h.A, reinterpret_cast<void**>(&parA));
  HYPRE_IJVectorGetObject(h.b, reinterpret_cast<void**>(&parB));
  HYPRE_IJVectorGetObject(h.x, reinterpret_cast<void**>(&parX));

  HYPRE_BoomerAMGCreate(&h.amg);
  HYPRE_BoomerAMGSetPrintLevel(h.amg, 0);
  HYPRE_BoomerAMGSetMaxIter(h.amg, 1);  // a preconditioner: one V-cycle per application
  HYPRE_BoomerAMGSetTol(h.amg, 0.0);
  // Options for 3D elasticity, measured on the three breast scenes at 113k tetrahedra and
  // the symmetric one at 1M (docs/studies/speed.md, "AMG coarsening"): PMIS coarsening,
  // extended+i interpolation truncated to 4 entries per row, strength threshold 0.5, and
  // aggressive coarsening on the first two levels. Against HMIS with aggressive coarsening
  // on one level, the hierarchy is smaller and a setup cheaper; CG takes a few more
  // iterations and the scenes 20% less time (1M: 4 min instead of 7, 2.2 GiB instead of 2.4).
  HYPRE_BoomerAMGSetCoarsenType(h.amg, 8);  // PMIS
  HYPRE_BoomerAMGSetInterpType(h.amg, 6);   // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(h.amg, 4);
  HYPRE_BoomerAMGSetStrongThreshold(h.amg, 0.5);
  HYPRE_BoomerAMGSetAggNumLevels(h.amg, 2);
  // Smoothing: one forward l1 Gauss-Seidel sweep on the way down and one backward sweep on
  // the way up, so the V-cycle stays a symmetric operator for CG; the coarsest level is
  // solved directly. A symmetric sweep each way (relax type 8) does twice the smoothing work
  // for fewer CG iterations, and the 113k scenes took 8% longer with it.
  HYPRE_BoomerAMGSetRelaxType(h.amg, 13);          // l1-scaled forward Gauss-Seidel; coarsest: elimination
  HYPRE_BoomerAMGSetCycleRelaxType(h.amg, 14, 2);  // up: the backward sweep
  HYPRE_BoomerAMGSetNumSweeps(h.amg, 1);
  HYPRE_BoomerAMGSetRelaxOrder(h.amg, 0);  // lexicographic: the up sweep is the down sweep reversed
  if (!components.empty()) {
    HYPRE_BoomerAMGSetNumFunctions(h.amg, 3);
    // Hypre owns (and frees) the array it is given.
    auto* func = hypre_CTAlloc(HYPRE_Int, n, HYPRE_MEMORY_HOST);
    for (int i = 0; i < n; ++i) func[i] = components[i];
    HYPRE_BoomerAMGSetDofFunc(h.amg, func);
  }
  if (HYPRE_BoomerAMGSetup(h.amg, parA, parB, parX) != 0) {
    lastError_ = "AMG: BoomerAMG setup failed (Hypre error " + std::to_string(HYPRE_GetError()) + ")";
    HYPRE_ClearAllErrors();
    return false;
  }

  auto* data = reinterpret_cast<hypre_ParAMGData*>(h.amg);
  stats_ = {};
  stats_.levels = hypre_ParAMGDataNumLevels(data);
  hypre_ParCSRMatrix** As = hypre_ParAMGDataAArray(data);
  hypre_ParCSRMatrix** Ps = hypre_ParAMGDataPArray(data);
  long operators = 0;
  for (int l = 0; l < stats_.levels; ++l) {
    operators += parcsrNonzeros(As[l]);
    if (l + 1 < stats_.levels) stats_.hierarchyNonzeros += parcsrNonzeros(Ps[l]);
  }
  stats_.hierarchyNonzeros += operators;
  stats_.operatorComplexity = A.nonZeros() ? double(operators) / double(A.nonZeros()) : 0.0;
  ready_ = true;
  return true;
}

bool AmgPreconditioner::apply(const Vector& r, Vector& z) {
  if (!ready_ || r.size() != hypre_->n) return false;
  Hypre& h = *hypre_;
  double* b = Hypre::data(h.b);
  double* x = Hypre::data(h.x);
  std::copy(r.data(), r.data() + r.size(), b);
  std::fill(x, x + r.size(), 0.0);
  HYPRE_ParCSRMatrix parA;
  HYPRE_ParVector parB, parX;
  HYPRE_IJMatrixGetObject(h.A, reinterpret_cast<void**>(&parA));
  HYPRE_IJVectorGetObject(h.b, reinterpret_cast<void**>(&parB));
  HYPRE_IJVectorGetObject(h.x, reinterpret_cast<void**>(&parX));
  HYPRE_BoomerAMGSolve(h.amg, parA, parB, parX);
  HYPRE_ClearAllErrors();  // "did not converge" in one V-cycle is expected
  z = Eigen::Map<const Vector>(x, r.size());
  return z.allFinite();
}

std::vector<int> unknownComponents(const SparseMatrix& P, bool* nodeBlocks) {
  const int n = int(P.cols());
  std::vector<int> component(n, -1);
  std::vector<int> firstNode(n, -1);
  for (int j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
      if (it.value() == 0) continue;
      const int c = it.row() % 3;
      if (component[j] == -1) {
        component[j] = c;
        firstNode[j] = it.row() / 3;
      } else if (component[j] != c) {
        if (nodeBlocks) *nodeBlocks = false;
        return {};
      }
    }
    if (component[j] == -1) {
      if (nodeBlocks) *nodeBlocks = false;
      return {};
    }
  }
  if (nodeBlocks) {
    bool blocks = n % 3 == 0;
    for (int j = 0; blocks && j < n; ++j)
      blocks = component[j] == j % 3 && firstNode[j] == firstNode[j - j % 3];
    *nodeBlocks = blocks;
  }
  return component;
}

}  // namespace sutura
