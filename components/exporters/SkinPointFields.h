#pragma once
// Optional interface of a mesh provider that knows per-node quantities of a solved shape
// which the mesh alone cannot give, e.g. how far each skin node lies from a surface the
// provider was built from (a scan). VtuExporter adds them as point arrays to the skin file
// of every stage on that mesh; MetricsExporter writes their range over the skin nodes under
// "skinFields" in metrics.json. The exporters know nothing of what the quantities mean.
#include <string>
#include <vector>

#include "framework/base/Types.h"

namespace sutura {

struct SkinPointField {
  std::string name;            // point array name, unique
  std::string unit;            // SI, e.g. "m"
  std::vector<double> values;  // one per node of the provider's mesh, finite
};

class SkinPointFields {
 public:
  virtual ~SkinPointFields() = default;
  // For node positions x (3 per node of the provider's mesh, model frame, m).
  virtual std::vector<SkinPointField> skinPointFields(const Vector& x) const = 0;
};

}  // namespace sutura
