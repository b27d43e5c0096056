// The mechanics components in an XML scene: fields parsed from attributes, links, the
// mesh quality report as an info message, and errors that point at the scene's line.
#include <gtest/gtest.h>

#include "components/constraints/PlaneConstraint.h"
#include "framework/core/SceneLoader.h"
#include "framework/mechanics/ConstraintComponent.h"
#include "framework/mechanics/EnergyComponent.h"
#include "framework/mechanics/MeshProvider.h"

namespace sutura {
namespace {

const char* kScene = R"(<Scene>
  <BoxGenerator name="box" size="0.04 0.02 0.02" divisions="4 2 2"/>
  <Node name="stage">
    <NeoHookean name="tissue" mesh="@/box" youngModulus="3000" poissonRatio="0.45"/>
    <Gravity mesh="@/box" density="1000"/>
    <SkinMembrane mesh="@/box" region="zmax" mu="29" lambda="58"/>
    <ChassaignacLayer mesh="@/box" region="ymin" coefficient="500"/>
    <FixedConstraint name="wall" mesh="@/box" region="xmin"/>
    <PlaneConstraint name="trunk" mesh="@/box" region="ymin" point="0 0 0" normal="0 1 0" priority="1"/>
    <PlaneConstraint name="suture" mesh="@/box" region="xmax" axisPoint="0.04 0 0" angle="15"/>
    <KnittingConstraint mesh="@/box" slave="ymax_zmax" master="xmax_ymax" startRegion="xmax_ymax_zmax" priority="2"/>
    <StickConstraint mesh="@/box" slave="xmin_ymax" master="xmin"/>
  </Node>
</Scene>
)";

TEST(MechanicsSceneXml, EveryComponentLoadsLinksAndBuilds) {
  auto scene = loadSceneFromString(kScene, "mechanics.xml");
  scene->linkAndInit();
  Node* stage = scene->root().child("stage");
  ASSERT_NE(stage, nullptr);
  const TetMesh& mesh = dynamic_cast<MeshProvider*>(scene->root().component("box"))->mesh();
  EXPECT_EQ(stage->findComponent<EnergyComponent>().size(), 4u);
  ASSERT_EQ(stage->findComponent<ConstraintComponent>().size(), 5u);
  for (EnergyComponent* e : stage->findComponent<EnergyComponent>())
    EXPECT_GT(e->makeTerm(mesh)->elementCount(), 0);
  ConstraintSet set(mesh);
  for (ConstraintComponent* c : stage->findComponent<ConstraintComponent>()) c->addConditions(set, mesh);
  set.build();
  EXPECT_LT(set.residuals(set.map().apply(Vector::Zero(set.map().reducedSize()))).maxResidual, 1e-15);
  EXPECT_EQ(set.precedence("PlaneConstraint 'stage/trunk'"), 1);
  // The knitted curve's far end is on the wall: the knitting (priority 2) wins there.
  ASSERT_EQ(set.notes().size(), 1u);
  EXPECT_NE(set.notes()[0].find("FixedConstraint 'stage/wall': fix condition dropped on 1 node"),
            std::string::npos)
      << set.notes()[0];
  // The box's quality report is an info message of the box.
  bool reported = false;
  for (const auto& m : scene->messages().all())
    reported = reported || m.text.find("worst aspect ratio") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(MechanicsSceneXml, ErrorsPointAtTheLineOfTheAttribute) {
  std::string xml = kScene;
  xml.replace(xml.find("region=\"zmax\""), 13, "region=\"skin\"");
  try {
    auto scene = loadSceneFromString(xml, "mechanics.xml");
    scene->linkAndInit();
    FAIL() << "unknown region accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "mechanics.xml");
    EXPECT_EQ(e.where().line, 6);
    EXPECT_EQ(e.field(), "region");
    EXPECT_NE(std::string(e.what()).find("SkinMembrane"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sutura
