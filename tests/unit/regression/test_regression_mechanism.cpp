// The regression mechanism on small in-memory data: the list file, reference files at full
// precision, and the comparison's pass/fail decisions (no scene is run here).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <limits>

#include "framework/base/Error.h"
#include "framework/regression/RegressionCompare.h"
#include "framework/regression/RegressionList.h"
#include "framework/regression/SceneSnapshot.h"

namespace sutura {
namespace {

SceneSnapshot smallSnapshot() {
  SceneSnapshot s;
  s.scene = "tiny";
  s.file = "tiny.xml";
  s.version = "0.1.0";
  s.overrides = {"stage/Gravity.density=1100"};
  StageSnapshot st;
  st.name = "stage";
  st.converged = true;
  st.message = "force below tolerance";
  st.solver = "KinsolSolver forceTolerance=1e-08";
  st.nodes = 3;
  st.tetrahedra = 0;
  st.positions.resize(9);
  // Values that a short decimal print would not keep exactly.
  st.positions << 0.1, 1.0 / 3.0, -2.0 / 7.0, 1e-300, 0.04, std::nextafter(0.04, 1.0), 5e-324, -0.0,
      0.07000000000000001;
  st.scalars = {{"energy.total", -1.2345678901234567e-5}, {"volume", 6.4e-5}, {"minDetF", 0.87654321}};
  st.iterations = 7;
  st.info = {{"residualNorm", 1e-10}};
  s.stages.push_back(st);
  return s;
}

TEST(RegressionReference, RoundTripIsBitExact) {
  const SceneSnapshot s = smallSnapshot();
  const SceneSnapshot back = parseReference(formatReference(s), "tiny.ref");
  ASSERT_EQ(back.stages.size(), 1u);
  const StageSnapshot& a = s.stages[0];
  const StageSnapshot& b = back.stages[0];
  EXPECT_EQ(back.scene, "tiny");
  EXPECT_EQ(back.version, "0.1.0");
  EXPECT_EQ(back.overrides, s.overrides);
  EXPECT_EQ(b.solver, a.solver);
  EXPECT_EQ(b.message, a.message);
  EXPECT_EQ(b.nodes, 3);
  ASSERT_EQ(b.positions.size(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(b.positions[i], a.positions[i]) << "coordinate " << i;
    EXPECT_EQ(std::signbit(b.positions[i]), std::signbit(a.positions[i]));
  }
  ASSERT_EQ(b.scalars.size(), a.scalars.size());
  for (std::size_t i = 0; i < a.scalars.size(); ++i) EXPECT_EQ(b.scalars[i], a.scalars[i]);
  EXPECT_EQ(b.iterations, 7);
  EXPECT_EQ(b.info, a.info);
  // Written again, the text is the same: --update can tell "unchanged".
  EXPECT_EQ(formatReference(back), formatReference(s));
  const auto rows = compareSnapshots(s, back, RegressionTolerance{0, 0});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, RegressionStatus::Pass);
  EXPECT_EQ(rows[0].maxAbsDiff, 0.0);
}

TEST(RegressionReference, FileWriteAndRead) {
  const auto dir = std::filesystem::temp_directory_path() / ("sutura-ref-test-" + std::to_string(::getpid()));
  const std::string path = (dir / "tiny.ref").string();
  writeReferenceFile(path, smallSnapshot());
  const SceneSnapshot back = readReferenceFile(path);
  EXPECT_EQ(back.stages.at(0).positions[1], 1.0 / 3.0);
  std::filesystem::remove_all(dir);
}

TEST(RegressionReference, TruncatedOrForeignFilesAreErrors) {
  std::string text = formatReference(smallSnapshot());
  const std::string truncated = text.substr(0, text.find("\n1 "));
  EXPECT_THROW(parseReference(truncated, "t.ref"), InputError);
  EXPECT_THROW(parseReference("hello\n", "t.ref"), InputError);
  std::string bad = text;
  bad.replace(bad.find("0 0.1"), 5, "0 0.1x");
  try {
    parseReference(bad, "t.ref");
    FAIL() << "a bad number was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.ref:"), std::string::npos) << e.what();
  }
}

