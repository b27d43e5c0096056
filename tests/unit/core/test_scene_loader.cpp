// The XML scene loader: malformed input, unknown names with suggestions, names, includes
// and --set overrides. Every error names file:line.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "CoreTestSupport.h"

using namespace sutura;
using namespace sutura::test;
namespace fs = std::filesystem;

namespace {

// A fresh folder for scene files written by one test.
class SceneFolder {
 public:
  SceneFolder() {
    dir_ = fs::temp_directory_path() / ("sutura-loader-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~SceneFolder() { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

std::string loadError(const std::string& xml, const LoadOptions& options = {}) {
  return inputErrorOf([&] { loadSceneFromString(xml, "/scenes/test.xml", options); });
}

}  // namespace

TEST(SceneLoader, BuildsTheTreeInDocumentOrder) {
  auto scene = loadAndInit(R"(<?xml version="1.0"?>
<!-- a comment -->
<Scene>
  <TestProbe name="a"/>
  <Node name="stage">
    <TestProbe/>
    <TestProbe/>
    <TestProbe name="TestProbe"/>
  </Node>
</Scene>)");
  ASSERT_EQ(scene->components().size(), 4u);
  Node* stage = scene->root().child("stage");
  ASSERT_NE(stage, nullptr);
  EXPECT_EQ(stage->path(), "/stage");
  // Unnamed components take their type, made unique; a name given later keeps its name.
  EXPECT_EQ(stage->components()[0]->name(), "TestProbe2");
  EXPECT_EQ(stage->components()[1]->name(), "TestProbe3");
  EXPECT_EQ(stage->components()[2]->name(), "TestProbe");
  EXPECT_FALSE(stage->components()[0]->nameField().isSet());
  EXPECT_EQ(stage->components()[2]->location().text(), "/scenes/test.xml:8");
  EXPECT_EQ(scene->components()[0]->label(), "TestProbe 'a'");
}

TEST(SceneLoader, MalformedXmlNamesTheLine) {
  EXPECT_CONTAINS(loadError("<Scene>\n  <TestProbe name=\"a\">\n</Scene>\n"),
                  "/scenes/test.xml:2: XML error");
  EXPECT_CONTAINS(loadError("<Scene>\n<TestProbe name=\"a\" name=\"b\"/>\n</Scene>"),
                  "test.xml:2: XML error");
  EXPECT_CONTAINS(loadError("<Scene>\n<TestProbe number=1/>\n</Scene>"), "test.xml:2: XML error");
  EXPECT_CONTAINS(loadError(""), "test.xml:1: the scene file is empty");
  EXPECT_CONTAINS(loadError("  \n\n"), "the scene file is empty");
  EXPECT_CONTAINS(loadError(std::string("<Scene>\n\0</Scene>", 17)),
                  "test.xml:2: the file contains a NUL byte");
  EXPECT_CONTAINS(loadError("<!-- only a comment -->"), "no <Scene> element");
  EXPECT_CONTAINS(loadError("<Scen/>"), "test.xml:1: the root element must be <Scene>, not <Scen>");
  EXPECT_CONTAINS(loadError("<Scene/>\n<Scene/>"), "test.xml:2: a scene file has one root element");
  EXPECT_CONTAINS(loadError("<Scene gravity=\"1\"/>"), "<Scene> takes no attributes");
  EXPECT_CONTAINS(loadError("<Scene>\n  hello\n</Scene>"), "unexpected text 'hello'");
  EXPECT_CONTAINS(loadError("<Scene>\n<TestProbe>\n  <TestProbe/>\n</TestProbe>\n</Scene>"),
                  "test.xml:3: <TestProbe> is a component and has no content");
  EXPECT_CONTAINS(loadError("<Scene>\n<Node name=\"a\"><Scene/></Node>\n</Scene>"),
                  "<Scene> is the root element only");
}

TEST(SceneLoader, DeepNestingIsAnErrorNotACrash) {
  std::string xml = "<Scene>";
  for (int k = 0; k < 5000; ++k) xml += "<Node name=\"n\">";
  EXPECT_CONTAINS(loadError(xml), "XML error");
}

TEST(SceneLoader, UnknownComponentsAndFieldsSuggestNames) {
  std::string e = loadError("<Scene>\n\n<TestProbee name=\"x\"/>\n</Scene>");
  EXPECT_CONTAINS(e, "/scenes/test.xml:3: unknown component <TestProbee> (did you mean TestProbe");
  EXPECT_CONTAINS(e, "sutura components");
  e = loadError("<Scene>\n<TestProbe name=\"p\"\n  numbr=\"1\"/>\n</Scene>");
  EXPECT_CONTAINS(e, "/scenes/test.xml:3: TestProbe 'p': unknown field 'numbr' (did you mean number?)");
  EXPECT_CONTAINS(e, "sutura help TestProbe");
  EXPECT_CONTAINS(loadError("<Scene>\n<Node nam=\"x\"/>\n</Scene>"),
                  "<Node> has one attribute, name; got 'nam' (did you mean name?)");
  EXPECT_CONTAINS(loadError("<Scene>\n<node name=\"x\"/>\n</Scene>"), "did you mean Node");
}

TEST(SceneLoader, NamesAreUniqueAndWellFormed) {
  EXPECT_CONTAINS(loadError("<Scene>\n<TestProbe name=\"a\"/>\n<TestProbe name=\"a\"/>\n</Scene>"),
                  "test.xml:3: duplicate name 'a' in the root node (first used at /scenes/test.xml:2)");
  EXPECT_CONTAINS(loadError("<Scene>\n<Node name=\"a\"/>\n<Node name=\"a\"/>\n</Scene>"),
                  "test.xml:3: duplicate name 'a'");
  EXPECT_CONTAINS(loadError("<Scene>\n<Node name=\"a\"/>\n<TestProbe name=\"a\"/>\n</Scene>"),
                  "test.xml:3: duplicate name 'a'");
  EXPECT_CONTAINS(
      loadError("<Scene>\n<Node name=\"s\"><TestProbe name=\"a\"/><TestProbe name=\"a\"/></Node>\n</Scene>"),
      "duplicate name 'a' in node /s");
  // The same name in two different nodes is fine.
  EXPECT_NO_THROW(
      loadAndInit("<Scene><Node name=\"s\"><TestProbe name=\"a\"/></Node><TestProbe name=\"a\"/></Scene>"));
  EXPECT_CONTAINS(loadError("<Scene>\n<TestProbe name=\"a.b\"/>\n</Scene>"),
                  "test.xml:2: TestProbe 'TestProbe': name 'a.b' may not contain");
  EXPECT_CONTAINS(loadError("<Scene>\n<Node name=\"a/b\"/>\n</Scene>"), "may not contain");
  EXPECT_CONTAINS(loadError("<Scene>\n<TestProbe name=\"\"/>\n</Scene>"), "a name cannot be empty");
  EXPECT_CONTAINS(loadError("<Scene>\n<Node/>\n</Scene>"), "test.xml:2: a <Node> needs a name");
}

TEST(SceneLoader, IncludesSpliceTheOtherScene) {
  SceneFolder folder;
  folder.write("parts/materials.xml",
               "<Scene>\n  <TestProbe name=\"m\" number=\"7\" file=\"mesh.msh\"/>\n</Scene>\n");
  std::string main =
      folder.write("main.xml",
                   "<Scene>\n  <Node name=\"stage\">\n    <Include file=\"parts/materials.xml\"/>\n"
                   "    <TestProbe name=\"p\" number=\"@m.number\"/>\n  </Node>\n</Scene>\n");
  auto scene = loadScene(main);
  scene->linkAndInit();
  auto* m = dynamic_cast<TestProbe*>(scene->root().child("stage")->component("m"));
  ASSERT_NE(m, nullptr);
  EXPECT_DOUBLE_EQ(m->number(), 7.0);
  // Paths resolve against the folder of the file that wrote them.
  EXPECT_EQ(m->file().resolved(), (folder.dir() / "parts/mesh.msh").string());
  EXPECT_EQ(m->location().file, (fs::path(main).parent_path() / "parts/materials.xml").string());
  EXPECT_EQ(m->location().line, 2);
  EXPECT_DOUBLE_EQ(dynamic_cast<TestProbe*>(scene->root().child("stage")->component("p"))->number(), 7.0);
}

TEST(SceneLoader, ErrorsInIncludedFilesNameBothPlaces) {
  SceneFolder folder;
  folder.write("bad.xml", "<Scene>\n\n  <TestProbe number=\"x\"/>\n</Scene>\n");
  std::string main = folder.write("main.xml", "<Scene>\n  <Include file=\"bad.xml\"/>\n</Scene>\n");
  std::string e = inputErrorOf([&] { loadScene(main); });
  EXPECT_CONTAINS(e, "bad.xml:3: TestProbe 'TestProbe' field 'number': 'x' is not a number (included from " +
                         main + ":2)");
  std::string missing = folder.write("missing.xml", "<Scene>\n  <Include file=\"nothere.xml\"/>\n</Scene>\n");
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene(missing); }), "missing.xml:2: included file");
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene(missing); }), "does not exist");
  std::string noFile = folder.write("nofile.xml", "<Scene>\n  <Include/>\n</Scene>\n");
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene(noFile); }), "nofile.xml:2: <Include> needs a file");
  std::string dir = folder.write("dir.xml", "<Scene>\n  <Include file=\".\"/>\n</Scene>\n");
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene(dir); }), "is a folder");
}

