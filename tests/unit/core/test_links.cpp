// Links between components and between fields: explicit paths, resolved after parsing,
// type-checked, cycles rejected; init runs link targets first.
#include "CoreTestSupport.h"

using namespace sutura;
using namespace sutura::test;

namespace {

TestProbe& probe(Scene& scene, const std::string& path) {
  Node* node = &scene.root();
  std::string rest = path;
  for (std::size_t slash; (slash = rest.find('/')) != std::string::npos; rest = rest.substr(slash + 1))
    node = node->child(rest.substr(0, slash));
  return *dynamic_cast<TestProbe*>(node->component(rest));
}

}  // namespace

TEST(Links, ByNameByPathAndFromTheParent) {
  auto scene = loadAndInit(R"(<Scene>
  <TestProbe name="a" peer="@b"/>
  <TestProbe name="b" peer="@sub/c"/>
  <Node name="sub">
    <TestProbe name="c" peer="@/e"/>
    <TestProbe name="d" peer="@../b"/>
  </Node>
  <TestProbe name="e"/>
</Scene>)");
  EXPECT_EQ(probe(*scene, "a").peer.get(), &probe(*scene, "b"));
  EXPECT_EQ(probe(*scene, "b").peer.get(), &probe(*scene, "sub/c"));
  EXPECT_EQ(probe(*scene, "sub/c").peer.get(), &probe(*scene, "e"));
  EXPECT_EQ(probe(*scene, "sub/d").peer.get(), &probe(*scene, "b"));
}

TEST(Links, NoImplicitSearchUpTheTree) {
  // "b" is in the parent node, not in "sub": a bare name does not climb.
  std::string e = errorOfScene(R"(<Scene>
  <TestProbe name="b"/>
  <Node name="sub">
    <TestProbe name="c" peer="@b"/>
  </Node>
</Scene>)");
  EXPECT_CONTAINS(
      e, "test.xml:4: TestProbe 'sub/c' field 'peer': link @b: no component or node 'b' in node /sub");
}

TEST(Links, FieldLinkReadsTheSourceValue) {
  auto scene = loadAndInit(R"(<Scene>
  <TestProbe name="a" number="@b.number" mode="@/b.mode"/>
  <TestProbe name="b" number="2.5" mode="exact"/>
</Scene>)");
  TestProbe& a = probe(*scene, "a");
  TestProbe& b = probe(*scene, "b");
  EXPECT_DOUBLE_EQ(a.number(), 2.5);
  EXPECT_TRUE(a.mode() == test::ProbeMode::Exact);
  EXPECT_EQ(a.number.source(), &b.number);
  b.number.setValue(4.0);  // the link reads, it does not copy
  EXPECT_DOUBLE_EQ(a.number(), 4.0);
}

TEST(Links, MissingTargetsSuggestNames) {
  EXPECT_CONTAINS(
      errorOfScene("<Scene>\n<TestProbe name=\"a\" peer=\"@bb\"/>\n<TestProbe name=\"b\"/>\n</Scene>"),
      "test.xml:2: TestProbe 'a' field 'peer': link @bb: no component or node 'bb' in the root node (did you mean b");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n<TestProbe name=\"a\" peer=\"@/nowhere/b\"/>\n</Scene>"),
                  "no node 'nowhere'");
  std::string e =
      errorOfScene("<Scene>\n<TestProbe name=\"a\" number=\"@b.numbr\"/>\n<TestProbe name=\"b\"/>\n</Scene>");
  EXPECT_CONTAINS(e, "test.xml:2:");
  EXPECT_CONTAINS(e, "has no field 'numbr' (did you mean number?)");
  EXPECT_CONTAINS(
      errorOfScene("<Scene>\n<TestProbe name=\"a\" number=\"@b\"/>\n<TestProbe name=\"b\"/>\n</Scene>"),
      "e.g. @component.field");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n<TestProbe name=\"a\" peer=\"@../x\"/>\n</Scene>"),
                  "'..' goes above the root node");
}

