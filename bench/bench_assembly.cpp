// Assembly speed of the reduced system (docs/architecture.md, "Mechanics" and "Why blocks of elements are
// coloured"): elements per second for the energy value, the reduced gradient Pᵀ∇E and the reduced Hessian
// PᵀHP of the neo-Hookean term on structured boxes of about 10k, 100k and 1M tetrahedra (the face x = 0
// fixed, the face x = L on a plane, the rest free), the setup of the reduced system (the constraint map,
// ConstraintSet::build, and the scatter plan and pattern, the ReducedSystem constructor) against one
// Hessian assembly, and the peak memory. Where the Hessian's time goes: the element kernel alone
// (value, gradient and Hessian of every element into one buffer, no scatter; through the lane
// kernel, one element per SIMD lane, and element by element); and the skin
// membrane kernel (SkinMembraneTerm on the box's boundary triangles) assembled alone.
//
//   build/bin/bench_assembly                 10k, 100k, 1M tetrahedra
//   build/bin/bench_assembly 100000          one size
//   OMP_NUM_THREADS=1 build/bin/bench_assembly   one core (the 0.3 s target at 100k)
//   build/bin/bench_assembly --profile 100000    only Hessian assemblies (200 of them, after the
//                                                setup), for `perf record`
//   build/bin/bench_assembly --profile-setup 100000   only the setup: constraint maps, then scatter
//                                                     plans (20 of each)
//
// Each figure is the median of several repetitions (10 up to 100k tetrahedra, 3 at 1M; after one
// warm-up call, which also copies the Hessian pattern), in process CPU seconds (on a machine shared
// with other processes the wall time mostly measures them; it is printed too); elements/CPU s with
// OMP_NUM_THREADS=1 is the per-core rate. The first Hessian call is reported on its own (wall).
#include <omp.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "components/forcefields/NeoHookean.h"
#include "components/forcefields/SkinMembrane.h"
#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/ReducedSystem.h"
#include "framework/mechanics/mesh/BoxMesh.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double peakMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux: kilobytes
}

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Medians of the process CPU time (the figure to quote: on a loaded machine the wall time
// mostly measures the other processes) and of the wall time.
struct Timing {
  double cpu = 0, wall = 0;
};

double middle(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
}

template <class F>
Timing median(int repetitions, F&& f) {
  std::vector<double> cpu, wall;
  for (int r = 0; r < repetitions; ++r) {
    const auto a = Clock::now();
    const double c = cpuSeconds();
    f();
    cpu.push_back(cpuSeconds() - c);
    wall.push_back(seconds(a, Clock::now()));
  }
  return {middle(cpu), middle(wall)};
}

enum class Profile { None, Hessian, Setup };

double kernelSum = 0;  // keeps the kernel passes from being optimised away

// Value, gradient and Hessian of every element of `term` at x, into one buffer (no scatter):
// through the lane kernel (EnergyTerm::kLanes elements at once) when the term has one and
// `lanes` is set, else element by element.
double kernelPass(const sutura::EnergyTerm& term, const sutura::Vector& x, bool lanes) {
  constexpr int L = sutura::EnergyTerm::kLanes;
  const int k = term.nodesPerElement(), m = 3 * k, n = term.elementCount();
  double sum = 0;
  if (lanes && term.hasLaneKernel()) {
    std::vector<double> xl(L * m), vl(L), gl(L * m), hl(L * m * m);
    for (int e = 0; e < n; e += L) {
      const int count = std::min(L, n - e);
      for (int l = 0; l < L; ++l) {
        const int* nodes = term.elementNodes(e + std::min(l, count - 1));
        for (int a = 0; a < k; ++a)
          for (int d = 0; d < 3; ++d) xl[(3 * a + d) * L + l] = x[3 * nodes[a] + d];
      }
      term.evaluateLanes(e, count, xl.data(), vl.data(), gl.data(), hl.data());
      sum += vl[0] + hl[(m + 1) * L];
    }
    return sum;
  }
  std::vector<double> xe(m), ge(m), he(m * m);
  for (int e = 0; e < n; ++e) {
    const int* nodes = term.elementNodes(e);
    for (int a = 0; a < k; ++a)
      for (int d = 0; d < 3; ++d) xe[3 * a + d] = x[3 * nodes[a] + d];
    double v = 0;
    term.evaluateElement(e, xe.data(), v, ge.data(), he.data());
    sum += v + he[m + 1];
  }
  return sum;
}

void run(long long targetTets, Profile profile) {
  using namespace sutura;
  const int n = std::max(1, static_cast<int>(std::lround(std::cbrt(targetTets / 6.0))));
  const auto t0 = Clock::now();
  const TetMesh mesh = mesh::makeBoxMesh(Vec3::Zero(), Vec3(0.1, 0.1, 0.1), {n, n, n});
  const NeoHookeanTerm term(mesh, 1034.5, 9310.3);
  const auto t1 = Clock::now();
  const int reps = targetTets >= 1'000'000 ? 3 : 10;
  ConstraintSet constraints(mesh);
  constraints.fixAt(mesh.region("xmin").nodes, mesh.positions(), "fixed");
  constraints.planeAll(mesh.region("xmax").nodes, Vec3::UnitX(), 0.1, "plane");
  const Timing tConstraints = median(profile != Profile::None ? 1 : reps, [&] { constraints.build(); });
  const AffineMap& map = constraints.map();
  if (profile == Profile::Setup) {
    const Timing tc = median(20, [&] { constraints.build(); });
    const Timing t = median(20, [&] { ReducedSystem probe({&term}, map); });
    std::printf("%9d tets: 20 constraint maps, median %.4f s CPU; 20 scatter plans, median %.4f s CPU\n",
                mesh.tetCount(), tc.cpu, t.cpu);
    return;
  }
  const Timing tPlan =
      median(profile != Profile::None ? 1 : reps, [&] { ReducedSystem probe({&term}, map); });
  ReducedSystem system({&term}, map);

  // A smooth deformation that keeps every element feasible.
  Vector x = mesh.positions();
  for (int i = 0; i < mesh.nodeCount(); ++i) {
    const Vec3 p = mesh.points.col(i);
    x.segment<3>(3 * i) +=
        0.01 * Vec3(std::sin(20 * p.y()), 0.5 * std::sin(20 * p.z()), 0.3 * std::sin(20 * p.x())) * p.x();
  }
  const Vector X = map.reduce(x);
  Vector g;
  SparseMatrix H;
  if (!system.gradient(X, g)) {
    std::printf("%9d tets: the benchmark configuration is infeasible (an inverted element)\n",
                mesh.tetCount());
    return;
  }
  if (profile == Profile::Hessian) {
    const Timing t = median(200, [&] { system.hessian(X, H); });
    std::printf("%9d tets: 200 Hessian assemblies, median %.4f s CPU, %.0f elements/CPU s\n", mesh.tetCount(),
                t.cpu, mesh.tetCount() / t.cpu);
    return;
  }
  const auto h0 = Clock::now();
  system.hessian(X, H);
  const double firstHessian = seconds(h0, Clock::now());
  double value = 0;
  const Timing tValue = median(reps, [&] { value = system.value(X); });
  const Timing tGradient = median(reps, [&] { system.gradient(X, g); });
  const Timing tHessian = median(reps, [&] { system.hessian(X, H); });
  const double tets = mesh.tetCount();
  std::printf(
      "%9d tets %8d nodes %8d unknowns %10lld Hessian nonzeros | mesh + term %.3f s; first Hessian %.3f s\n",
      mesh.tetCount(), mesh.nodeCount(), system.size(), static_cast<long long>(H.nonZeros()), seconds(t0, t1),
      firstHessian);
  const double setupCpu = tConstraints.cpu + tPlan.cpu;
  std::printf(
      "          setup    %.4f s CPU (%.4f s wall): constraint map %.4f s, scatter plan %.4f s CPU = %.2f Hessian "
      "assemblies\n",
      setupCpu, tConstraints.wall + tPlan.wall, tConstraints.cpu, tPlan.cpu, setupCpu / tHessian.cpu);
  std::printf("          value    %.4f s CPU (%.4f s wall) %12.0f elements/CPU s\n", tValue.cpu, tValue.wall,
              tets / tValue.cpu);
  std::printf("          gradient %.4f s CPU (%.4f s wall) %12.0f elements/CPU s\n", tGradient.cpu,
              tGradient.wall, tets / tGradient.cpu);
  std::printf("          Hessian  %.4f s CPU (%.4f s wall) %12.0f elements/CPU s\n", tHessian.cpu,
              tHessian.wall, tets / tHessian.cpu);
  // Where the Hessian's time goes: the element kernel alone (value, gradient and 12x12 Hessian
  // of every element into one buffer, no scatter), the rest is gather, scatter and mirror. The
  // assembly uses the lane kernel; the element-by-element kernel is its scalar reference.
  const Timing tKernel = median(reps, [&] { kernelSum = kernelPass(term, x, true); });
  const Timing tScalar = median(reps, [&] { kernelSum += kernelPass(term, x, false); });
  std::printf(
      "          kernel   %.4f s CPU (%.4f s wall) %12.0f elements/CPU s (%.0f%% of the Hessian; %d lanes; "
      "element by element %.0f/CPU s)\n",
      tKernel.cpu, tKernel.wall, tets / tKernel.cpu, 100 * tKernel.cpu / tHessian.cpu, EnergyTerm::kLanes,
      tets / tScalar.cpu);
  // The skin membrane on the box's boundary triangles, alone.
  const SkinMembraneTerm skin(mesh, mesh.region("boundary").triangles, 28.9, 57.9);
  ReducedSystem skinSystem({&skin}, map);
  SparseMatrix Hs;
  skinSystem.hessian(X, Hs);
  const Timing tSkinKernel = median(reps, [&] { kernelSum += kernelPass(skin, x, true); });
  const Timing tSkin = median(reps, [&] { skinSystem.hessian(X, Hs); });
  std::printf(
      "          membrane Hessian %.5f s CPU %12.0f triangles/CPU s (%d triangles; kernel alone %12.0f/CPU s)\n",
      tSkin.cpu, skin.elementCount() / tSkin.cpu, skin.elementCount(), skin.elementCount() / tSkinKernel.cpu);
  std::printf("          energy %.6e J, |g| %.3e, peak memory so far %.0f MB\n", value, g.norm(),
              peakMegabytes());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long long> sizes;
  Profile profile = Profile::None;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--profile" || std::string(argv[i]) == "--profile-setup") {
      profile = std::string(argv[i]) == "--profile" ? Profile::Hessian : Profile::Setup;
      continue;
    }
    char* end = nullptr;
    const long long v = std::strtoll(argv[i], &end, 10);
    if (!end || *end || v <= 0) {
      std::fprintf(
          stderr,
          "usage: %s [--profile | --profile-setup] [TETRAHEDRA...]  (default: 10000 100000 1000000)\n",
          argv[0]);
      return 2;
    }
    sizes.push_back(v);
  }
  if (sizes.empty()) sizes = {10'000, 100'000, 1'000'000};
  std::printf("bench_assembly: neo-Hookean box, %d OpenMP threads\n", omp_get_max_threads());
  for (long long s : sizes) run(s, profile);
  std::printf("peak memory (getrusage ru_maxrss): %.0f MB (checksum %.3e)\n", peakMegabytes(), kernelSum);
  return 0;
}
