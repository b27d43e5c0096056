// Solver benchmark: time to solution, iterations and peak memory for a gravity-loaded,
// base-fixed neo-Hookean box (10 cm soft-tissue cube, E = 3 kPa, nu = 0.45, 1000 kg/m^3,
// base z = 0 clamped, gravity along -y), for each solver and each KINSOL linear solver.
// Times are also given as ratios to the first solver of the list (by default KINSOL with the
// energy line search and CG on a reused CHOLMOD factorisation), measured in the same run.
// Solver names: kinsol-[reuse-][energy-|none-]{cholmod,klu,ldlt,amg,auto} (KINSOL's own line
// search unless energy/none; reuse = reuseFactorization, which amg ignores; amg = CG
// preconditioned by a BoomerAMG V-cycle, set up per Hessian; auto = cholmod below
// kAutoAmgUnknowns unknowns and amg from there on, with the energy strategy only, cholmod
// otherwise), dr-{kinetic,adaptive}, cg-{analytic,forwardDifference}; "facts" = numerical
// factorisations or AMG setups.
//
//   bench_solvers [--tets 10000,100000] [--solvers kinsol-reuse-energy-cholmod,...] [--force 1e-8]
//                 [--time-limit 600]
//
// Each solve runs in its own forked process, which builds the problem itself (OpenMP is
// not fork-safe once used), so that its peak resident memory (getrusage of the child) is
// its own. The forward-difference CG (the paper's baseline) costs one energy per unknown
// per iteration: it runs 2 iterations only and is reported per iteration.
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/solvers/ConjugateGradientMinimizer.h"
#include "components/solvers/DynamicRelaxationMinimizer.h"
#include "components/solvers/KinsolNewtonMinimizer.h"
#include "tests/unit/solvers/HyperelasticBlock.h"

using namespace sutura;

namespace {

struct Settings {
  std::vector<int> tets{10000, 100000};
  // The first one is the reference of the ratios and distances.
  std::vector<std::string> solvers{
      "kinsol-reuse-energy-cholmod", "kinsol-energy-cholmod", "kinsol-cholmod", "kinsol-klu",  "kinsol-ldlt",
      "kinsol-energy-amg",           "kinsol-energy-auto",    "dr-kinetic",     "dr-adaptive", "cg-analytic",
      "cg-forwardDifference"};
  double force = 1e-8;     // N
  double timeLimit = 600;  // s, for DR and CG (KINSOL is not interrupted)
};

struct Outcome {  // what a child sends back (plain data, then the solution)
  int ok = 0, converged = 0, iterations = 0, unknowns = 0, tets = 0, timedOut = 0, factorizations = 0;
  double seconds = 0, assembly = 0, linear = 0, setupSeconds = 0, residual = 0, energy = 0, minJ = 0;
  double setupRssMb = 0;
  char message[400] = {};
};

struct TimeLimitReached {};

double currentRssMb() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

std::unique_ptr<Minimizer> makeSolver(const std::string& name, const StoppingCriteria& stop) {
  if (name.rfind("kinsol-", 0) == 0) {
    // kinsol-[reuse-][energy-|none-]{cholmod,klu,ldlt,amg,auto}: KINSOL's line search unless named.
    KinsolOptions o;
    o.stop = stop;
    std::string kind = name.substr(7);
    o.reuseFactorization = false;  // kinsol-reuse-...: CG on a reused factorisation
    if (kind.rfind("reuse-", 0) == 0) {
      o.reuseFactorization = true;
      kind = kind.substr(6);
    }
    if (kind.rfind("energy-", 0) == 0) {
      o.strategy = KinsolStrategy::Energy;
      kind = kind.substr(7);
    } else if (kind.rfind("none-", 0) == 0) {
      o.strategy = KinsolStrategy::None;
      kind = kind.substr(5);
    }
    if (kind == "cholmod")
      o.linearSolver = LinearSolverKind::Cholmod;
    else if (kind == "klu")
      o.linearSolver = LinearSolverKind::Klu;
    else if (kind == "ldlt")
      o.linearSolver = LinearSolverKind::Ldlt;
    else if (kind == "amg")
      o.linearSolver = LinearSolverKind::Amg;
    else if (kind == "auto")
      o.linearSolver = LinearSolverKind::Auto;
    else
      throw std::invalid_argument("bench_solvers: unknown linear solver '" + kind + "' in solver '" + name +
                                  "' (cholmod, klu, ldlt, amg, auto)");
    return std::make_unique<KinsolNewtonMinimizer>(o);
  }
  if (name.rfind("dr-", 0) == 0) {
    DynamicRelaxationOptions o;
    o.stop = stop;
    o.stop.maxIterations = 1000000;
    o.damping = name == "dr-adaptive" ? RelaxationDamping::Adaptive : RelaxationDamping::Kinetic;
    return std::make_unique<DynamicRelaxationMinimizer>(o);
  }
  ConjugateGradientOptions o;
  o.stop = stop;
  o.stop.maxIterations = 1000000;
  if (name == "cg-forwardDifference") {
    o.gradient = GradientMode::ForwardDifference;
    o.stop.maxIterations = 2;
  }
  return std::make_unique<ConjugateGradientMinimizer>(o);
}

bool writeAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = write(fd, p, n);
    if (w <= 0) return false;
    p += w;
    n -= std::size_t(w);
  }
  return true;
}
bool readAll(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = read(fd, p, n);
    if (r <= 0) return false;
    p += r;
    n -= std::size_t(r);
  }
  return true;
}

