// <GmshLoader> and <VtkLoader> on good files: regions of every kind, both MSH versions,
// the three VTK layouts, tag arrays and names, scale, paths relative to the scene.
#include <gtest/gtest.h>

#include <cmath>

#include "components/loaders/GmshLoader.h"
#include "components/loaders/VtkLoader.h"
#include "framework/core/Scene.h"
#include "framework/io/VtuWriter.h"
#include "framework/mechanics/mesh/BoxMesh.h"
#include "framework/mechanics/mesh/CurveChains.h"
#include "framework/mechanics/mesh/SurfaceExtraction.h"
#include "framework/mechanics/mesh/VtkReader.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;

// A loader created in a scene "located" in tests/data/meshes, so that file names are relative to it.
struct Loaded {
  Scene scene;
  MeshSource* loader = nullptr;
  const TetMesh& mesh() const { return loader->mesh(); }
};

std::unique_ptr<Loaded> load(const std::string& type, const Fields& fields) {
  auto l = std::make_unique<Loaded>();
  l->scene.setFile(test::dataPath("meshes/scene.xml"));
  Fields f = fields;
  f.insert(f.begin(), {"name", "mesh"});
  l->loader = dynamic_cast<MeshSource*>(&l->scene.create(l->scene.root(), type, f));
  l->scene.linkAndInit();
  return l;
}

void expectGmshCube(const TetMesh& m) {
  EXPECT_NEAR(m.totalVolume(), 1.0, 1e-12);
  EXPECT_EQ(m.region("body").kind, RegionKind::Volume);
  EXPECT_EQ(m.region("body").tets.size(), static_cast<size_t>(m.tetCount()));
  EXPECT_NEAR(mesh::surfaceArea(m, m.region("zmin").triangles), 1.0, 1e-12);
  EXPECT_NEAR(mesh::surfaceArea(m, m.region("sides").triangles), 4.0, 1e-12);
  // Outward: the zmin triangles face −z.
  Vec3 total = Vec3::Zero();
  for (const auto& t : m.region("zmin").triangles) total += mesh::areaVector(m, t);
  EXPECT_LT((total - Vec3(0, 0, -1)).norm(), 1e-12);
  const mesh::CurveChain rim = mesh::singleChain(m.region("bottomRim"));
  EXPECT_TRUE(rim.closed);
  EXPECT_NEAR(mesh::curveLength(m, m.region("bottomRim").edges), 4.0, 1e-12);
  const mesh::CurveChain hook = mesh::singleChain(m.region("hook"));
  EXPECT_FALSE(hook.closed);
  EXPECT_NEAR(mesh::curveLength(m, m.region("hook").edges), 2.0, 1e-12);
  EXPECT_EQ(m.region("origin").kind, RegionKind::Points);
  ASSERT_EQ(m.region("origin").nodes.size(), 1u);
  EXPECT_EQ(m.points.col(m.region("origin").nodes[0]), Vec3::Zero());
  EXPECT_EQ(m.region("topCorners").nodes.size(), 4u);
  EXPECT_EQ(m.elementIds.size(), static_cast<size_t>(m.tetCount()));
}

TEST(GmshLoader, ReadsBothVersionsWithEveryRegionKind) {
  auto v41 = load("GmshLoader", {{"file", "cube_msh41.msh"}});
  auto v22 = load("GmshLoader", {{"file", "cube_msh22.msh"}});
  expectGmshCube(v41->mesh());
  expectGmshCube(v22->mesh());
  EXPECT_EQ(v41->mesh().nodeCount(), v22->mesh().nodeCount());
  EXPECT_EQ(v41->mesh().tetCount(), v22->mesh().tetCount());
  EXPECT_EQ(v41->mesh().regions.size(), 8u);
  EXPECT_GT(v41->loader->quality().minDihedralDegrees, 5.0);
}

TEST(GmshLoader, ScaleConvertsUnits) {
  auto mm = load("GmshLoader", {{"file", "cube_msh41.msh"}, {"scale", "0.001"}});
  EXPECT_NEAR(mm->mesh().totalVolume(), 1e-9, 1e-21);
}

TEST(GmshLoader, MissingFileNamesTheSceneField) {
  try {
    load("GmshLoader", {{"file", "nowhere.msh"}});
    FAIL() << "missing file accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "file");
    EXPECT_EQ(e.component(), "GmshLoader 'mesh'");
    EXPECT_NE(std::string(e.what()).find("nowhere.msh"), std::string::npos) << e.what();
  }
}

