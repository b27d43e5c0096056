#include "components/exporters/ResultsCollection.h"

#include "components/exporters/ExporterSupport.h"
#include "framework/io/VtuWriter.h"

namespace sutura {
namespace {

void writeCollection(RunContext& context, const std::string& restKind, const std::string& stageKind,
                     const char* fileName) {
  std::vector<PvdEntry> entries;
  for (const OutputRecord& o : context.outputs())
    if (o.kind == restKind)
      entries.push_back({0.0, o.file, o.stage.empty() ? "rest" : "rest (" + o.stage + ")"});
  if (entries.size() > 1) entries.resize(1);  // one shape before the first stage
  for (const OutputRecord& o : context.outputs())
    if (o.kind == stageKind) entries.push_back({static_cast<double>(entries.size()), o.file, o.stage});
  if (entries.empty()) return;
  writeTextFile(context.outputFile(fileName), pvdCollection(entries));
  context.recordOutput({"", "collection", fileName});
}

}  // namespace

void writeResultsCollections(RunContext& context) {
  writeCollection(context, "rest", "volume", kResultsCollection);
  writeCollection(context, "restSurface", "surface", kSkinCollection);
}

}  // namespace sutura