TEST(SceneLoader, IncludeCyclesAreErrors) {
  SceneFolder folder;
  folder.write("a.xml", "<Scene>\n  <Include file=\"b.xml\"/>\n</Scene>\n");
  folder.write("b.xml", "<Scene>\n  <TestProbe/>\n  <Include file=\"./a.xml\"/>\n</Scene>\n");
  std::string e = inputErrorOf([&] { loadScene((folder.dir() / "a.xml").string()); });
  EXPECT_CONTAINS(e, "b.xml:3: include cycle: ");
  EXPECT_CONTAINS(e, "a.xml -> ");
  std::string self = folder.write("self.xml", "<Scene>\n  <Include file=\"self.xml\"/>\n</Scene>\n");
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene(self); }), "self.xml:2: include cycle");
}

TEST(SceneLoader, MissingAndEmptyFiles) {
  SceneFolder folder;
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene((folder.dir() / "none.xml").string()); }), "does not exist");
  std::string empty = folder.write("empty.xml", "");
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene(empty); }), "empty.xml:1: the scene file is empty");
}

TEST(SceneLoader, OverridesSetFields) {
  LoadOptions options;
  options.overrides.push_back(parseFieldOverride("stage/p.number=2.5"));
  options.overrides.push_back(parseFieldOverride("/TestProbe.mode=exact"));
  options.overrides.push_back(parseFieldOverride("stage/p.count=@/TestProbe.count"));
  auto scene = loadAndInit(
      "<Scene><TestProbe count=\"4\"/><Node name=\"stage\"><TestProbe name=\"p\" number=\"1\"/></Node></Scene>",
      "/scenes/test.xml", options);
  auto* p = dynamic_cast<TestProbe*>(scene->root().child("stage")->component("p"));
  EXPECT_DOUBLE_EQ(p->number(), 2.5);
  EXPECT_EQ(p->count(), 4);
  EXPECT_TRUE(dynamic_cast<TestProbe*>(scene->root().component("TestProbe"))->mode() ==
              test::ProbeMode::Exact);
}

