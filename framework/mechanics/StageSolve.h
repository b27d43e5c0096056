#pragma once
// Solving one stage once its pieces are gathered (framework/stage/MechanicalState.cpp does
// the gathering from the scene): compose the constraints into x = P X + c, project the
// initial guess, refuse an inverted start, minimise, and record everything outputs need.
// Knows nothing of the object model: it reports through the callbacks it is given.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/Continuation.h"
#include "framework/mechanics/EnergyTerm.h"
#include "framework/mechanics/Minimizer.h"
#include "framework/mechanics/StageResults.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

struct StageProblem {
  const TetMesh* rest = nullptr;            // the stage's rest configuration
  std::vector<const EnergyTerm*> terms;     // at least one
  std::vector<std::string> termComponents;  // who declared each term (same order)
  ConstraintSet* constraints = nullptr;     // conditions declared, build() not yet called
  Minimizer* minimizer = nullptr;
  std::string solverName;  // when the minimiser's report names none
  Vector guess;            // 3N positions, projected onto the constraints
  std::chrono::steady_clock::time_point setupStart = std::chrono::steady_clock::now();
  // Closing by continuation (Continuation.h), when the initial guess drives one: the
  // stage's conditions declared at a parameter t < 1 (not built), and a fresh minimiser
  // for each step.
  const ContinuationSource* continuation = nullptr;
  std::function<std::unique_ptr<ConstraintSet>(double t)> constraintsAt;
  std::function<std::unique_ptr<Minimizer>()> makeMinimizer;
  // The start to take instead when `guess`, projected, inverts elements (a coarse level's
  // solution on a mesh that does not fit this one near a sharp corner): the stage's own
  // guess, computed only then, with its continuation; said in the log with fallbackNote.
  std::function<Vector()> fallbackGuess;
  const ContinuationSource* fallbackContinuation = nullptr;
  std::string fallbackNote;  // "the coarse level's solution"
  // What `guess` is, for StageResults::startedFrom: empty for the stage's own initial guess.
  std::string startedFrom;
};

struct StageReporting {
  std::function<void(const std::string&)> info;  // constraint notes, as they are decided
  IterationObserver iteration;                   // after every iteration
};

struct StageSolution {
  Vector positions;  // the last iterate when the minimiser did not converge
  StageResults results;
};

// Preconditions: rest, constraints and minimizer set; terms not empty; guess of size 3N.
StageSolution solveStage(const StageProblem& problem, const StageReporting& report);

}  // namespace sutura
