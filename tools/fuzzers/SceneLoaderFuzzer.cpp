// libFuzzer harness for the scene loader: any input must load, link and init, or fail with
// an InputError; anything else (a crash, a sanitizer report, another exception, a hang) is a
// defect. Lines at the start of the input of the form "--set X" become overrides.
// Built and run by tools/fuzz (target scene_loader); not part of the test suite.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "framework/core/Component.h"
#include "framework/core/SceneLoader.h"

namespace sutura::fuzz {

enum class FuzzMode { Linear, Quadratic };
SUTURA_ENUM_WORDS(FuzzMode, {FuzzMode::Linear, "linear"}, {FuzzMode::Quadratic, "quadratic"})

// Fields of every kind, registered also under the names the seed scenes use, so that the
// seeds reach field parsing and linking.
class FuzzProbe : public Component {
 public:
  Data<double> value{this, "value", 1.0, "A length", "m", NonNegative()};
  Data<int> repeat{this, "repeat", 1, "An integer", InRange(0, 1000)};
  Data<Vec3> direction{this, "direction", Vec3(0, 0, 1), "Three numbers"};
  Data<FuzzMode> mode{this, "mode", FuzzMode::Linear, "A word"};
  Data<bool> converge{this, "converge", true, "A boolean"};
  Data<std::vector<int>> indices{this, "indices", {}, "Indices", NonNegative()};
  Data<std::vector<double>> list{this, "list", {}, "Numbers", Length(2)};
  Data<std::vector<std::string>> words{this, "words", {}, "Words"};
  Data<FilePath> input{this, "input", FilePath(), "A path"};
  Data<std::string> text{this, "text", "", "Text", NonEmpty()};
  Link<Component> other{this, "other", "Any component"};
  Link<FuzzProbe> peer{this, "peer", "Another probe"};
  Link<Node> nodeLink{this, "node", "A node"};
};

class FuzzNeeds : public Component {
 public:
  RequiredLink<FuzzProbe> mesh{this, "mesh", "A probe"};
  RequiredData<double> required{this, "required", "A number", Positive()};
  void init() override {
    if (mesh->value() > 1e6) fail(mesh->value, "too large");
  }
};

SUTURA_REGISTER_COMPONENT(FuzzProbe, "FuzzProbe", "fuzz", "Fields of every kind");
SUTURA_REGISTER_COMPONENT(FuzzProbe, "ExampleOutput", "fuzz", "Fields of every kind (seed name)");
SUTURA_REGISTER_COMPONENT(FuzzNeeds, "FuzzNeeds", "fuzz", "Required fields");
SUTURA_REGISTER_COMPONENT(FuzzNeeds, "MechanicalState", "fuzz", "Required fields (seed name)");

// A folder with two files relative includes can reach: one good, one including itself.
std::string sceneFolder() {
  static const std::string dir =
      [] {
        const char* given = std::getenv("SUTURA_FUZZ_DIR");
        std::filesystem::path d =
            given ? std::filesystem::path(given)
                  : std::filesystem::temp_directory_path() / ("sutura-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::ofstream(d / "part.xml")
            << "<Scene><FuzzProbe name=\"part\" value=\"2\"/><Node name=\"n\"/></Scene>\n";
        std::ofstream(d / "loop.xml") << "<Scene><Include file=\"loop.xml\"/></Scene>\n";
        return d.string();
      }();
  return dir;
}

}  // namespace sutura::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sutura;
  std::string input(reinterpret_cast<const char*>(data), size);
  LoadOptions options;
  options.allowPlugins = false;
  std::size_t start = 0;
  try {
    while (input.compare(start, 6, "--set ") == 0 && options.overrides.size() < 8) {
      std::size_t end = input.find('\n', start);
      if (end == std::string::npos) end = input.size();
      options.overrides.push_back(parseFieldOverride(input.substr(start + 6, end - start - 6)));
      start = std::min(end + 1, input.size());
    }
    auto scene = loadSceneFromString(input.substr(start), fuzz::sceneFolder() + "/fuzz.xml", options);
    scene->link();
    scene->init();
  } catch (const InputError&) {
    // The expected outcome for bad input.
  }
  return 0;
}
