#pragma once
// The positions a stage solves for: one per solving node. Its node's force fields,
// constraint mappings and its one solver act on it; run() gathers them from the node,
// solves the stage (framework/mechanics/StageSolve.h) and keeps the result for exporters
// and later stages.
//
//   <MechanicalState name="state" mesh="@/breast"/>                    rest = the mesh
//   <MechanicalState name="state" mesh="@/breast" rest="@/suture/state"/> rest = the sutured shape
#include <memory>
#include <string>

#include "framework/core/Component.h"
#include "framework/mechanics/InitialGuessSource.h"
#include "framework/mechanics/MeshProvider.h"
#include "framework/mechanics/StageResults.h"

namespace sutura {

class MechanicalState : public Component, public MeshProvider, public InitialGuessSource {
 public:
  RequiredLink<MeshProvider> topology{this, "mesh",
                                      "Mesh whose nodes this state moves (its regions name the boundaries)"};
  Link<MechanicalState> restFrom{
      this, "rest",
      "State whose solved positions are this stage's rest (stress-free) shape, e.g. @/suture/state; "
      "default: the mesh's own positions"};
  Link<InitialGuessSource> initialGuess{
      this, "initialGuess",
      "Starting configuration, projected onto the constraints (a closing map, or another state to start "
      "from its solution); default: the rest shape"};

  void init() override;
  void run(RunContext& context) override;

  // The rest configuration (topology and regions of the mesh, points of the rest shape).
  // Before run(): the mesh as given.
  const TetMesh& mesh() const override;
  // Solved positions (3N, node-major): the last iterate when the solver did not converge.
  const Vector& positions() const { return positions_; }
  bool solved() const { return solved_; }
  bool converged() const { return solved_ && results_.solve.converged; }
  const StageResults& results() const { return results_; }
  // The earlier stages this one starts from (its rest shape or its initial guess, and
  // theirs) that did not converge, nearest first: their shape is not an equilibrium, so
  // neither is this stage's start. Empty when every one converged.
  std::vector<const MechanicalState*> unconvergedUpstream() const;

  // Another stage may start from this one's solution.
  Vector initialPositions(const TetMesh& rest) const override;

  // --- run()'s use ---
  void setRest(TetMesh rest) {
    rest_ = std::move(rest);
    haveRest_ = true;
  }
  void setSolution(Vector positions, StageResults results);

  // Grid sequencing (CoarseLevel.h): the solution of this same stage on a coarser mesh of the
  // same body. run() then starts from it, its displacement interpolated at this stage's rest
  // nodes, instead of from initialGuess.
  struct CoarseSolution {
    TetMesh rest;        // the coarse stage's rest configuration
    Vector positions;    // its solved positions
    std::string source;  // for messages: "/suture/state of the coarse level (breast.resolution=13)"
    bool converged = true;
    bool optional = false;  // not asked for: a start that cannot be had warns instead of failing
  };
  void startFromCoarse(CoarseSolution coarse) {
    coarse_ = std::make_unique<CoarseSolution>(std::move(coarse));
  }
  // The name its progress lines carry instead of the stage's ("coarse 1: suture").
  void setProgressLabel(std::string label) { progressLabel_ = std::move(label); }

 private:
  TetMesh rest_;
  bool haveRest_ = false;
  Vector positions_;
  StageResults results_;
  bool solved_ = false;
  std::unique_ptr<CoarseSolution> coarse_;
  std::string progressLabel_;
};

}  // namespace sutura
