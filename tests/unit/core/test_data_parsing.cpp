// Strict parsing of field values, through the scene loader (so messages carry file:line).
#include "CoreTestSupport.h"

using namespace sutura;
using namespace sutura::test;

namespace {

// A scene with one probe named "p", attribute `attrs`, on line 2 of /scenes/test.xml.
std::string probeScene(const std::string& attrs) {
  return "<Scene>\n  <TestProbe name=\"p\" " + attrs + "/>\n</Scene>\n";
}

TestProbe& probeOf(Scene& scene) { return *dynamic_cast<TestProbe*>(scene.root().component("p")); }

}  // namespace

TEST(DataParsing, NumbersAreParsedWhole) {
  auto scene = loadAndInit(probeScene("number=\"1e-3\""));
  EXPECT_DOUBLE_EQ(probeOf(*scene).number(), 1e-3);
  EXPECT_TRUE(probeOf(*scene).number.isSet());
  EXPECT_FALSE(probeOf(*scene).count.isSet());
  EXPECT_DOUBLE_EQ(probeOf(*loadAndInit(probeScene("number=\" +2.5 \""))).number(), 2.5);

  std::string e = errorOfScene(probeScene("number=\"1e-3x\""));
  EXPECT_CONTAINS(e, "/scenes/test.xml:2: TestProbe 'p' field 'number': '1e-3x' is not a number");
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"1 2\"")), "expected one number");
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"\"")), "empty value");
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"inf\"")), "finite");
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"nan\"")), "field 'number'");
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"0x10\"")), "is not a number");
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"1e999\"")), "out of range");
}

TEST(DataParsing, LimitsAreChecked) {
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"-1\"")), "value -1 out of range: must be > 0");
  EXPECT_CONTAINS(errorOfScene(probeScene("number=\"0\"")), "must be > 0");
  EXPECT_CONTAINS(errorOfScene(probeScene("count=\"11\"")), "must be in [0, 10]");
  EXPECT_EQ(probeOf(*loadAndInit(probeScene("count=\"10\""))).count(), 10);
}

TEST(DataParsing, Integers) {
  EXPECT_EQ(probeOf(*loadAndInit(probeScene("count=\"7\""))).count(), 7);
  EXPECT_CONTAINS(errorOfScene(probeScene("count=\"3.5\"")), "'3.5' is not an integer");
  EXPECT_CONTAINS(errorOfScene(probeScene("count=\"99999999999\"")), "out of range");
}

TEST(DataParsing, Booleans) {
  EXPECT_TRUE(probeOf(*loadAndInit(probeScene("flag=\"true\""))).flag());
  EXPECT_TRUE(probeOf(*loadAndInit(probeScene("flag=\"1\""))).flag());
  EXPECT_FALSE(probeOf(*loadAndInit(probeScene("flag=\"0\""))).flag());
  EXPECT_CONTAINS(errorOfScene(probeScene("flag=\"yes\"")), "'yes' is not a boolean");
  EXPECT_CONTAINS(errorOfScene(probeScene("flag=\"True\"")), "is not a boolean");
}

TEST(DataParsing, VectorsCheckTheirLength) {
  auto scene = loadAndInit(probeScene("vector=\"1, 2.5 -3\""));
  EXPECT_EQ(probeOf(*scene).vector(), Vec3(1, 2.5, -3));
  EXPECT_CONTAINS(errorOfScene(probeScene("vector=\"1 2\"")), "expected 3 numbers, got 2");
  EXPECT_CONTAINS(errorOfScene(probeScene("vector=\"1 2 3 4\"")), "expected 3 numbers, got 4");
  EXPECT_CONTAINS(errorOfScene(probeScene("vector=\"1 2 x\"")), "'x' is not a number");
  EXPECT_CONTAINS(errorOfScene(probeScene("list=\"1,,2\"")), "missing element");
  EXPECT_CONTAINS(errorOfScene(probeScene("list=\"1, 2,\"")), "missing element");
  EXPECT_EQ(probeOf(*loadAndInit(probeScene("list=\"1 2 3 4 5\""))).list().size(), 5u);
  EXPECT_TRUE(probeOf(*loadAndInit(probeScene("list=\"  \""))).list().empty());
}

