#pragma once
// The solver interface: minimise a MinimizationProblem from a starting X.
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "framework/mechanics/MinimizationProblem.h"

namespace sutura {

struct IterationRecord {
  int iteration = 0;
  double energy = 0;        // J
  double residualNorm = 0;  // max-norm of the reduced gradient, N
  double stepNorm = 0;      // max-norm of the step in X, m
  double minJacobian = 0;   // smallest det F
  double elapsedSeconds = 0;
};

struct SolveReport {
  bool converged = false;
  int iterations = 0;
  double energy = 0;
  double residualNorm = 0;
  double seconds = 0;
  std::string solver;   // component class name
  std::string message;  // why it stopped, in words
  std::vector<IterationRecord> history;
  // Time split (seconds): assembly of values/gradients/Hessians and linear solves.
  double assemblySeconds = 0, linearSolveSeconds = 0;
  // Numerical factorisations of a Hessian (solvers that factorise; 0 for the others).
  long factorizations = 0;
  // Newton solvers: the linear solver used ("cholmod", "amg", ...; auto resolved), CG
  // iterations, seconds of factorisations or AMG setups (part of linearSolveSeconds), and
  // the solver's own size: nonzeros of the factor or of the AMG hierarchy (largest).
  std::string linearSolver;
  long krylovIterations = 0;
  double linearSetupSeconds = 0;
  long linearSolverNonzeros = 0;
  // Newton with local relaxation: sweeps between the iterations, and their seconds (part of
  // seconds, their assembly part of assemblySeconds).
  long localSweeps = 0;
  double localSeconds = 0;

  // Appends the report of a solve that continued from this one's end (a load or closing step):
  // iterations, times and history continue; the last step decides the outcome. The message
  // is the caller's to write.
  void append(const SolveReport& step) {
    for (IterationRecord h : step.history) {
      h.iteration += iterations;
      h.elapsedSeconds += seconds;
      history.push_back(h);
    }
    iterations += step.iterations;
    seconds += step.seconds;
    assemblySeconds += step.assemblySeconds;
    linearSolveSeconds += step.linearSolveSeconds;
    factorizations += step.factorizations;
    if (!step.linearSolver.empty()) linearSolver = step.linearSolver;
    krylovIterations += step.krylovIterations;
    linearSetupSeconds += step.linearSetupSeconds;
    linearSolverNonzeros = std::max(linearSolverNonzeros, step.linearSolverNonzeros);
    localSweeps += step.localSweeps;
    localSeconds += step.localSeconds;
    solver = step.solver;
    energy = step.energy;
    residualNorm = step.residualNorm;
    converged = step.converged;
  }
};

// Called after every iteration: for stderr progress lines and bars.
using IterationObserver = std::function<void(const IterationRecord&)>;

class Minimizer {
 public:
  virtual ~Minimizer() = default;
  // Minimises from X (updated in place to the last iterate, converged or not).
  virtual SolveReport minimize(MinimizationProblem& problem, Vector& X, const IterationObserver& observe) = 0;
};

}  // namespace sutura
