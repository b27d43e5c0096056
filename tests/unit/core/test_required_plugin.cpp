// External component libraries: <RequiredPlugin name="sutura_example"/> loads
// lib/libsutura_example.so (tests/plugins/example) and its component becomes usable.
#include "CoreTestSupport.h"
#include "framework/core/PluginLoader.h"
#include "framework/core/RequiredPlugin.h"

using namespace sutura;
using namespace sutura::test;

// First: ctest runs each test in its own process, but a plain run of the program keeps
// the library loaded from one test to the next.
TEST(RequiredPlugin, ComponentsBeforeThePluginAreUnknown) {
  EXPECT_CONTAINS(
      errorOfScene("<Scene>\n<ExampleOutput/>\n<RequiredPlugin name=\"sutura_example\"/>\n</Scene>"),
      "test.xml:2: unknown component <ExampleOutput>");
}

TEST(RequiredPlugin, LoadsALibraryAndItsComponents) {
  auto scene = loadAndInit(R"(<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="out" value="2" mode="quadratic" direction="1 0 0"/>
</Scene>)");
  const ComponentInfo* info = Factory::instance().find("ExampleOutput");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->library, "sutura_example");
  EXPECT_TRUE(isPluginLoaded("sutura_example"));
  auto* plugin = dynamic_cast<RequiredPlugin*>(scene->root().component("sutura_example"));
  ASSERT_NE(plugin, nullptr);
  EXPECT_NE(plugin->loadedFile().find("libsutura_example.so"), std::string::npos);
  Component* out = scene->root().component("out");
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->findField("value")->valueText(), "2");
  EXPECT_EQ(out->summary(), (std::vector<std::string>{"reports quadratic value 2.000000"}));
  // Its fields are as strict as built-in ones.
  EXPECT_CONTAINS(
      errorOfScene(
          "<Scene>\n<RequiredPlugin name=\"sutura_example\"/>\n<ExampleOutput value=\"-1\"/>\n</Scene>"),
      "test.xml:3: ExampleOutput 'ExampleOutput' field 'value': value -1 out of range: must be >= 0");
}

TEST(RequiredPlugin, RequiredTwiceIsLoadedOnce) {
  auto scene = loadAndInit(R"(<Scene>
  <RequiredPlugin name="sutura_example"/>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput/>
</Scene>)");
  EXPECT_EQ(scene->components().size(), 2u);
}

TEST(RequiredPlugin, AMissingPluginIsAClearError) {
  std::string e = errorOfScene("<Scene>\n  <RequiredPlugin name=\"no_such_plugin\"/>\n</Scene>");
  EXPECT_CONTAINS(
      e,
      "test.xml:2: RequiredPlugin 'no_such_plugin' field 'name': plugin 'no_such_plugin' not found: no libno_such_plugin.so in");
  EXPECT_CONTAINS(e, "SUTURA_PLUGIN_PATH");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n  <RequiredPlugin/>\n</Scene>"), "which plugin?");
  EXPECT_CONTAINS(errorOfScene("<Scene>\n  <RequiredPlugin name=\"..-x\"/>\n</Scene>"), "may not contain");
  EXPECT_CONTAINS(inputErrorOf([] { loadPlugin("a b", "", {}); }), "is not valid");
}

TEST(RequiredPlugin, SearchPathStartsWithTheEnvironment) {
  ::setenv("SUTURA_PLUGIN_PATH", "/opt/one::/opt/two", 1);
  std::vector<std::string> path = pluginSearchPath("/scenes");
  ASSERT_GE(path.size(), 4u);
  EXPECT_EQ(path[0], "/opt/one");
  EXPECT_EQ(path[1], "/opt/two");
  EXPECT_EQ(path[2], "/scenes");
  EXPECT_NE(path[3].find("lib"), std::string::npos);
  ::unsetenv("SUTURA_PLUGIN_PATH");
}
