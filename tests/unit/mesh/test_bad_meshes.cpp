// Every bad mesh file under tests/data/meshes/bad/ (globbed: *.msh, *.vtk, *.vtu, also in
// subfolders) gives a MeshError that names the file, a line and the loader component;
// never a crash nor another exception.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "framework/core/Scene.h"
#include "tests/support/TestPaths.h"

namespace sutura {
namespace {

// What is known of some files beyond the general rule; every file of the folder is
// tested whether it is listed here or not (the folder is globbed, so a new bad mesh is
// tested as soon as it is added).
struct BadFile {
  const char* file;
  int line;           // expected line in the mesh file; 0: any line >= 1
  const char* words;  // expected in the message
};

const std::vector<BadFile>& knownBadFiles() {
  static const std::vector<BadFile> files = {
      {"truncated.msh", 0, "truncated"},
      {"truncated41.msh", 0, "truncated"},
      {"bad_number.msh", 8, "1x"},
      {"out_of_range_node.msh", 13, "node 9"},
      {"out_of_range_node41.msh", 19, "node 5"},
      {"unknown_element_type.msh", 13, "unknown Gmsh element type 99"},
      {"second_order.msh", 13, "not supported"},
      {"no_tetrahedra.msh", 0, "no tetrahedra"},
      {"inverted.msh", 13, "inverted"},
      {"degenerate.msh", 13, "degenerate"},
      {"truncated.vtk", 0, "truncated"},
      {"binary.vtk", 3, "binary"},
      {"out_of_range_node.vtk", 11, "point 7"},
      {"unknown_cell_type.vtk", 11, "unknown VTK cell type 99"},
      {"hexahedron.vtk", 11, "hexahedron"},
      {"tagged_quad.vtk", 11, "quad"},
      {"no_tetrahedra.vtk", 0, "no tetrahedra"},
      {"inverted.vtk", 11, "inverted"},
      {"non_integer_tags.vtk", 17, "not an integer"},
      {"malformed.vtu", 0, "malformed XML"},
      {"binary.vtu", 12, "ascii"},
      {"truncated.vtu", 15, "out of range"},
      {"out_of_range_node.vtu", 13, "point 9"},
      {"no_tetrahedra.vtu", 0, "no tetrahedra"},
      {"inverted.vtu", 13, "inverted"},
  };
  return files;
}

// The loader for a file, by extension ("" for a file no loader reads).
std::string loaderFor(const std::string& file) {
  const std::string ext = std::filesystem::path(file).extension().string();
  if (ext == ".msh") return "GmshLoader";
  if (ext == ".vtk" || ext == ".vtu") return "VtkLoader";
  return "";
}

// Every mesh file under tests/data/meshes/bad/ (and its subfolders), relative to it.
std::vector<std::string> badMeshFiles() {
  const std::filesystem::path root = test::dataPath("meshes/bad");
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.is_regular_file() && !loaderFor(e.path().string()).empty())
      out.push_back(std::filesystem::relative(e.path(), root).generic_string());
  std::sort(out.begin(), out.end());
  return out;
}

// Each file: MeshError (never another exception, never a crash), naming the file, a line
// >= 1 of it and the loader component; for the known ones, also the line and words.
TEST(BadMesh, EveryFileOfTheFolderIsAMeshErrorWithFileAndLine) {
  const std::vector<std::string> files = badMeshFiles();
  EXPECT_GE(files.size(), knownBadFiles().size());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const BadFile* known = nullptr;
    for (const BadFile& b : knownBadFiles())
      if (file == b.file) known = &b;
    Scene scene;
    scene.setFile(test::dataPath("meshes/bad/scene.xml"));
    std::vector<std::pair<std::string, std::string>> fields = {{"name", "mesh"}, {"file", file}};
    if (file == "non_integer_tags.vtk") fields.push_back({"cellTags", "region"});
    const std::string loader = loaderFor(file);
    scene.create(scene.root(), loader, fields);
    try {
      scene.linkAndInit();
      ADD_FAILURE() << file << " was accepted";
    } catch (const MeshError& e) {
      const std::string what = e.what();
      EXPECT_NE(e.where().file.find(std::filesystem::path(file).filename().string()), std::string::npos)
          << what;
      if (known && known->line > 0) {
        EXPECT_EQ(e.where().line, known->line) << what;
      } else {
        EXPECT_GE(e.where().line, 1) << what;
      }
      EXPECT_EQ(e.component(), loader + " 'mesh'") << what;
      if (known) {
        EXPECT_NE(what.find(known->words), std::string::npos) << what;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << file << ": not a MeshError: " << e.what();
    }
  }
}

// The table above names only files that exist (a renamed file is not silently untested).
TEST(BadMesh, KnownFilesExist) {
  const std::vector<std::string> files = badMeshFiles();
  for (const BadFile& b : knownBadFiles())
    EXPECT_NE(std::find(files.begin(), files.end(), b.file), files.end()) << b.file;
}

}  // namespace
}  // namespace sutura