// In the child: build the box, solve, send the outcome and the full positions.
[[noreturn]] void runChild(int fd, int cells, const std::string& solver, const Settings& settings) {
  Outcome out;
  Vector x;
  try {
    Stopwatch setup;
    auto block = test::HyperelasticBlock::gravityLoaded(Vec3(0.1, 0.1, 0.1), {cells, cells, cells});
    out.setupSeconds = setup.seconds();
    out.tets = block->tetCount();
    out.unknowns = block->system->size();
    out.setupRssMb = currentRssMb();
    StoppingCriteria stop;
    stop.residualTolerance = settings.force;
    Vector X = block->start;
    const bool interruptible = solver.rfind("kinsol-", 0) != 0;
    SolveReport r;
    try {
      r = makeSolver(solver, stop)->minimize(*block->system, X, [&](const IterationRecord& rec) {
        if (interruptible && rec.elapsedSeconds > settings.timeLimit) throw TimeLimitReached{};
      });
    } catch (const TimeLimitReached&) {
      out.timedOut = 1;
      r.message = "time limit reached";
    }
    out.ok = 1;
    out.converged = r.converged;
    out.iterations = r.iterations;
    out.factorizations = int(r.factorizations);
    out.seconds = r.seconds;
    out.assembly = r.assemblySeconds;
    out.linear = r.linearSolveSeconds;
    out.residual = r.residualNorm;
    out.energy = r.energy;
    out.minJ = block->system->minJacobian(X);
    std::snprintf(out.message, sizeof out.message, "%s", r.message.c_str());
    x = block->positions(X);
  } catch (const std::exception& e) {
    std::snprintf(out.message, sizeof out.message, "error: %s", e.what());
  }
  const long n = x.size();
  const bool sent = writeAll(fd, &out, sizeof out) && writeAll(fd, &n, sizeof n) &&
                    (n == 0 || writeAll(fd, x.data(), sizeof(double) * std::size_t(n)));
  close(fd);
  _exit(sent ? 0 : 1);
}

struct Run {
  std::string solver;
  Outcome out;
  Vector x;
  double peakMb = 0;
};

