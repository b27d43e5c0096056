// The solver components: registered, read strictly from XML, and turned into the minimiser
// with the options the scene gave.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "components/solvers/ConjugateGradientMinimizer.h"
#include "components/solvers/DynamicRelaxationMinimizer.h"
#include "components/solvers/KinsolNewtonMinimizer.h"
#include "framework/core/Factory.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/SolverComponent.h"
#include "unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

// Loads a scene holding one solver element, links and initialises it, returns the minimiser.
std::unique_ptr<Minimizer> minimizerFrom(const std::string& element) {
  auto scene = loadSceneFromString("<Scene>\n  " + element + "\n</Scene>\n", "solver.xml");
  scene->linkAndInit();
  SolverComponent* solver = scene->root().findOneComponent<SolverComponent>();
  if (!solver) throw std::runtime_error("no solver in the scene");
  return solver->makeMinimizer();
}

std::string errorOf(const std::string& element) {
  try {
    minimizerFrom(element);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SolverComponents, AreRegisteredAsSolvers) {
  for (const char* name : {"KinsolSolver", "DynamicRelaxationSolver", "ConjugateGradientSolver"}) {
    const ComponentInfo* info = Factory::instance().find(name);
    ASSERT_NE(info, nullptr) << name;
    EXPECT_EQ(info->category, "solver");
    EXPECT_FALSE(info->description.empty());
    bool hasForceTolerance = false;
    for (const FieldDoc& f : Factory::fieldDocs(*info))
      if (f.name == "forceTolerance") hasForceTolerance = f.unit == "N" && f.defaultText == "1e-08";
    EXPECT_TRUE(hasForceTolerance) << name;
  }
}

TEST(SolverComponents, KinsolSolverPassesItsFieldsOn) {
  auto m = minimizerFrom(
      R"(<KinsolSolver strategy="picard" linearSolver="klu" forceTolerance="1e-9" stepTolerance="1e-14" maxIterations="50" maxSetupCalls="3" andersonDepth="4" loadSteps="5"/>)");
  auto* k = dynamic_cast<KinsolNewtonMinimizer*>(m.get());
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->options().strategy, KinsolStrategy::Picard);
  EXPECT_EQ(k->options().linearSolver, LinearSolverKind::Klu);
  EXPECT_DOUBLE_EQ(k->options().stop.residualTolerance, 1e-9);
  EXPECT_DOUBLE_EQ(k->options().stop.stepTolerance, 1e-14);
  EXPECT_EQ(k->options().stop.maxIterations, 50);
  EXPECT_EQ(k->options().maxSetupCalls, 3);
  EXPECT_EQ(k->options().andersonDepth, 4);
  EXPECT_EQ(k->options().loadSteps, 5);
}

TEST(SolverComponents, KinsolSolverPassesItsHessianFieldsOn) {
  auto m = minimizerFrom(
      R"(<KinsolSolver hessian="hybrid" projectedTerms=" SkinMembrane  NeoHookean " hybridSwitch="0.01"/>)");
  auto* k = dynamic_cast<KinsolNewtonMinimizer*>(m.get());
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->options().hessian, NewtonHessian::Hybrid);
  EXPECT_EQ(k->options().projectedTerms, (std::vector<std::string>{"SkinMembrane", "NeoHookean"}));
  EXPECT_DOUBLE_EQ(k->options().hybridSwitch, 0.01);
  auto fm = minimizerFrom(R"(<KinsolSolver hessian="fallback"/>)");
  auto* f = dynamic_cast<KinsolNewtonMinimizer*>(fm.get());
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->options().hessian, NewtonHessian::Fallback);
  auto dm = minimizerFrom(R"(<KinsolSolver detFFraction="0.25"/>)");
  auto* d = dynamic_cast<KinsolNewtonMinimizer*>(dm.get());
  ASSERT_NE(d, nullptr);
  EXPECT_DOUBLE_EQ(d->options().detFFraction, 0.25);
}

TEST(SolverComponents, DefaultsAreFullNewtonWithEnergyLineSearchAndAutoLinearSolver) {
  auto m = minimizerFrom("<KinsolSolver/>");
  auto* k = dynamic_cast<KinsolNewtonMinimizer*>(m.get());
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->options().strategy, KinsolStrategy::Energy);
  EXPECT_EQ(k->options().linearSolver, LinearSolverKind::Auto);  // cholmod below 50k unknowns
  EXPECT_EQ(k->options().maxSetupCalls, 1);
  EXPECT_EQ(k->options().stop.maxIterations, 200);
  EXPECT_EQ(k->options().loadSteps, 1);
  EXPECT_EQ(k->options().hessian, NewtonHessian::Exact);
  EXPECT_TRUE(k->options().projectedTerms.empty());
  EXPECT_DOUBLE_EQ(k->options().detFFraction, 0.5);
}