TEST(SceneLoader, OverridesThatNameNothingAreErrors) {
  const std::string xml = "<Scene><Node name=\"stage\"><TestProbe name=\"probe\"/></Node></Scene>";
  auto errorFor = [&](const std::string& set) {
    LoadOptions options;
    return inputErrorOf([&] {
      options.overrides.push_back(parseFieldOverride(set));
      loadSceneFromString(xml, "/scenes/test.xml", options);
    });
  };
  EXPECT_CONTAINS(errorFor("stag/probe.number=1"),
                  "--set 'stag/probe.number=1': no node 'stag' in the root node (did you mean stage?)");
  EXPECT_CONTAINS(errorFor("stage/prob.number=1"),
                  "no component 'prob' in node /stage (did you mean probe?)");
  EXPECT_CONTAINS(errorFor("stage/probe.numbr=1"),
                  "TestProbe 'stage/probe' has no field 'numbr' (did you mean number?)");
  EXPECT_CONTAINS(errorFor("stage.number=1"), "'stage' is a node");
  EXPECT_CONTAINS(
      errorFor("stage/probe.number=abc"),
      "--set stage/probe.number=abc: TestProbe 'stage/probe' field 'number': 'abc' is not a number");
  EXPECT_CONTAINS(errorFor("stage/probe.name=x"), "cannot be changed");
  EXPECT_CONTAINS(errorFor("stage/probe.number"), "no '='");
  EXPECT_CONTAINS(errorFor("number=1"), "no '.field'");
  EXPECT_CONTAINS(errorFor("stage/probe.=1"), "no field name");
  EXPECT_CONTAINS(errorFor(".number=1"), "no component");
}

TEST(SceneLoader, PluginsCanBeSwitchedOff) {
  LoadOptions options;
  options.allowPlugins = false;
  EXPECT_CONTAINS(loadError("<Scene>\n<RequiredPlugin name=\"x\"/>\n</Scene>", options),
                  "test.xml:2: <RequiredPlugin> is not allowed here");
}
