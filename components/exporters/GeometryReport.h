#pragma once
// Optional interface of a component (typically a mesh provider) that knows exact scalar
// quantities of its geometry which the mesh alone cannot give: a generator's analytic
// volumes, a removed volume, a design length. MetricsExporter writes them under
// "geometry" in metrics.json, keyed by the component's path, and prints them in its
// summary. The framework and the exporters know nothing of what the quantities mean.
//
//   class MyGenerator : public Component, public MeshProvider, public GeometryReport {
//     std::vector<ReportedQuantity> reportedQuantities() const override {
//       return {{"volume", v, "m^3", "exact volume of the solid"}};
//     }
//   };
#include <string>
#include <vector>

namespace sutura {

struct ReportedQuantity {
  std::string name;  // JSON key (camelCase), unique within one component
  double value = 0;  // in `unit`
  std::string unit;  // SI, e.g. "m^3"; empty when dimensionless
  std::string help;  // one line: what it is
};

class GeometryReport {
 public:
  virtual ~GeometryReport() = default;
  // Called after init(), so the quantities may depend on the component's fields.
  virtual std::vector<ReportedQuantity> reportedQuantities() const = 0;
};

}  // namespace sutura