TEST(Links, WrongTypesAreErrors) {
  EXPECT_CONTAINS(
      errorOfScene("<Scene>\n<TestProbe name=\"a\" number=\"@b.mode\"/>\n<TestProbe name=\"b\"/>\n</Scene>"),
      "type mismatch: this field is a number, but TestProbe 'b' field 'mode' is a one of fast|exact");
  EXPECT_CONTAINS(
      errorOfScene(
          "<Scene>\n<TestProbe name=\"a\" peer=\"@v\"/>\n<TestNeedsValue name=\"v\" value=\"1\"/>\n</Scene>"),
      "names /v (TestNeedsValue), which is not a ");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n<TestProbe name=\"a\" peer=\"@n\"/>\n<Node name=\"n\"/>\n</Scene>"),
                  "names a node");
  EXPECT_CONTAINS(
      errorOfScene(
          "<Scene>\n<TestProbe name=\"a\" number=\"@v.probe\"/>\n<TestNeedsValue name=\"v\" value=\"1\"/>\n</Scene>"),
      "type mismatch");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n<TestProbe name=\"a\" peer=\"b\"/>\n</Scene>"),
                  "a link starts with '@'");
}

TEST(Links, LinkedValuesAreCheckedAgainstTheFieldsLimits) {
  std::string e = errorOfScene(
      "<Scene>\n<TestProbe name=\"a\" count=\"@v.big\"/>\n<TestNeedsValue name=\"v\" value=\"1\"/>\n</Scene>");
  EXPECT_CONTAINS(e, "test.xml:2: TestProbe 'a' field 'count': value 20 out of range");
  EXPECT_CONTAINS(e, "linked from /v.big");
}

TEST(Links, CyclesAreErrors) {
  EXPECT_CONTAINS(
      errorOfScene(
          "<Scene>\n<TestProbe name=\"a\" number=\"@b.number\"/>\n<TestProbe name=\"b\" number=\"@a.number\"/>\n</Scene>"),
      "field links form a cycle");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n<TestProbe name=\"a\" number=\"@a.number\"/>\n</Scene>"),
                  "cannot link to itself");
  std::string e = errorOfScene(
      "<Scene>\n<TestProbe name=\"a\" peer=\"@b\"/>\n<TestProbe name=\"b\" peer=\"@c\"/>\n<TestProbe name=\"c\" peer=\"@a\"/>\n</Scene>");
  EXPECT_CONTAINS(e, "component links form a cycle: /a.peer -> /b.peer -> /c.peer -> /a");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n<TestProbe name=\"a\" peer=\"@a\"/>\n</Scene>"),
                  "component links form a cycle");
}

TEST(Links, MissingRequiredField) {
  EXPECT_CONTAINS(
      errorOfScene("<Scene>\n<TestNeedsValue name=\"v\"/>\n</Scene>"),
      "test.xml:2: TestNeedsValue 'v' field 'value': missing required field 'value' (number): Must be given");
  // A link sets it.
  auto scene = loadAndInit(
      "<Scene>\n<TestNeedsValue name=\"v\" value=\"@w.value\"/>\n<TestNeedsValue name=\"w\" value=\"3\"/>\n</Scene>");
  EXPECT_DOUBLE_EQ(dynamic_cast<TestNeedsValue*>(scene->root().component("v"))->value(), 3.0);
}

TEST(Links, InitRunsLinkTargetsFirst) {
  TestProbe::initLog().clear();
  auto scene = loadAndInit(R"(<Scene>
  <TestProbe name="a" peer="@b"/>
  <TestProbe name="c"/>
  <TestProbe name="b" number="@d.number"/>
  <TestProbe name="d"/>
</Scene>)");
  EXPECT_EQ(TestProbe::initLog(), (std::vector<std::string>{"/d", "/b", "/a", "/c"}));
  for (Component* c : scene->components()) EXPECT_EQ(c->state(), ComponentState::Initialized);
}

TEST(Links, ProgrammaticScenesLinkToo) {
  Scene scene;
  Component& a = scene.create(scene.root(), "TestProbe", {{"peer", "@TestProbe2"}});
  Component& b = scene.create(scene.root(), "TestProbe");
  EXPECT_EQ(a.name(), "TestProbe");
  EXPECT_EQ(b.name(), "TestProbe2");
  scene.linkAndInit();
  EXPECT_EQ(dynamic_cast<TestProbe&>(a).peer.get(), &b);
  EXPECT_CONTAINS(inputErrorOf([&] {
                    scene.create(scene.root(), "TestProbe", {{"numbr", "1"}});
                  }),
                  "did you mean number");
}
