#pragma once
// What mesh loaders and generators share: they own a TetMesh, made in init(), checked
// (TetMesh::validate) and summarised by a quality report (an info message, which
// `sutura check` prints).
#include "framework/core/Component.h"
#include "framework/mechanics/MeshProvider.h"
#include "framework/mechanics/TetMesh.h"

namespace sutura {

class MeshSource : public Component, public MeshProvider {
 public:
  const TetMesh& mesh() const override { return mesh_; }
  const MeshQuality& quality() const { return quality_; }

 protected:
  // Validates, computes the quality report and reports it; a MeshError keeps its file:line
  // and gets this component's path and `field`.
  void setMesh(TetMesh mesh, const std::string& field);
  // Runs a reader and turns its errors into errors of this component (field `field`),
  // keeping the mesh file's file:line when the error has one.
  template <class Read>
  TetMesh guardedRead(const std::string& field, Read&& read) const {
    try {
      return read();
    } catch (const InputError& e) {
      rethrowAsOwn(e, field);
    }
  }
  [[noreturn]] void rethrowAsOwn(const InputError& e, const std::string& field) const;
  // Multiplies every coordinate by `factor` (unit conversion: 0.001 for a file in mm).
  static void scale(TetMesh& mesh, double factor);
  // Fails (naming `field`) when the file does not exist or is not a regular file.
  void requireReadableFile(const BaseData& field, const std::string& path) const;

 private:
  TetMesh mesh_;
  MeshQuality quality_;
};

}  // namespace sutura
