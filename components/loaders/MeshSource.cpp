#include "components/loaders/MeshSource.h"

#include <filesystem>

#include "framework/mechanics/mesh/RegionChecks.h"

namespace sutura {

void MeshSource::rethrowAsOwn(const InputError& e, const std::string& field) const {
  const std::string f = e.field().empty() ? field : e.field();
  SourceLocation where = e.where();
  std::string message = e.message();
  // No line in the mesh file (a missing file, a wrong option such as an unknown tag
  // array): point at the scene's field and name the mesh file in the message.
  if (where.line == 0) {
    if (!where.file.empty()) message = where.file + ": " + message;
    where = location();
    if (BaseData* d = findField(f); d && !d->givenAt().text().empty()) where = d->givenAt();
  }
  if (dynamic_cast<const MeshError*>(&e)) throw MeshError(message, where, label(), f);
  throw InputError(message, where, label(), f);
}

void MeshSource::setMesh(TetMesh mesh, const std::string& field) {
  try {
    mesh.validate();
  } catch (const InputError& e) {
    rethrowAsOwn(e, field);
  }
  quality_ = mesh.quality();
  mesh_ = std::move(mesh);
  info(describeMesh(mesh_, quality_));
  for (const std::string& w : mesh::regionWarnings(mesh_)) warn(w);
}

void MeshSource::scale(TetMesh& mesh, double factor) {
  if (factor != 1.0) mesh.points *= factor;
}

void MeshSource::requireReadableFile(const BaseData& field, const std::string& path) const {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(field, "file not found: " + path);
  if (!std::filesystem::is_regular_file(path, ec)) fail(field, "not a regular file: " + path);
}

}  // namespace sutura
