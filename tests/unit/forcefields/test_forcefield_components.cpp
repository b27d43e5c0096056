// The force-field components: parameters (either pair of material constants), defaults
// with their documented values, region checks with the component's path and field, and the
// terms they build on the stage's rest configuration.
#include <gtest/gtest.h>

#include <string>

#include "components/forcefields/ChassaignacLayerForceField.h"
#include "components/forcefields/GravityForceField.h"
#include "components/forcefields/NeoHookeanForceField.h"
#include "components/forcefields/RelaxedSkinMembrane.h"
#include "components/forcefields/SkinMembraneForceField.h"
#include "framework/core/Scene.h"
#include "framework/mechanics/MeshProvider.h"

namespace sutura {
namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;

struct Built {
  std::unique_ptr<Scene> scene = std::make_unique<Scene>();
  Component* component = nullptr;
  const TetMesh& mesh() const { return dynamic_cast<MeshProvider*>(scene->root().component("box"))->mesh(); }
};

Built build(const std::string& type, Fields fields) {
  Built b;
  b.scene->create(b.scene->root(), "BoxGenerator",
                  {{"name", "box"}, {"size", "0.02 0.03 0.04"}, {"divisions", "2 1 2"}});
  fields.insert(fields.begin(), {"mesh", "@box"});
  b.component = &b.scene->create(b.scene->root(), type, fields);
  b.scene->linkAndInit();
  return b;
}

// The InputError of building `type` with `fields`, or a test failure.
InputError errorOf(const std::string& type, const Fields& fields) {
  try {
    build(type, fields);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << type << " accepted bad fields";
  return InputError("none");
}

TEST(ForceFieldComponents, NeoHookeanMaterialPairs) {
  {
    auto b = build("NeoHookean", {{"mu", "1000"}, {"lambda", "5000"}});
    auto& ff = dynamic_cast<NeoHookeanForceField&>(*b.component);
    EXPECT_EQ(ff.parameters().mu, 1000.0);
    EXPECT_EQ(ff.parameters().lambda, 5000.0);
    auto term = ff.makeTerm(b.mesh());
    EXPECT_EQ(term->elementCount(), b.mesh().tetCount());
    EXPECT_EQ(term->label(), "NeoHookean");
  }
  {
    auto b = build("NeoHookean", {{"youngModulus", "2000"}, {"poissonRatio", "0.3"}});
    auto& ff = dynamic_cast<NeoHookeanForceField&>(*b.component);
    EXPECT_NEAR(ff.parameters().mu, 2000 / 2.6, 1e-12);
    EXPECT_NEAR(ff.parameters().lambda, 2000 * 0.3 / (1.3 * 0.4), 1e-9);
  }
  {  // defaults: E = 3 kPa, ν = 0.45 (docs/materials.md)
    auto b = build("NeoHookean", {});
    auto& ff = dynamic_cast<NeoHookeanForceField&>(*b.component);
    EXPECT_NEAR(ff.parameters().mu, 1034.48275862069, 1e-9);
    EXPECT_NEAR(ff.parameters().lambda, 9310.3448275862, 1e-8);
  }
  EXPECT_EQ(errorOf("NeoHookean", {{"mu", "1000"}, {"youngModulus", "3000"}}).field(), "youngModulus");
  EXPECT_EQ(errorOf("NeoHookean", {{"mu", "1000"}}).field(), "lambda");
  EXPECT_EQ(errorOf("NeoHookean", {{"mu", "-1"}, {"lambda", "1"}}).field(), "mu");
  EXPECT_EQ(errorOf("NeoHookean", {{"poissonRatio", "0.5"}}).field(), "poissonRatio");
}

TEST(ForceFieldComponents, RegionErrorsNameComponentFieldAndKnownRegions) {
  const InputError e = errorOf("NeoHookean", {{"region", "breast"}});
  EXPECT_EQ(e.field(), "region");
  EXPECT_EQ(e.component(), "NeoHookean 'NeoHookean'");
  const std::string what = e.what();
  EXPECT_NE(what.find("'breast'"), std::string::npos) << what;
  EXPECT_NE(what.find("its regions: all, boundary, xmax"), std::string::npos)
      << what;                                                               // none is close to 'breast'
  EXPECT_EQ(errorOf("NeoHookean", {{"region", "xmin"}}).field(), "region");  // a surface, not a volume
  EXPECT_EQ(errorOf("SkinMembrane", {{"region", "all"}}).field(), "region");
  EXPECT_EQ(errorOf("SkinMembrane", {}).field(), "region");  // required
  EXPECT_EQ(errorOf("ChassaignacLayer", {{"region", "ymin"}}).field(),
            "coefficient");  // required, no default
  EXPECT_EQ(errorOf("Gravity", {{"region", "ymin"}}).field(), "region");
}

TEST(ForceFieldComponents, SkinMembraneMaterialAndTerm) {
  {
    auto b = build("SkinMembrane", {{"region", "zmax"}});
    auto& ff = dynamic_cast<SkinMembraneForceField&>(*b.component);
    EXPECT_NEAR(ff.parameters().mu, 56e3 * 1.55e-3 / 3, 1e-12);  // E = 56 kPa, h = 1.55 mm, ν = 0.5
    EXPECT_NEAR(ff.parameters().lambda, 2 * ff.parameters().mu, 1e-12);
    auto term = ff.makeTerm(b.mesh());
    EXPECT_EQ(term->elementCount(), static_cast<int>(b.mesh().region("zmax").triangles.size()));
  }
  {
    auto b =
        build("SkinMembrane",
              {{"region", "zmax"}, {"youngModulus", "1e5"}, {"thickness", "2e-3"}, {"poissonRatio", "0.25"}});
    auto& ff = dynamic_cast<SkinMembraneForceField&>(*b.component);
    EXPECT_NEAR(ff.parameters().mu, 1e5 * 2e-3 / 2.5, 1e-12);
    EXPECT_NEAR(ff.parameters().lambda, 1e5 * 2e-3 * 0.25 / (1 - 0.0625), 1e-12);
  }
  {
    auto b = build("SkinMembrane", {{"region", "zmax"}, {"mu", "29"}, {"lambda", "58"}});
    EXPECT_EQ(dynamic_cast<SkinMembraneForceField&>(*b.component).parameters().mu, 29.0);
  }
  EXPECT_EQ(errorOf("SkinMembrane", {{"region", "zmax"}, {"mu", "29"}, {"thickness", "1e-3"}}).field(),
            "thickness");
  EXPECT_EQ(errorOf("SkinMembrane", {{"region", "zmax"}, {"thickness", "0"}}).field(), "thickness");
}

TEST(ForceFieldComponents, SkinMembraneWrinklingChoosesTheEnergy) {
  auto plain = build("SkinMembrane", {{"region", "zmax"}});
  auto exact = dynamic_cast<SkinMembraneForceField&>(*plain.component).makeTerm(plain.mesh());
  EXPECT_NE(dynamic_cast<SkinMembraneTerm*>(exact.get()), nullptr);  // default: the paper's membrane
  auto relaxedScene = build("SkinMembrane", {{"region", "zmax"}, {"wrinkling", "relaxed"}});
  auto relaxed = dynamic_cast<SkinMembraneForceField&>(*relaxedScene.component).makeTerm(relaxedScene.mesh());
  ASSERT_NE(dynamic_cast<RelaxedSkinMembraneTerm*>(relaxed.get()), nullptr);
  EXPECT_EQ(relaxed->elementCount(), exact->elementCount());
  EXPECT_EQ(errorOf("SkinMembrane", {{"region", "zmax"}, {"wrinkling", "bent"}}).field(), "wrinkling");
}

TEST(ForceFieldComponents, GravityAndChassaignacTerms) {
  {
    auto b = build("Gravity", {{"density", "950"}});
    auto& ff = dynamic_cast<GravityForceField&>(*b.component);
    auto term = ff.makeTerm(b.mesh());
    const auto& g = dynamic_cast<const GravityTerm&>(*term);
    EXPECT_NEAR(g.totalMass(), 950 * 0.02 * 0.03 * 0.04, 1e-12);
    EXPECT_EQ(g.acceleration(), Vec3(0, 0, -9.81));
  }
  {
    auto b = build("ChassaignacLayer", {{"region", "ymin"}, {"coefficient", "500"}});
    auto term = dynamic_cast<ChassaignacLayerForceField&>(*b.component).makeTerm(b.mesh());
    const auto& c = dynamic_cast<const ChassaignacTerm&>(*term);
    EXPECT_EQ(c.coefficient(), 500.0);
    EXPECT_EQ(c.epsilon(), 1e-4);
    EXPECT_EQ(c.elementCount(), static_cast<int>(b.mesh().region("ymin").triangles.size()));
  }
}

TEST(ForceFieldComponents, TermsAreBuiltOnTheStageRestShape) {
  auto b = build("NeoHookean", {});
  auto& ff = dynamic_cast<NeoHookeanForceField&>(*b.component);
  TetMesh rest = b.mesh();
  rest.points *= 2.0;  // e.g. the sutured shape of a previous stage
  auto term = ff.makeTerm(rest);
  const auto& nh = dynamic_cast<const NeoHookeanTerm&>(*term);
  double volume = 0;
  for (int e = 0; e < nh.elementCount(); ++e) volume += nh.restVolume(e);
  EXPECT_NEAR(volume, 8 * 0.02 * 0.03 * 0.04, 1e-15);
  // A rest shape of another mesh is an error of the component, naming its mesh field.
  TetMesh other = b.mesh();
  other.points.conservativeResize(3, other.nodeCount() + 1);
  other.points.col(other.nodeCount() - 1).setZero();
  try {
    ff.makeTerm(other);
    FAIL() << "rest shape of another mesh accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "mesh");
  }
  // An inverted rest element is a MeshError of the component, naming the tetrahedron.
  TetMesh inverted = b.mesh();
  std::swap(inverted.tets[2][1], inverted.tets[2][2]);
  try {
    ff.makeTerm(inverted);
    FAIL() << "inverted rest tetrahedron accepted";
  } catch (const MeshError& e) {
    EXPECT_EQ(e.component(), ff.label());
    EXPECT_NE(std::string(e.what()).find("tetrahedron 2 has non-positive rest volume"), std::string::npos)
        << e.what();
  }
}

// The components check the stage's rest elements before their terms see them (the terms
// only assert): a degenerate element is a MeshError of the component.
TEST(ForceFieldComponents, DegenerateRestElementsAreMeshErrorsOfTheComponent) {
  {
    auto b = build("Gravity", {});
    TetMesh inverted = b.mesh();
    std::swap(inverted.tets[0][1], inverted.tets[0][2]);
    const auto& ff = dynamic_cast<const GravityForceField&>(*b.component);
    EXPECT_THROW(ff.makeTerm(inverted), MeshError);
  }
  for (const std::string type : {"SkinMembrane", "ChassaignacLayer"}) {
    Fields fields{{"region", "zmax"}};
    if (type == "ChassaignacLayer") fields.push_back({"coefficient", "500"});
    auto b = build(type, fields);
    TetMesh flat = b.mesh();
    const auto& tri = flat.region("zmax").triangles.front();
    flat.points.col(tri[1]) = flat.points.col(tri[0]);  // a triangle of zero area
    try {
      dynamic_cast<const EnergyComponent&>(*b.component).makeTerm(flat);
      ADD_FAILURE() << type << " accepted a triangle of zero rest area";
    } catch (const MeshError& e) {
      EXPECT_EQ(e.field(), "region") << type;
      EXPECT_NE(std::string(e.what()).find("zero rest area"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sutura
