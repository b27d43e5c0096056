// Components run in document order, so a stage's rest shape and an exporter's state must
// come earlier in the scene. A link to a later state is refused when the scene is
// initialized, before any stage is solved, not after the earlier stages' solves.
#include <gtest/gtest.h>

#include <string>

#include "framework/core/SceneLoader.h"
#include "tests/support/InitError.h"

namespace sutura {
namespace {

// A stage on the block: its node `name`, with `stateAttributes` on its MechanicalState.
std::string stage(const std::string& name, const std::string& stateAttributes) {
  return "\n  <Node name=\"" + name + "\">" + R"(
    <NeoHookean mesh="@/block"/>
    <FixedConstraint mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block")" +
         stateAttributes + R"(/>
    <KinsolSolver/>
  </Node>)";
}

// Two stages on a block, `first` before `second`, with `extra` between them.
std::string twoStages(const std::string& firstState, const std::string& secondState,
                      const std::string& extra = "") {
  return R"(<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="1 1 1"/>)" +
         stage("first", firstState) + extra + stage("second", secondState) + "\n</Scene>";
}

std::string initError(const std::string& xml) { return test::initError(xml, "order.xml"); }

TEST(StageOrder, ARestShapeFromAnEarlierStageIsAccepted) {
  EXPECT_EQ(initError(twoStages("", " rest=\"@/first/state\"")), "");
}

TEST(StageOrder, ARestShapeFromALaterStageIsRefusedAtInit) {
  const std::string what = initError(twoStages(" rest=\"@/second/state\"", ""));
  EXPECT_NE(what.find("order.xml:6"), std::string::npos) << what;
  EXPECT_NE(what.find("field 'rest'"), std::string::npos) << what;
  EXPECT_NE(what.find("comes later in the scene"), std::string::npos) << what;
}

TEST(StageOrder, AnExporterBeforeItsStateIsRefusedAtInit) {
  for (const std::string exporter : {"VtuExporter", "SvgViewExporter"}) {
    SCOPED_TRACE(exporter);
    const std::string what = initError(twoStages("", "", "\n  <" + exporter + " state=\"@/second/state\"/>"));
    EXPECT_NE(what.find("order.xml:9"), std::string::npos) << what;
    EXPECT_NE(what.find("field 'state'"), std::string::npos) << what;
    EXPECT_NE(what.find("the exporter must come after it"), std::string::npos) << what;
    EXPECT_EQ(initError(twoStages("", "", "\n  <" + exporter + " state=\"@/first/state\"/>")), "");
  }
}

}  // namespace
}  // namespace sutura
