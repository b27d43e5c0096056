#pragma once
// What a solved stage leaves for exporters and reports.
#include <string>
#include <vector>

#include "framework/mechanics/ConstraintSet.h"
#include "framework/mechanics/Minimizer.h"

namespace sutura {

struct TermEnergy {
  std::string label;      // EnergyTerm::label()
  std::string component;  // path of the force-field component
  double energy = 0;      // J
};

struct StageResults {
  SolveReport solve;
  int unknowns = 0;                          // size of X
  ResidualReport constraints;                // per condition and per component, m
  std::vector<std::string> constraintNotes;  // precedence decisions of ConstraintSet::build()
  std::vector<TermEnergy> energies;
  double totalEnergy = 0;                // J
  std::vector<double> tetJacobian;       // det F per tetrahedron (deformed / rest volume)
  std::vector<double> tetEnergyDensity;  // J/m^3 of rest volume, from the 4-node terms
  double minJacobian = 0;
  double setupSeconds = 0;          // terms, constraint map, scatter plan
  double initialGuessResidual = 0;  // max |x_guess - x_projected|, m
  // What the solve started from, for reports: empty for the stage's own initial guess, else
  // e.g. "/suture/state of coarse level 1 (breast.resolution=13)" (grid sequencing).
  std::string startedFrom;
  // Peak resident memory of the process (MiB) when the stage's solve ended: the largest
  // so far, so that of this stage or an earlier one (getrusage ru_maxrss).
  double peakResidentMiB = 0;
};

// The process's peak resident memory so far, MiB (0 where it cannot be had).
double peakResidentMiB();

}  // namespace sutura