TEST(RegressionCompare, PerturbedPositionFails) {
  const SceneSnapshot reference = smallSnapshot();
  SceneSnapshot run = reference;
  run.stages[0].positions[4] += 1e-6;  // one coordinate moves by 1 µm
  const auto rows = compareSnapshots(reference, run, RegressionTolerance{1e-9, 1e-9});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, RegressionStatus::Fail);
  EXPECT_NEAR(rows[0].maxAbsDiff, 1e-6, 1e-15);
  EXPECT_NE(rows[0].detail.find("node 1"), std::string::npos) << rows[0].detail;
}

TEST(RegressionCompare, ToleranceIsHonoured) {
  const SceneSnapshot reference = smallSnapshot();
  SceneSnapshot run = reference;
  run.stages[0].positions[4] += 1e-6;
  // Absolute tolerance just above and just below the difference.
  EXPECT_EQ(compareSnapshots(reference, run, {1.01e-6, 0})[0].status, RegressionStatus::Pass);
  EXPECT_EQ(compareSnapshots(reference, run, {0.99e-6, 0})[0].status, RegressionStatus::Fail);
  // Relative tolerance: against the body size (bounding-box diagonal of the reference).
  const Eigen::Map<const Eigen::Matrix3Xd> p(reference.stages[0].positions.data(), 3, 3);
  const double size = (p.rowwise().maxCoeff() - p.rowwise().minCoeff()).norm();
  EXPECT_EQ(compareSnapshots(reference, run, {0, 1.01e-6 / size})[0].status, RegressionStatus::Pass);
  EXPECT_EQ(compareSnapshots(reference, run, {0, 0.99e-6 / size})[0].status, RegressionStatus::Fail);
  EXPECT_NEAR(compareSnapshots(reference, run, {1, 1})[0].maxRelDiff, 1e-6 / size, 1e-12);
}

TEST(RegressionCompare, PerturbedScalarFailsByRelativeTolerance) {
  const SceneSnapshot reference = smallSnapshot();
  SceneSnapshot run = reference;
  run.stages[0].scalars[0].second *= 1 + 1e-5;  // energy 1e-5 relative
  EXPECT_EQ(compareSnapshots(reference, run, {0, 1e-4})[0].status, RegressionStatus::Pass);
  const auto rows = compareSnapshots(reference, run, {0, 1e-6});
  EXPECT_EQ(rows[0].status, RegressionStatus::Fail);
  EXPECT_NE(rows[0].detail.find("energy.total"), std::string::npos) << rows[0].detail;
  EXPECT_NEAR(rows[0].maxRelDiff, 1e-5, 1e-12);
}

TEST(RegressionCompare, FailedSolveIsAFailureEvenWhenPositionsMatch) {
  const SceneSnapshot reference = smallSnapshot();
  SceneSnapshot run = reference;
  run.stages[0].converged = false;
  run.stages[0].message = "maximum iterations reached";
  const auto rows = compareSnapshots(reference, run, {1, 1});
  EXPECT_EQ(rows[0].status, RegressionStatus::Fail);
  EXPECT_NE(rows[0].detail.find("did not converge"), std::string::npos);
  EXPECT_FALSE(allPassed(rows));
}

TEST(RegressionCompare, MissingStageOrChangedMeshFails) {
  const SceneSnapshot reference = smallSnapshot();
  SceneSnapshot run = reference;
  run.stages[0].name = "other";
  auto rows = compareSnapshots(reference, run, {1, 1});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, RegressionStatus::Fail);
  EXPECT_EQ(rows[1].status, RegressionStatus::Fail);
  run = reference;
  run.stages[0].nodes = 2;
  run.stages[0].positions.conservativeResize(6);
  EXPECT_EQ(compareSnapshots(reference, run, {1, 1})[0].status, RegressionStatus::Fail);
  const std::string table = formatRegressionTable(compareSnapshots(reference, run, {1, 1}));
  EXPECT_NE(table.find("FAIL"), std::string::npos);
  EXPECT_NE(table.find("tiny"), std::string::npos);
}

