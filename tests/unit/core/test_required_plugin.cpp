// External component libraries: <RequiredPlugin name="sutura_example"/> loads
// lib/libsutura_example.so (tests/plugins/example) and its component becomes usable.
#include "CoreTestSupport.h"
#include "framework/core/PluginLoader.h"
#include "framework/core/RequiredPlugin.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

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
  EXPECT_CONTAINS(inputErrorOf([] { loadPlugin("a b", {}); }), "is not valid");
}

TEST(RequiredPlugin, SearchPathIsChosenByTheUserNeverByTheScene) {
  // Relative and empty entries of the environment are ignored; no scene folder is searched.
  ::setenv("SUTURA_PLUGIN_PATH", "/opt/one::relative:./here:/opt/two", 1);
  setPluginDirs({"/chosen"});
  std::vector<std::string> path = pluginSearchPath();
  ASSERT_EQ(path.size(), 4u);
  EXPECT_EQ(path[0], "/chosen");
  EXPECT_EQ(path[1], "/opt/one");
  EXPECT_EQ(path[2], "/opt/two");
  EXPECT_NE(path[3].find("lib"), std::string::npos);
  ::unsetenv("SUTURA_PLUGIN_PATH");
  setPluginDirs({});
}

TEST(RequiredPlugin, NoPluginsRefusesEveryPlugin) {
  setPluginsAllowed(false);
  EXPECT_CONTAINS(
      errorOfScene("<Scene>\n  <RequiredPlugin name=\"sutura_example\"/>\n</Scene>"),
      "test.xml:2: RequiredPlugin 'sutura_example' field 'name': plugin 'sutura_example' refused: "
      "plugins are switched off (--no-plugins)");
  setPluginsAllowed(true);
}

TEST(RequiredPlugin, UnsafeFilesAreRefusedBeforeLoading) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sutura-plugin-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "libx.so";
  std::ofstream(file) << "not a library\n";
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(pluginFileProblem(file.string()), "");
  fs::permissions(file, fs::perms::others_write, fs::perm_options::add);
  EXPECT_CONTAINS(pluginFileProblem(file.string()), "writable by other users");
  fs::permissions(file, fs::perms::others_write, fs::perm_options::remove);
  fs::permissions(file, fs::perms::group_write, fs::perm_options::add);
  EXPECT_CONTAINS(pluginFileProblem(file.string()), "writable by other users");
  EXPECT_CONTAINS(pluginFileProblem(dir.string()), "not a regular file");
  fs::permissions(file, fs::perms::group_write, fs::perm_options::remove);
  // Not an ELF library: refused from the file, before dlopen.
  setPluginDirs({dir.string()});
  EXPECT_CONTAINS(inputErrorOf([] { loadPlugin("x", {}); }), "is not a 64-bit ELF shared library");
  setPluginDirs({});
  fs::remove_all(dir);
}