TEST(SolverComponents, DynamicRelaxationSolverPassesItsFieldsOn) {
  auto m = minimizerFrom(
      R"(<DynamicRelaxationSolver damping="adaptive" massSafety="2" massUpdateInterval="0" maxIterations="7"/>)");
  auto* d = dynamic_cast<DynamicRelaxationMinimizer*>(m.get());
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->options().damping, RelaxationDamping::Adaptive);
  EXPECT_DOUBLE_EQ(d->options().massSafety, 2.0);
  EXPECT_EQ(d->options().massUpdateInterval, 0);
  EXPECT_EQ(d->options().stop.maxIterations, 7);
}

TEST(SolverComponents, ConjugateGradientSolverPassesItsFieldsOn) {
  auto m = minimizerFrom(
      R"(<ConjugateGradientSolver gradient="forwardDifference" differenceStep="1e-7" restartInterval="10"/>)");
  auto* c = dynamic_cast<ConjugateGradientMinimizer*>(m.get());
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->options().gradient, GradientMode::ForwardDifference);
  EXPECT_DOUBLE_EQ(c->options().differenceStep, 1e-7);
  EXPECT_EQ(c->options().restartInterval, 10);
  EXPECT_EQ(c->options().stop.maxIterations, 20000);
}

TEST(SolverComponents, SwappingTheElementSwapsTheSolverNotTheAnswer) {
  test::ConvexProblem p(test::gridMatrix(8, 8, 0.5), test::smoothVector(64, 0.3), 80.0, 0.02);
  // stepTolerance 0: near 1e-10 N the relaxation and CG steps are below the default 1e-12 m.
  for (const char* element : {R"(<KinsolSolver forceTolerance="1e-10"/>)",
                              R"(<DynamicRelaxationSolver forceTolerance="1e-10" stepTolerance="0"/>)",
                              R"(<ConjugateGradientSolver forceTolerance="1e-10" stepTolerance="0"/>)"}) {
    Vector X = Vector::Zero(p.size());
    SolveReport r = minimizerFrom(element)->minimize(p, X, {});
    EXPECT_TRUE(r.converged) << element << ": " << r.message;
    EXPECT_LT((X - p.exactMinimizer()).lpNorm<Eigen::Infinity>(), 1e-9) << element;
  }
}

TEST(SolverComponents, BadValuesAreInputErrorsNamingTheField) {
  const std::string strategy = errorOf(R"(<KinsolSolver strategy="newton"/>)");
  EXPECT_NE(strategy.find("strategy"), std::string::npos) << strategy;
  EXPECT_NE(strategy.find("linesearch"), std::string::npos) << strategy;  // lists the allowed words
  const std::string tolerance = errorOf(R"(<DynamicRelaxationSolver forceTolerance="-1"/>)");
  EXPECT_NE(tolerance.find("forceTolerance"), std::string::npos) << tolerance;
  const std::string mass = errorOf(R"(<DynamicRelaxationSolver massSafety="0.5"/>)");
  EXPECT_NE(mass.find("massSafety"), std::string::npos) << mass;
  const std::string iterations = errorOf(R"(<ConjugateGradientSolver maxIterations="0"/>)");
  EXPECT_NE(iterations.find("maxIterations"), std::string::npos) << iterations;
  const std::string gradient = errorOf(R"(<ConjugateGradientSolver gradient="central"/>)");
  EXPECT_NE(gradient.find("forwardDifference"), std::string::npos) << gradient;
  const std::string step = errorOf(R"(<ConjugateGradientSolver differenceStep="1e-8m"/>)");
  EXPECT_NE(step.find("differenceStep"), std::string::npos) << step;
  const std::string fraction = errorOf(R"(<KinsolSolver detFFraction="0.95"/>)");
  EXPECT_NE(fraction.find("detFFraction"), std::string::npos) << fraction;
  for (const std::string& e : {strategy, tolerance, mass, iterations, gradient, step, fraction})
    EXPECT_NE(e.find("solver.xml:2"), std::string::npos) << "file:line in " << e;
}

}  // namespace
}  // namespace sutura