TEST(RegressionCompare, IterationGrowthPastTheFactorFails) {
  // Default 1.5x + 2: the reference took 7, so 12 pass (12.5 allowed) and 13 fail, with
  // identical positions (a slowed-down Newton that still lands on the same equilibrium).
  const SceneSnapshot reference = smallSnapshot();
  SceneSnapshot run = reference;
  const RegressionTolerance tolerance{1e-9, 1e-9};
  EXPECT_EQ(tolerance.allowedIterations(7), 12.5);
  for (int n : {1, 7, 12}) {
    run.stages[0].iterations = n;
    EXPECT_EQ(compareSnapshots(reference, run, tolerance)[0].status, RegressionStatus::Pass) << n;
  }
  run.stages[0].iterations = 13;
  const auto rows = compareSnapshots(reference, run, tolerance);
  EXPECT_EQ(rows[0].status, RegressionStatus::Fail);
  EXPECT_NE(rows[0].detail.find("13 solver iterations, the reference took 7"), std::string::npos)
      << rows[0].detail;
  EXPECT_NE(rows[0].detail.find("1.5x+2"), std::string::npos) << rows[0].detail;
  EXPECT_EQ(rows[0].iterations, 13);
  EXPECT_EQ(rows[0].referenceIterations, 7);
  const std::string table = formatRegressionTable(rows);
  EXPECT_NE(table.find("13 (ref 7)"), std::string::npos) << table;
  // A stricter factor from the list: 1x + 0 allows no growth at all.
  RegressionTolerance strict{1, 1};
  ASSERT_TRUE(parseIterationTolerance("1x+0", strict));
  run.stages[0].iterations = 8;
  EXPECT_EQ(compareSnapshots(reference, run, strict)[0].status, RegressionStatus::Fail);
  run.stages[0].iterations = 7;
  EXPECT_EQ(compareSnapshots(reference, run, strict)[0].status, RegressionStatus::Pass);
  // A reference without an iteration count, or a run without one, fails.
  SceneSnapshot noCount = reference;
  noCount.stages[0].iterations = -1;
  EXPECT_EQ(compareSnapshots(noCount, reference, tolerance)[0].status, RegressionStatus::Fail);
  EXPECT_EQ(compareSnapshots(reference, noCount, tolerance)[0].status, RegressionStatus::Fail);
}

TEST(RegressionReference, IterationToleranceAndFormatOneAreRead) {
  RegressionTolerance t;
  EXPECT_EQ(formatIterationTolerance(t), "1.5x+2");
  for (const std::string bad : {"1.5", "x+2", "1.5x+", "0.5x+2", "1.5x+-1", "1.5x2", "ax+2", "1.5x+2z"})
    EXPECT_FALSE(parseIterationTolerance(bad, t)) << bad;
  ASSERT_TRUE(parseIterationTolerance("2x+0.5", t));
  EXPECT_EQ(t.iterationFactor, 2.0);
  EXPECT_EQ(t.iterationSlack, 0.5);
  // The reference header keeps the tolerance it was written with.
  SceneSnapshot s = smallSnapshot();
  s.tolerance = t;
  const std::string text = formatReference(s);
  EXPECT_NE(text.find("iterations=2x+0.5"), std::string::npos) << text;
  EXPECT_NE(text.find("\niterations 7\n"), std::string::npos) << text;
  EXPECT_EQ(parseReference(text, "t.ref").tolerance.iterationFactor, 2.0);
  // Format 1 kept the count as an info line: read as the stage's iterations.
  std::string v1 = formatReference(smallSnapshot());
  v1.replace(v1.find("sutura-reference 2"), 18, "sutura-reference 1");
  v1.replace(v1.find("iterations 7\n"), 13, "info iterations 7\n");
  const SceneSnapshot old = parseReference(v1, "v1.ref");
  EXPECT_EQ(old.stages.at(0).iterations, 7);
  for (const auto& [k, v] : old.stages[0].info) EXPECT_NE(k, "iterations");
}

