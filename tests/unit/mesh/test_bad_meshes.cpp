// Every bad mesh file under tests/data/meshes/bad/ gives a MeshError that names the file,
// the line (when there is one to name) and the loader component; never a crash.
#include <gtest/gtest.h>

#include "framework/core/Scene.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

struct BadFile {
  const char* file;
  int line;           // expected line in the mesh file; 0: any line >= 1
  const char* words;  // expected in the message
};

// The loader for a file, by extension.
const char* loaderFor(const std::string& file) {
  return file.find(".msh") != std::string::npos ? "GmshLoader" : "VtkLoader";
}

class BadMesh : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadMesh, IsAMeshErrorWithFileAndLine) {
  const BadFile& bad = GetParam();
  Scene scene;
  scene.setFile(test::dataPath("meshes/bad/scene.xml"));
  std::vector<std::pair<std::string, std::string>> fields = {{"name", "mesh"}, {"file", bad.file}};
  if (std::string(bad.file) == "non_integer_tags.vtk") fields.push_back({"cellTags", "region"});
  scene.create(scene.root(), loaderFor(bad.file), fields);
  try {
    scene.linkAndInit();
    FAIL() << bad.file << " was accepted";
  } catch (const MeshError& e) {
    const std::string what = e.what();
    EXPECT_NE(e.where().file.find(bad.file), std::string::npos) << what;
    if (bad.line > 0)
      EXPECT_EQ(e.where().line, bad.line) << what;
    else
      EXPECT_GE(e.where().line, 1) << what;
    EXPECT_EQ(e.component(), std::string(loaderFor(bad.file)) + " 'mesh'") << what;
    EXPECT_NE(what.find(bad.words), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadMesh,
    ::testing::Values(
        BadFile{"truncated.msh", 0, "truncated"}, BadFile{"truncated41.msh", 0, "truncated"},
        BadFile{"bad_number.msh", 8, "1x"}, BadFile{"out_of_range_node.msh", 13, "node 9"},
        BadFile{"out_of_range_node41.msh", 19, "node 5"},
        BadFile{"unknown_element_type.msh", 13, "unknown Gmsh element type 99"},
        BadFile{"second_order.msh", 13, "not supported"}, BadFile{"no_tetrahedra.msh", 0, "no tetrahedra"},
        BadFile{"inverted.msh", 13, "inverted"}, BadFile{"degenerate.msh", 13, "degenerate"},
        BadFile{"truncated.vtk", 0, "truncated"}, BadFile{"binary.vtk", 3, "binary"},
        BadFile{"out_of_range_node.vtk", 11, "point 7"},
        BadFile{"unknown_cell_type.vtk", 11, "unknown VTK cell type 99"},
        BadFile{"hexahedron.vtk", 11, "hexahedron"}, BadFile{"tagged_quad.vtk", 11, "quad"},
        BadFile{"no_tetrahedra.vtk", 0, "no tetrahedra"}, BadFile{"inverted.vtk", 11, "inverted"},
        BadFile{"non_integer_tags.vtk", 17, "not an integer"}, BadFile{"malformed.vtu", 0, "malformed XML"},
        BadFile{"binary.vtu", 12, "ascii"}, BadFile{"truncated.vtu", 15, "out of range"},
        BadFile{"out_of_range_node.vtu", 13, "point 9"}, BadFile{"no_tetrahedra.vtu", 0, "no tetrahedra"},
        BadFile{"inverted.vtu", 13, "inverted"}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.file;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

}  // namespace
}  // namespace sutura