void expectTaggedCube(const TetMesh& m, bool named) {
  EXPECT_EQ(m.nodeCount(), 8);
  EXPECT_EQ(m.tetCount(), 6);
  EXPECT_NEAR(m.totalVolume(), 1.0, 1e-14);
  const Region& body = m.region(named ? "body" : "volume_1");
  EXPECT_EQ(body.tets.size(), 6u);
  const Region& bottom = m.region(named ? "bottom" : "surface_2");
  EXPECT_EQ(bottom.kind, RegionKind::Surface);
  ASSERT_EQ(bottom.triangles.size(), 2u);
  Vec3 total = Vec3::Zero();
  for (const auto& t : bottom.triangles) total += mesh::areaVector(m, t);
  EXPECT_LT((total - Vec3(0, 0, -1)).norm(), 1e-14);
  EXPECT_EQ(m.region("curve_3").edges.size(), 1u);
  EXPECT_EQ(m.region("points_4").nodes.size(), 1u);
}

TEST(VtkLoader, LegacyClassicAndVersion51AndXml) {
  for (const char* file : {"cube_tagged.vtk", "cube_tagged_v51.vtk", "cube_tagged.vtu"}) {
    SCOPED_TRACE(file);
    auto l = load("VtkLoader", {{"file", file}});
    expectTaggedCube(l->mesh(), false);
    EXPECT_FALSE(l->mesh().hasRegion("points_5"));  // point tags only when asked for
    auto named = load("VtkLoader", {{"file", file},
                                    {"cellTags", "region"},
                                    {"pointTags", "marker"},
                                    {"regionNames", "1=body 2=bottom 5=top"}});
    expectTaggedCube(named->mesh(), true);
    const Region& top = named->mesh().region("top");
    EXPECT_EQ(top.kind, RegionKind::Points);
    ASSERT_EQ(top.nodes.size(), 4u);
    for (int n : top.nodes) EXPECT_EQ(named->mesh().points(2, n), 1.0);
  }
}

TEST(VtkLoader, FieldErrors) {
  auto fieldOf = [](const Fields& f) {
    try {
      load("VtkLoader", f);
    } catch (const InputError& e) {
      return e.field() + " | " + e.what();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(fieldOf({{"file", "cube_tagged.vtk"}, {"cellTags", "material"}}).rfind("cellTags | ", 0), 0u);
  EXPECT_NE(fieldOf({{"file", "cube_tagged.vtk"}, {"cellTags", "material"}}).find("'quality', 'region'"),
            std::string::npos);
  EXPECT_EQ(fieldOf({{"file", "cube_tagged.vtk"}, {"pointTags", "displacement"}}).rfind("pointTags | ", 0),
            0u);  // 3 components
  EXPECT_EQ(fieldOf({{"file", "cube_tagged.vtk"}, {"regionNames", "1:body"}}).rfind("regionNames | ", 0), 0u);
  EXPECT_EQ(fieldOf({{"file", "cube_tagged.vtk"}, {"regionNames", "1=a 1=b"}}).rfind("regionNames | ", 0),
            0u);
  EXPECT_EQ(fieldOf({{"file", "cube_tagged.vtk"}, {"regionNames", "0=a"}}).rfind("regionNames | ", 0), 0u);
}

TEST(VtkLoader, RoundTripThroughTheVtuWriter) {
  const TetMesh box = mesh::makeBoxMesh(Vec3(0.1, 0.2, 0.3), Vec3(0.3, 0.2, 0.1), {3, 2, 2});
  VtuWriter writer(box.points);
  writer.setTetrahedra(box.tets);
  std::vector<int> material(box.tetCount());
  for (int t = 0; t < box.tetCount(); ++t) material[t] = box.points(0, box.tets[t][0]) < 0.2 ? 1 : 2;
  writer.addCellInts("material", material);
  const TetMesh back = mesh::parseVtu(writer.toString(VtuEncoding::Ascii), "written.vtu");
  ASSERT_EQ(back.nodeCount(), box.nodeCount());
  ASSERT_EQ(back.tetCount(), box.tetCount());
  EXPECT_EQ((back.points - box.points).cwiseAbs().maxCoeff(), 0.0);  // full precision
  EXPECT_EQ(back.tets, box.tets);
  EXPECT_EQ(back.region("volume_1").tets.size() + back.region("volume_2").tets.size(),
            static_cast<size_t>(box.tetCount()));
  EXPECT_THROW(mesh::parseVtu(writer.toString(VtuEncoding::Base64), "written.vtu"), MeshError);
}

}  // namespace
}  // namespace sutura