TEST(RegressionList, ParsesBlocksDefaultsAndExclusions) {
  const std::string text =
      "# a comment\n"
      "scenes ../scenes\n"
      "references refs\n"
      "tolerance abs=1e-6 rel=1e-5\n"
      "\n"
      "scene a   # trailing comment\n"
      "  suite full\n"
      "  stages suture gravity\n"
      "  tolerance rel=1e-3 iterations=2x+1\n"
      "  set suture/tissue.mu=1000\n"
      "  set gravity/weight.density=1100\n"
      "scene b\n"
      "  file a.xml\n"
      "exclude c   takes an hour to run\n";
  const RegressionList list = parseRegressionList(text, "r.list", "/base/tests");
  EXPECT_EQ(list.sceneDir, "/base/scenes");
  EXPECT_EQ(list.referenceDir, "/base/tests/refs");
  ASSERT_EQ(list.entries.size(), 2u);
  const RegressionEntry& a = list.entries[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.scenePath, "/base/scenes/a.xml");
  EXPECT_EQ(a.suite, RegressionSuite::Full);
  EXPECT_EQ(a.stages, (std::vector<std::string>{"suture", "gravity"}));
  EXPECT_EQ(a.tolerance.absolute, 1e-6);
  EXPECT_EQ(a.tolerance.relative, 1e-3);
  EXPECT_EQ(a.tolerance.iterationFactor, 2.0);
  EXPECT_EQ(a.tolerance.iterationSlack, 1.0);
  EXPECT_EQ(a.overrides.size(), 2u);
  const RegressionEntry& b = list.entries[1];
  EXPECT_EQ(b.scenePath, "/base/scenes/a.xml");
  EXPECT_EQ(b.suite, RegressionSuite::Quick);
  EXPECT_TRUE(b.stages.empty());
  EXPECT_EQ(b.tolerance.relative, 1e-5);
  EXPECT_EQ(b.tolerance.iterationFactor, 1.5);  // the default, 1.5x + 2
  EXPECT_EQ(b.tolerance.iterationSlack, 2.0);
  ASSERT_EQ(list.exclusions.size(), 1u);
  EXPECT_EQ(list.exclusions[0].reason, "takes an hour to run");
  EXPECT_EQ(list.referencePath(b), "/base/tests/refs/b.ref");
  EXPECT_NE(list.findExclusion("c"), nullptr);
}

TEST(RegressionList, BadListsNameTheLine) {
  const std::vector<std::pair<std::string, int>> bad = {
      {"suite quick\n", 1},                             // outside a scene block
      {"scene a\nscene a\n", 2},                        // duplicate
      {"scene a\n  tolerance abs=x\n", 2},              // bad number
      {"scene a\n  tolerance abs=-1\n", 2},             // negative
      {"scene a\n  tolerance iterations=1.5\n", 2},     // not FACTORx+SLACK
      {"scene a\n  tolerance iterations=0.9x+2\n", 2},  // a factor below 1
      {"scene a\n  suite fast\n", 2},                   // unknown suite
      {"exclude a\n", 1},                               // no reason
      {"scene a\n  colour red\n", 2},                   // unknown keyword
      {"scene a\nscenes x\n", 2},                       // folders after scenes
      {"scene a\n  set nothing\n", 2},                  // not path.field=value
  };
  for (const auto& [text, line] : bad) {
    try {
      parseRegressionList(text, "r.list", "/x");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, line) << text << " -> " << e.what();
      EXPECT_EQ(e.where().file, "r.list");
    }
  }
}

}  // namespace
}  // namespace sutura
