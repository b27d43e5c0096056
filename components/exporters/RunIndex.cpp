#include "components/exporters/RunIndex.h"

#include "components/exporters/HtmlReport.h"
#include "components/exporters/ResultsCollection.h"

namespace sutura {

void writeRunIndex(const Scene& scene, RunContext& context, const std::vector<std::string>& overrides) {
  writeResultsCollections(context);
  writeHtmlReport(scene, context, overrides);
}

}  // namespace sutura