Run runIsolated(int cells, const std::string& solver, const Settings& settings) {
  Run run;
  run.solver = solver;
  int fds[2];
  if (pipe(fds) != 0) {
    std::perror("pipe");
    std::exit(1);
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    runChild(fds[1], cells, solver, settings);
  }
  close(fds[1]);
  long n = 0;
  if (readAll(fds[0], &run.out, sizeof run.out) && readAll(fds[0], &n, sizeof n) && n > 0) {
    run.x.resize(n);
    if (!readAll(fds[0], run.x.data(), sizeof(double) * std::size_t(n))) run.x.resize(0);
  }
  close(fds[0]);
  int status = 0;
  struct rusage usage;
  std::memset(&usage, 0, sizeof usage);
  wait4(pid, &status, 0, &usage);
  run.peakMb = usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
  if (!run.out.ok && !run.out.message[0])
    std::snprintf(run.out.message, sizeof run.out.message, "child failed (status %d)", status);
  return run;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

Settings parse(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_solvers: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--tets") {
      s.tets.clear();
      for (const std::string& t : splitList(next())) s.tets.push_back(std::atoi(t.c_str()));
    } else if (a == "--solvers") {
      s.solvers = splitList(next());
    } else if (a == "--force") {
      s.force = std::atof(next().c_str());
    } else if (a == "--time-limit") {
      s.timeLimit = std::atof(next().c_str());
    } else {
      std::fprintf(
          stderr,
          "usage: bench_solvers [--tets 10000,100000] [--solvers kinsol-reuse-energy-cholmod,kinsol-cholmod,kinsol-klu,kinsol-ldlt,"
          "kinsol-energy-cholmod,kinsol-none-cholmod,kinsol-energy-amg,kinsol-energy-auto,dr-kinetic,dr-adaptive,cg-analytic,cg-forwardDifference] "
          "[--force N] [--time-limit s]\n");
      std::exit(2);
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const Settings settings = parse(argc, argv);
  std::printf(
      "# gravity-loaded base-fixed neo-Hookean cube 0.1 m, E = 3 kPa, nu = 0.45, rho = 1000 kg/m^3, g = 9.81 m/s^2 along -y\n");
  std::printf(
      "# forceTolerance %.1e N; DR/CG time limit %.0f s; peak = child's max RSS; ratios = seconds / %s seconds\n",
      settings.force, settings.timeLimit, settings.solvers.empty() ? "-" : settings.solvers.front().c_str());
  std::printf("# OpenMP threads %d (OMP_NUM_THREADS)\n", omp_get_max_threads());
  for (int target : settings.tets) {
    const int cells = std::max(1, int(std::lround(std::cbrt(target / 6.0))));
    std::vector<Run> runs;
    runs.reserve(settings.solvers.size());  // `reference` points into it
    const Run* reference = nullptr;
    std::printf("\n%-28s %7s %8s %4s %6s %6s %9s %9s %9s %8s %8s %9s %10s %10s\n", "solver", "tets",
                "unknowns", "conv", "iters", "facts", "seconds", "assembly", "linear", "setupMB", "peakMB",
                "vsKINSOL", "residualN", "|x-xK|_m");
    for (const std::string& solver : settings.solvers) {
      runs.push_back(runIsolated(cells, solver, settings));
      const Run& r = runs.back();
      if (runs.size() == 1) reference = &runs.back();
      const bool perIteration = solver == "cg-forwardDifference";
      double ratio = NAN, distance = NAN;
      if (reference && reference->out.seconds > 0) {
        ratio = perIteration ? NAN : r.out.seconds / reference->out.seconds;
        if (r.x.size() == reference->x.size() && r.x.size())
          distance = (r.x - reference->x).lpNorm<Eigen::Infinity>();
      }
      std::printf("%-28s %7d %8d %4s %6d %6d %9.3f %9.3f %9.3f %8.1f %8.1f %9.2f %10.2e %10.2e\n",
                  solver.c_str(), r.out.tets, r.out.unknowns,
                  r.out.converged ? "yes" : (r.out.timedOut ? "time" : "no"), r.out.iterations,
                  r.out.factorizations, r.out.seconds, r.out.assembly, r.out.linear, r.out.setupRssMb,
                  r.peakMb, ratio, r.out.residual, distance);
      if (perIteration && r.out.iterations > 0) {
        const double perIt = r.out.seconds / r.out.iterations;
        const Run* cg = nullptr;
        for (const Run& o : runs)
          if (o.solver == "cg-analytic") cg = &o;
        std::printf("    forward differences: %.3f s per iteration", perIt);
        if (cg && cg->out.iterations > 0)
          std::printf(
              ", %.0fx an analytic-gradient CG iteration; at the analytic CG's %d iterations: ~%.0f s = %.0fx KINSOL",
              perIt / (cg->out.seconds / cg->out.iterations), cg->out.iterations, perIt * cg->out.iterations,
              reference ? perIt * cg->out.iterations / reference->out.seconds : NAN);
        std::printf("\n");
      }
      if (solver.size() > 5 && solver.compare(solver.size() - 5, 5, "-auto") == 0 && r.out.unknowns > 0) {
        const bool energy = solver.find("-energy-") != std::string::npos;
        const LinearSolverKind kind =
            resolveLinearSolver(autoForStrategy(LinearSolverKind::Auto, energy), r.out.unknowns);
        std::printf("    auto: %s at %d unknowns (amg from %ld on, strategy energy only)\n", enumWord(kind),
                    r.out.unknowns, kAutoAmgUnknowns);
      }
      if (!r.out.converged && !perIteration) std::printf("    %s\n", r.out.message);
      std::fflush(stdout);
    }
  }
  return 0;
}
