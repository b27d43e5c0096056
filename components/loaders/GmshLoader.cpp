#include "components/loaders/GmshLoader.h"

#include "framework/mechanics/mesh/GmshReader.h"

#include "framework/base/Progress.h"

namespace sutura {

SUTURA_REGISTER_COMPONENT(
    GmshLoader, "GmshLoader", "loader",
    "Tetrahedral mesh from a Gmsh MSH 4.1 or 2.2 ASCII file, physical groups as regions");

void GmshLoader::init() {
  const std::string path = file().resolved();
  Progress::event(name(), "reading " + path);
  requireReadableFile(file, path);
  TetMesh mesh = guardedRead("file", [&] { return mesh::readGmsh(path); });
  scale(mesh, scaleField());
  setMesh(std::move(mesh), "file");
}

}  // namespace sutura