TEST(DataParsing, IndexLists) {
  auto scene = loadAndInit(probeScene("indices=\"0 4 2\""));
  EXPECT_EQ(probeOf(*scene).indices(), (std::vector<int>{0, 4, 2}));
  EXPECT_CONTAINS(errorOfScene(probeScene("indices=\"0 -1\"")), "element 1: value -1 out of range");
  EXPECT_CONTAINS(errorOfScene(probeScene("indices=\"0 1.5\"")), "element 1: '1.5' is not an integer");
}

TEST(DataParsing, EnumerationsListTheirWords) {
  EXPECT_TRUE(probeOf(*loadAndInit(probeScene("mode=\"exact\""))).mode() == test::ProbeMode::Exact);
  std::string e = errorOfScene(probeScene("mode=\"exakt\""));
  EXPECT_CONTAINS(e, "'exakt' is not one of fast|exact");
  EXPECT_CONTAINS(e, "did you mean exact");
  // The field prints, documents and defaults by the same words.
  auto scene = loadAndInit(probeScene("mode=\" exact \""));
  EXPECT_EQ(probeOf(*scene).mode.valueText(), "exact");
  EXPECT_EQ(probeOf(*scene).mode.defaultText(), "fast");
  EXPECT_EQ(probeOf(*scene).mode.typeName(), "one of fast|exact");
  EXPECT_STREQ(enumWord(test::ProbeMode::Fast), "fast");
}

TEST(DataParsing, PathsAreRelativeToTheScene) {
  auto scene = loadAndInit(probeScene("file=\"meshes/../mesh.msh\""), "/data/study/scene.xml");
  EXPECT_EQ(probeOf(*scene).file().text(), "meshes/../mesh.msh");
  EXPECT_EQ(probeOf(*scene).file().resolved(), "/data/study/mesh.msh");
  auto absolute = loadAndInit(probeScene("file=\"/elsewhere/m.msh\""), "/data/study/scene.xml");
  EXPECT_EQ(probeOf(*absolute).file().resolved(), "/elsewhere/m.msh");
}

TEST(DataParsing, TextAndEscapedAt) {
  auto scene = loadAndInit(probeScene("text=\"@@home\" words=\"a b,c\""));
  EXPECT_EQ(probeOf(*scene).text(), "@home");
  EXPECT_EQ(probeOf(*scene).words(), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(DataParsing, TheLineIsTheAttributesLine) {
  std::string xml =
      "<Scene>\n  <TestProbe name=\"p\"\n             count=\"2\"\n             number=\"abc\"/>\n</Scene>\n";
  EXPECT_CONTAINS(errorOfScene(xml), "test.xml:4: TestProbe 'p' field 'number'");
}

TEST(DataParsing, DefaultsAreDocumented) {
  const ComponentInfo* info = Factory::instance().find("TestProbe");
  ASSERT_NE(info, nullptr);
  std::vector<FieldDoc> docs = Factory::fieldDocs(*info);
  auto number = std::find_if(docs.begin(), docs.end(), [](const FieldDoc& d) { return d.name == "number"; });
  ASSERT_NE(number, docs.end());
  EXPECT_EQ(number->type, "number");
  EXPECT_EQ(number->defaultText, "1");
  EXPECT_EQ(number->unit, "m");
  EXPECT_EQ(number->constraint, "> 0");
  const ComponentInfo* needs = Factory::instance().find("TestNeedsValue");
  auto value = Factory::fieldDocs(*needs)[1];
  EXPECT_EQ(value.name, "value");
  EXPECT_TRUE(value.required);
}
