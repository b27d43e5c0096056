#pragma once
// The model frame of docs/model.md in a scan's own coordinates: origin on the chest plane
// at the foot of the nipple's normal, y along the chest normal (anterior), z along "up"
// made normal to y, x = y × z (right-handed). `scale` converts the scan's unit to metres.
//   model point = scale · Axesᵀ (scan point - origin),  scan point = origin + Axes · model / scale.
#include <optional>
#include <string>

#include "framework/base/Types.h"

namespace sutura::scan {

struct ScanFrame {
  Vec3 origin = Vec3::Zero();    // scan units
  Mat3 axes = Mat3::Identity();  // columns: model x, y, z in scan coordinates (unit vectors)
  double scale = 1;              // scan unit -> m

  Vec3 toModel(const Vec3& p) const { return scale * (axes.transpose() * (p - origin)); }
  Vec3 toScan(const Vec3& q) const { return origin + axes * (q / scale); }
  Vec3 directionToScan(const Vec3& u) const { return axes * u; }

  // From the marks (scan coordinates); the problem (field name, message) when they do not
  // define a frame: a zero chest normal, an "up" along the normal.
  static std::optional<std::pair<std::string, std::string>> problem(const Vec3& chestNormal, const Vec3& up) {
    if (!(chestNormal.norm() > 0))
      return std::pair<std::string, std::string>{"chestNormal", "must not be zero"};
    const Vec3 y = chestNormal.normalized();
    if (!((up - up.dot(y) * y).norm() > 0.05 * up.norm()))
      return std::pair<std::string, std::string>{
          "up", "must not be (nearly) along chestNormal: it gives the model's z axis within the chest plane"};
    return std::nullopt;
  }
  static ScanFrame fromMarks(const Vec3& nipple, const Vec3& chestPoint, const Vec3& chestNormal,
                             const Vec3& up, double scale) {
    ScanFrame f;
    const Vec3 y = chestNormal.normalized();
    const Vec3 z = (up - up.dot(y) * y).normalized();
    f.axes.col(0) = y.cross(z);
    f.axes.col(1) = y;
    f.axes.col(2) = z;
    f.origin = nipple - (nipple - chestPoint).dot(y) * y;
    f.scale = scale;
    return f;
  }
};

}  // namespace sutura::scan
