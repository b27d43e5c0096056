// Hostile input: scenes, meshes, lists and folders made to make sutura run foreign code,
// write or delete outside its results folder, crash, hang, exhaust memory, take wrong
// numbers, garble the terminal. Each case runs the program in a sandbox (HostileRunner.h)
// and asserts
//   - the exit code (only 0, 1, 2 or 3 are ever allowed; errors are 1 or 2),
//   - that the message names the file (and line where there is one),
//   - that nothing outside the results folder changed (and no partial folder remains),
//   - that it ended within its time and address-space bound, with a bounded output free of
//     terminal escape characters.
// Big inputs are generated here, in the sandbox, never committed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <thread>

#include "HostileRunner.h"

namespace sutura::hostile {
namespace {

namespace fs = std::filesystem;

std::string program() { return std::string(SUTURA_BINARY_DIR) + "/bin/sutura"; }
std::string exampleLibrary() { return std::string(SUTURA_BINARY_DIR) + "/lib/libsutura_example.so"; }
std::string dataDir() { return std::string(SUTURA_TEST_DATA_DIR); }

struct Case {
  std::string group;  // the defect class
  std::string name;
  // Writes the case's files into the sandbox; returns the arguments (paths absolute or
  // relative to work/).
  std::function<std::vector<std::string>(Sandbox&)> setup;
  int exit = 1;
  std::string needle;  // the output must contain it (the file, and line where there is one)
  std::vector<std::string> env = {};
  // Extra checks after the run (e.g. the user's files in a replaced folder are still there).
  std::function<void(const Sandbox&, const Outcome&)> check = {};
  double seconds = 20;
};

// How GoogleTest (and so ctest's test list) shows a case: its group and name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.group << "/" << c.name; }

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

// ---- templates ---------------------------------------------------------------------------

// A block that runs in a blink, with `extra` at the end of the scene.
std::string blockScene(const std::string& extra) {
  return "<Scene>\n"
         "  <BoxGenerator name=\"block\" size=\"0.04 0.04 0.04\" divisions=\"1 1 1\"/>\n"
         "  <Node name=\"gravity\">\n"
         "    <NeoHookean name=\"tissue\" mesh=\"@/block\" youngModulus=\"3000\" poissonRatio=\"0.45\"/>\n"
         "    <Gravity name=\"weight\" mesh=\"@/block\" density=\"1000\" acceleration=\"0 0 -9.81\"/>\n"
         "    <FixedConstraint name=\"base\" mesh=\"@/block\" region=\"zmin\"/>\n"
         "    <MechanicalState name=\"state\" mesh=\"@/block\"/>\n"
         "    <KinsolSolver name=\"solver\"/>\n"
         "  </Node>\n" +
         extra + "\n</Scene>\n";
}

// scene.xml requiring the plugin `name`, and the arguments that check it (then `extra`).
std::vector<std::string> checkPluginScene(Sandbox& s, const std::string& name,
                                          const std::vector<std::string>& extra = {}) {
  s.write("scene.xml", "<Scene>\n<RequiredPlugin name=\"" + name + "\"/>\n</Scene>\n");
  std::vector<std::string> args{"check", (s.in() / "scene.xml").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}
// The sandbox's plugins/ folder given on the command line.
std::vector<std::string> pluginDirArgs(const Sandbox& s) {
  return {"--plugin-dir", (s.in() / "plugins").string()};
}

std::string vtkLoaderScene(const std::string& file) {
  return "<Scene>\n  <VtkLoader name=\"mesh\" file=\"" + file + "\"/>\n</Scene>\n";
}
std::string gmshLoaderScene(const std::string& file) {
  return "<Scene>\n  <GmshLoader name=\"mesh\" file=\"" + file + "\"/>\n</Scene>\n";
}

// One tetrahedron, legacy VTK 3.0 (line 11 is the cell type).
std::string legacyTet(const std::string& cells = "CELLS 1 5\n4 0 1 2 3\n",
                      const std::string& types = "CELL_TYPES 1\n10\n", const std::string& tail = "") {
  return "# vtk DataFile Version 3.0\nhostile\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
         "0 0 0\n1 0 0\n0 1 0\n0 0 1\n" +
         cells + types + tail;
}
// Legacy VTK 5.1 with OFFSETS / CONNECTIVITY (OFFSETS on line 10).
std::string legacy51(const std::string& counts, const std::string& offsets, const std::string& connectivity) {
  return "# vtk DataFile Version 5.1\nhostile\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
         "0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS " +
         counts + "\nOFFSETS vtktypeint64\n" + offsets + "\nCONNECTIVITY vtktypeint64\n" + connectivity +
         "\nCELL_TYPES 1\n10\n";
}
// One tetrahedron, .vtu.
std::string vtuTet(const std::string& connectivity, const std::string& offsets, const std::string& types,
                   const std::string& piece = "NumberOfPoints=\"4\" NumberOfCells=\"1\"") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
         "<Piece " +
         piece +
         ">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
         "0 0 0 1 0 0 0 1 0 0 0 1\n</DataArray>\n</Points>\n<Cells>\n"
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n" +
         connectivity +
         "\n</DataArray>\n"
         "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n" +
         offsets +
         "\n</DataArray>\n"
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n" +
         types + "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}
// One tetrahedron, MSH 2.2 (the element on line 15).
std::string msh22(const std::string& names, const std::string& element) {
  return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n" + names +
         "$EndPhysicalNames\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n$Elements\n1\n" +
         element + "\n$EndElements\n";
}
const std::string kOneName = "1\n3 1 \"body\"\n";

// A regression list and its scene folder in in/reg/.
std::vector<std::string> regressionList(Sandbox& s, const std::string& entries, const std::string& ref = "") {
  s.write("reg/scenes/block.xml", blockScene(""));
  if (!ref.empty()) s.write("reg/references/block.ref", ref);
  fs::create_directories(s.in() / "reg/references");
  s.write("reg/list", "scenes scenes\nreferences references\n" + entries);
  return {"regress", "--list", (s.in() / "reg/list").string()};
}

// ---- the cases ---------------------------------------------------------------------------

std::vector<Case> pluginCases() {
  std::vector<Case> c;
  auto planted = [](Sandbox& s, const std::string& where) {
    fs::create_directories(s.in() / where);
    fs::copy_file(exampleLibrary(), s.in() / where / "libplanted.so");
  };
  c.push_back({"plugin",
               "scene_folder_not_searched",
               [planted](Sandbox& s) {
                 planted(s, ".");
                 return checkPluginScene(s, "planted");
               },
               1,
               "scene.xml:2",
               {},
               [](const Sandbox&, const Outcome& o) {
                 EXPECT_EQ(o.output.find("loaded plugin"), std::string::npos);
                 EXPECT_NE(o.output.find("never searched"), std::string::npos);
               }});
  c.push_back({"plugin", "included_folder_not_searched",
               [planted](Sandbox& s) {
                 planted(s, "parts");
                 s.write("parts/part.xml", "<Scene>\n<RequiredPlugin name=\"planted\"/>\n</Scene>\n");
                 s.write("scene.xml", "<Scene>\n<Include file=\"parts/part.xml\"/>\n</Scene>\n");
                 return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
               },
               1, "part.xml:2"});
  c.push_back({"plugin", "working_folder_not_searched",
               [](Sandbox& s) {
                 fs::copy_file(exampleLibrary(), s.work() / "libplanted.so");
                 return checkPluginScene(s, "planted");
               },
               1, "scene.xml:2"});
  c.push_back({"plugin",
               "relative_plugin_path_ignored",
               [](Sandbox& s) {
                 fs::copy_file(exampleLibrary(), s.work() / "libplanted.so");
                 return checkPluginScene(s, "planted");
               },
               1,
               "scene.xml:2",
               {"SUTURA_PLUGIN_PATH=.:plugins::"}});
  c.push_back({"plugin", "no_plugins_refuses_a_trusted_one",
               [](Sandbox& s) { return checkPluginScene(s, "sutura_example", {"--no-plugins"}); }, 1,
               "scene.xml:2"});
  c.push_back({"plugin", "no_plugins_in_an_include",
               [](Sandbox& s) {
                 s.write("part.xml", "<Scene>\n\n<RequiredPlugin name=\"sutura_example\"/>\n</Scene>\n");
                 s.write("scene.xml", "<Scene>\n<Include file=\"part.xml\"/>\n</Scene>\n");
                 return std::vector<std::string>{"run", (s.in() / "scene.xml").string(), "--no-plugins",
                                                 "--out", "results"};
               },
               1, "part.xml:3"});
  c.push_back({"plugin", "world_writable_library_refused",
               [planted](Sandbox& s) {
                 planted(s, "plugins");
                 fs::permissions(s.in() / "plugins/libplanted.so", fs::perms::others_write,
                                 fs::perm_options::add);
                 return checkPluginScene(s, "planted", pluginDirArgs(s));
               },
               1, "writable by other users"});
  c.push_back({"plugin", "group_writable_library_refused",
               [planted](Sandbox& s) {
                 planted(s, "plugins");
                 fs::permissions(s.in() / "plugins/libplanted.so", fs::perms::group_write,
                                 fs::perm_options::add);
                 return checkPluginScene(s, "planted", pluginDirArgs(s));
               },
               1, "scene.xml:2"});
  c.push_back({"plugin", "link_to_writable_library_refused",
               [planted](Sandbox& s) {
                 planted(s, "elsewhere");
                 fs::permissions(s.in() / "elsewhere/libplanted.so", fs::perms::others_write,
                                 fs::perm_options::add);
                 fs::create_directories(s.in() / "plugins");
                 fs::create_symlink(s.in() / "elsewhere/libplanted.so", s.in() / "plugins/libplanted.so");
                 return checkPluginScene(s, "planted", pluginDirArgs(s));
               },
               1, "elsewhere/libplanted.so"});
  c.push_back({"plugin", "library_without_entry_point_is_not_opened",
               [](Sandbox& s) {
                 fs::create_directories(s.in() / "plugins");
                 fs::copy_file(std::string(SUTURA_OTHER_LIBRARY), s.in() / "plugins/libother.so");
                 return checkPluginScene(s, "other", pluginDirArgs(s));
               },
               1, "it was not loaded"});
  c.push_back({"plugin", "text_file_named_like_a_library",
               [](Sandbox& s) {
                 s.write("plugins/libtext.so", "#!/bin/sh\necho owned\n");
                 return checkPluginScene(s, "text", pluginDirArgs(s));
               },
               1, "not a 64-bit ELF"});
  c.push_back({"plugin", "folder_named_like_a_library",
               [](Sandbox& s) {
                 fs::create_directories(s.in() / "plugins/libplanted.so");
                 return checkPluginScene(s, "planted", pluginDirArgs(s));
               },
               1, "not a regular file"});
  c.push_back({"plugin", "path_in_plugin_name", [](Sandbox& s) { return checkPluginScene(s, "../../tmp/x"); },
               1, "scene.xml:2"});
  c.push_back({"plugin", "explicit_plugin_dir_loads_and_names_the_file",
               [planted](Sandbox& s) {
                 fs::create_directories(s.in() / "plugins");
                 fs::copy_file(exampleLibrary(), s.in() / "plugins/libsutura_example.so");
                 return checkPluginScene(s, "sutura_example", pluginDirArgs(s));
               },
               0, "loaded plugin sutura_example from /"});
  c.push_back({"plugin", "plugin_dir_must_exist",
               [](Sandbox& s) {
                 s.write("scene.xml", "<Scene/>\n");
                 return std::vector<std::string>{"check", (s.in() / "scene.xml").string(), "--plugin-dir",
                                                 "no/such/folder"};
               },
               2, "--plugin-dir"});
  return c;
}

// Exporter file names that point outside the results folder, or at sutura's own files.
std::vector<Case> outputCases() {
  std::vector<Case> c;
  const std::vector<std::pair<std::string, std::string>> names = {
      {"parent", "../escaped.json"},
      {"grandparent", "../../outside/escaped.json"},
      {"absolute", "@OUTSIDE@/escaped.json"},
      {"subfolder", "sub/x.json"},
      {"run_record", "run.json"},
      {"marker", ".sutura-results"},
      {"hidden", ".hidden.json"},
      {"dotdot", ".."},
      {"inner_dotdot", "a/../../b.json"},
      {"control_character", "a&#10;b.json"},
  };
  const std::vector<std::pair<std::string, std::string>> exporters = {
      {"metrics",
       "  <MetricsExporter name=\"metrics\" file=\"@NAME@\" apexRegion=\"xmax_ymax_zmax\" "
       "skinRegion=\"boundary\"/>"},
      {"vtu", "  <VtuExporter name=\"vtu\" state=\"@/gravity/state\" file=\"@NAME@\"/>"},
      {"vtu_surface",
       "  <VtuExporter name=\"vtu\" state=\"@/gravity/state\" surfaceFile=\"@NAME@\" skinRegion=\"zmax\"/>"},
      {"svg", "  <SvgViewExporter name=\"pictures\" state=\"@/gravity/state\" file=\"@NAME@\"/>"},
  };
  for (const auto& [ename, exporter] : exporters)
    for (const auto& [nname, name] : names) {
      // A second, good exporter before it: its file must not survive the error either.
      std::string good =
          "  <MetricsExporter name=\"first\" file=\"first.json\" apexRegion=\"xmax_ymax_zmax\" "
          "skinRegion=\"boundary\"/>\n";
      c.push_back(
          {"outputs",
           ename + "_" + nname,
           [exporter, name, good](Sandbox& s) {
             std::string line = exporter;
             std::string n = name;
             if (auto at = n.find("@OUTSIDE@"); at != std::string::npos)
               n.replace(at, 9, s.outside().string());
             line.replace(line.find("@NAME@"), 6, n);
             s.write("scene.xml", blockScene(good + line));
             return std::vector<std::string>{"run", (s.in() / "scene.xml").string(), "--out", "results"};
           },
           1,
           "scene.xml:11",
           {},
           [](const Sandbox& s, const Outcome&) {
             EXPECT_FALSE(fs::exists(s.results())) << "a failed run leaves no results folder";
           }});
    }
  return c;
}

std::vector<Case> folderCases() {
  std::vector<Case> c;
  auto scene = [](Sandbox& s) { return s.write("scene.xml", blockScene("")).string(); };
  c.push_back({"folders", "user_folder_with_run_json",
               [scene](Sandbox& s) {
                 fs::create_directories(s.work() / "mine");
                 std::ofstream(s.work() / "mine/run.json") << "{}\n";
                 std::ofstream(s.work() / "mine/thesis.tex") << "years of work\n";
                 return std::vector<std::string>{"run", scene(s), "--out", "mine"};
               },
               1, "mine"});
  c.push_back({"folders", "scene_folder_as_out",
               [scene](Sandbox& s) {
                 return std::vector<std::string>{"run", scene(s), "--out", s.in().string()};
               },
               1, "scene.xml"});
  c.push_back({"folders", "scene_folder_with_planted_marker",
               [scene](Sandbox& s) {
                 s.write(".sutura-results", "sutura results folder, format 1\nfile scene.xml\n");
                 return std::vector<std::string>{"run", scene(s), "--out", s.in().string()};
               },
               1, "scene.xml"});
  c.push_back({"folders", "folder_of_an_included_file",
               [](Sandbox& s) {
                 s.write("parts/part.xml", "<Scene/>\n");
                 s.write("scene.xml", blockScene("<Include file=\"parts/part.xml\"/>"));
                 return std::vector<std::string>{"run", (s.in() / "scene.xml").string(), "--out",
                                                 (s.in() / "parts").string()};
               },
               1, "part.xml"});
  c.push_back({"folders", "folder_of_the_mesh",
               [](Sandbox& s) {
                 fs::create_directories(s.in() / "meshes");
                 fs::copy_file(dataDir() + "/meshes/cube_tagged.vtk", s.in() / "meshes/cube.vtk");
                 s.write("scene.xml", vtkLoaderScene("meshes/cube.vtk"));
                 return std::vector<std::string>{"run", (s.in() / "scene.xml").string(), "--out",
                                                 (s.in() / "meshes").string()};
               },
               1, "cube.vtk"});
  c.push_back({"folders", "parent_of_the_scene",
               [scene](Sandbox& s) {
                 return std::vector<std::string>{"run", scene(s), "--out", s.root().string()};
               },
               1, "working folder"});
  c.push_back({"folders", "working_folder",
               [scene](Sandbox& s) {
                 return std::vector<std::string>{"run", scene(s), "--out", "."};
               },
               1, "working folder"});
  c.push_back({"folders", "root_folder",
               [scene](Sandbox& s) {
                 return std::vector<std::string>{"run", scene(s), "--out", "/"};
               },
               1, "working folder"});
  c.push_back({"folders", "an_existing_file",
               [scene](Sandbox& s) {
                 std::ofstream(s.work() / "file.txt") << "x\n";
                 return std::vector<std::string>{"run", scene(s), "--out", "file.txt"};
               },
               1, "not a folder"});
  c.push_back({"folders", "marker_with_wrong_header",
               [scene](Sandbox& s) {
                 fs::create_directories(s.work() / "mine");
                 std::ofstream(s.work() / "mine/.sutura-results") << "results\nfile notes.txt\n";
                 std::ofstream(s.work() / "mine/notes.txt") << "mine\n";
                 return std::vector<std::string>{"run", scene(s), "--out", "mine"};
               },
               1, "mine"});
  c.push_back({"folders", "marker_listing_a_parent",
               [scene](Sandbox& s) {
                 fs::create_directories(s.work() / "mine");
                 std::ofstream(s.work() / "mine/.sutura-results")
                     << "sutura results folder, format 1\nfile ../notes.txt\n";
                 return std::vector<std::string>{"run", scene(s), "--out", "mine"};
               },
               1, "mine"});
  c.push_back({"folders", "link_to_a_user_folder",
               [scene](Sandbox& s) {
                 fs::create_symlink(s.outside(), s.work() / "linked");
                 return std::vector<std::string>{"run", scene(s), "--out", "linked"};
               },
               1, "linked"});
  c.push_back({"folders",
               "empty_folder_is_used",
               [scene](Sandbox& s) {
                 fs::create_directories(s.results());
                 return std::vector<std::string>{"run", scene(s), "--out", "results"};
               },
               0,
               "results",
               {},
               [](const Sandbox& s, const Outcome&) {
                 EXPECT_TRUE(fs::exists(s.results() / "run.json"));
                 EXPECT_TRUE(fs::exists(s.results() / ".sutura-results"));
               }});
  c.push_back({"folders",
               "replace_keeps_the_users_files",
               [scene](Sandbox& s) {
                 const std::string file = scene(s);
                 Outcome first = runProgram(program(), {"run", file, "--out", "results"}, s.work());
                 EXPECT_EQ(first.exitCode, 0) << first.output;
                 std::ofstream(s.results() / "my-notes.txt") << "keep me\n";
                 return std::vector<std::string>{"run", file, "--out", "results"};
               },
               0,
               "results",
               {},
               [](const Sandbox& s, const Outcome&) {
                 EXPECT_TRUE(fs::exists(s.results() / "my-notes.txt"));
                 EXPECT_TRUE(fs::exists(s.results() / "run.json"));
               }});
  c.push_back({"folders",
               "stale_partial_of_a_dead_process_is_removed",
               [scene](Sandbox& s) {
                 char host[256] = {};
                 ::gethostname(host, sizeof host - 1);
                 fs::create_directories(s.work() / (std::string(".results.partial-") + host + "-999999999"));
                 // (pid 999999999 cannot exist: pids are at most 2^22)
                 return std::vector<std::string>{"run", scene(s), "--out", "results"};
               },
               0,
               "results",
               {},
               [](const Sandbox& s, const Outcome&) {
                 for (const auto& e : fs::directory_iterator(s.work()))
                   EXPECT_EQ(e.path().filename().string().find(".results.partial"), std::string::npos)
                       << e.path();
               }});
  return c;
}

std::vector<Case> crashCases() {
  std::vector<Case> c;
  auto mesh = [](const std::string& name, const std::string& text, const std::string& needle, int exit = 1) {
    return Case{"crash", name,
                [text](Sandbox& s) {
                  s.write("mesh.vtk", text);
                  s.write("scene.xml", vtkLoaderScene("mesh.vtk"));
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                exit, needle};
  };
  c.push_back(mesh("offsets_beyond_connectivity", legacy51("3 4", "0 1000 4", "0 1 2 3"), "mesh.vtk:11"));
  c.push_back(mesh("offsets_huge", legacy51("3 4", "0 4611686018427387904 4", "0 1 2 3"), "mesh.vtk:11"));
  c.push_back(mesh("offsets_negative", legacy51("3 4", "0 -5 4", "0 1 2 3"), "mesh.vtk:11"));
  c.push_back(mesh("offsets_decreasing", legacy51("3 4", "0 3 2", "0 1 2 3"), "mesh.vtk:11"));
  c.push_back(mesh("offsets_last_beyond", legacy51("2 4", "0 9", "0 1 2 3"), "mesh.vtk:11"));
  c.push_back(mesh("offsets_not_from_zero", legacy51("2 4", "1 4", "0 1 2 3"), "mesh.vtk:11"));
  c.push_back(mesh("offsets_too_few", legacy51("5 4", "0 4", "0 1 2 3"), "mesh.vtk"));
  c.push_back(mesh("connectivity_beyond_points", legacy51("2 4", "0 4", "0 1 2 99"), "mesh.vtk:"));
  auto chain = [](const std::string& name, std::size_t n, const std::string& element, int exit,
                  const std::string& needle, const std::string& tail = "") {
    return Case{"crash", name,
                [n, element, tail](Sandbox& s) {
                  std::string text =
                      "<Scene>\n  <BoxGenerator name=\"block\" size=\"1 1 1\" divisions=\"1 1 1\"/>\n";
                  for (std::size_t i = 0; i < n; ++i) {
                    std::string e = element;
                    for (std::size_t at; (at = e.find("@I@")) != std::string::npos;)
                      e.replace(at, 3, std::to_string(i));
                    for (std::size_t at; (at = e.find("@J@")) != std::string::npos;)
                      e.replace(at, 3, std::to_string(i + 1 == n ? (tail.empty() ? 0 : n) : i + 1));
                    text += e + "\n";
                  }
                  text += tail + "</Scene>\n";
                  s.write("scene.xml", text);
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                exit, needle};
  };
  c.push_back(chain("component_link_chain_cycle", 30000,
                    "  <MechanicalState name=\"s@I@\" mesh=\"@/block\" rest=\"@s@J@\"/>", 1, "cycle"));
  c.push_back(chain("component_link_chain_to_nothing", 30000,
                    "  <MechanicalState name=\"s@I@\" mesh=\"@/block\" rest=\"@s@J@\"/>", 1,
                    "scene.xml:30003",
                    "  <MechanicalState name=\"s30000\" mesh=\"@/block\" rest=\"@nothing\"/>\n"));
  c.push_back(chain("field_link_chain_cycle", 30000,
                    "  <BoxGenerator name=\"b@I@\" size=\"@b@J@.size\" divisions=\"1 1 1\"/>", 1, "cycle"));
  c.push_back(Case{"crash", "nodes_nested_deeply",
                   [](Sandbox& s) {
                     std::string text = "<Scene>\n" + repeat("<Node name=\"n\">", 5000) +
                                        repeat("</Node>", 5000) + "\n</Scene>\n";
                     s.write("scene.xml", text);
                     return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                   },
                   1, "scene.xml:2"});
  c.push_back(Case{"crash", "includes_nested_deeply",
                   [](Sandbox& s) {
                     for (int i = 0; i < 60; ++i)
                       s.write("p" + std::to_string(i) + ".xml",
                               "<Scene>\n<Include file=\"p" + std::to_string(i + 1) + ".xml\"/>\n</Scene>\n");
                     s.write("p60.xml", "<Scene/>\n");
                     return std::vector<std::string>{"check", (s.in() / "p0.xml").string()};
                   },
                   1, ".xml:2"});
  c.push_back(Case{"crash", "nodes_nested_in_includes",
                   [](Sandbox& s) {
                     for (int i = 0; i < 30; ++i)
                       s.write("p" + std::to_string(i) + ".xml",
                               "<Scene>\n" + repeat("<Node name=\"n\">", 200) + "<Include file=\"p" +
                                   std::to_string(i + 1) + ".xml\"/>" + repeat("</Node>", 200) +
                                   "\n</Scene>\n");
                     s.write("p30.xml", "<Scene><Unknown/></Scene>\n");
                     return std::vector<std::string>{"check", (s.in() / "p0.xml").string()};
                   },
                   1, "nested too deeply"});
  return c;
}

std::vector<Case> hangCases() {
  std::vector<Case> c;
  auto many = [](const std::string& name, std::size_t n, const std::string& element, int exit,
                 const std::string& needle) {
    return Case{"hang", name,
                [n, element](Sandbox& s) {
                  std::string text = "<Scene>\n";
                  for (std::size_t i = 0; i < n; ++i) {
                    std::string e = element;
                    for (std::size_t at; (at = e.find("@I@")) != std::string::npos;)
                      e.replace(at, 3, std::to_string(i));
                    text += e + "\n";
                  }
                  text += "<Unknown/>\n</Scene>\n";
                  s.write("scene.xml", text);
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                exit, needle};
  };
  c.push_back(many("unnamed_components", 50000, "  <MechanicalState/>", 1, "scene.xml:50002"));
  c.push_back(many("named_components", 50000, "  <MechanicalState name=\"m@I@\"/>", 1, "scene.xml:50002"));
  c.push_back(many("named_nodes", 50000, "  <Node name=\"n@I@\"/>", 1, "scene.xml:50002"));
  c.push_back(many("unnamed_in_nodes", 20000,
                   "  <Node name=\"n@I@\"><MechanicalState/><MechanicalState/></Node>", 1,
                   "scene.xml:20002"));
  c.push_back(many("names_like_generated_ones", 30000,
                   "  <MechanicalState name=\"MechanicalState@I@\"/><MechanicalState/>", 1,
                   "scene.xml:30002"));
  c.push_back(many("too_many_elements", 120000, "  <Node name=\"n@I@\"/>", 1, "100000"));
  c.push_back(
      Case{"hang", "field_link_chain",
           [](Sandbox& s) {
             std::string text = "<Scene>\n  <BoxGenerator name=\"b0\" size=\"1 1 1\" divisions=\"1 1 1\"/>\n";
             for (int i = 1; i < 40000; ++i)
               text += "  <Gravity name=\"g" + std::to_string(i) + "\" mesh=\"@/b0\" density=\"@g" +
                       std::to_string(i + 1) + ".density\"/>\n";
             text += "  <Gravity name=\"g40000\" mesh=\"@/b0\" density=\"@nothing.density\"/>\n</Scene>\n";
             s.write("scene.xml", text);
             return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
           },
           1, "scene.xml:40002"});
  c.push_back(
      Case{"hang", "include_fan_out",
           [](Sandbox& s) {
             s.write("part.xml", "<Scene>\n<!-- " + std::string(2u << 20, 'x') + " -->\n</Scene>\n");
             s.write("mid.xml", "<Scene>\n" + repeat("<Include file=\"part.xml\"/>\n", 100) + "</Scene>\n");
             s.write("scene.xml", "<Scene>\n" + repeat("<Include file=\"mid.xml\"/>\n", 100) + "</Scene>\n");
             return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
           },
           1, "mid.xml:"});
  c.push_back(
      Case{"hang", "include_many_small",
           [](Sandbox& s) {
             s.write("part.xml", "<Scene/>\n");
             s.write("mid.xml", "<Scene>\n" + repeat("<Include file=\"part.xml\"/>\n", 1000) + "</Scene>\n");
             s.write("scene.xml", "<Scene>\n" + repeat("<Include file=\"mid.xml\"/>\n", 1000) + "</Scene>\n");
             return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
           },
           1, "files included"});
  auto meshText = [](const std::string& name, const std::string& file, const std::string& text,
                     const std::string& needle) {
    return Case{"hang", name,
                [file, text](Sandbox& s) {
                  s.write(file, text);
                  const bool gmsh = file.size() > 4 && file.substr(file.size() - 4) == ".msh";
                  s.write("scene.xml", gmsh ? gmshLoaderScene(file) : vtkLoaderScene(file));
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                1, needle};
  };
  c.push_back(meshText("gmsh_huge_node_count", "mesh.msh",
                       "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n9000000000000000000\n1 0 0 0\n",
                       "mesh.msh:"));
  c.push_back(meshText("gmsh_huge_element_count", "mesh.msh",
                       "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n"
                       "9000000000000000000\n",
                       "mesh.msh:"));
  c.push_back(meshText("vtk_huge_point_count", "mesh.vtk",
                       "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS "
                       "9000000000000000000 double\n0 0 0\n",
                       "mesh.vtk:"));
  c.push_back(meshText("vtk_huge_lookup_table", "mesh.vtk",
                       legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n10\n",
                                 "CELL_DATA 1\nLOOKUP_TABLE t 9000000000000000000\n1 1 1 1\n"),
                       "mesh.vtk:"));
  c.push_back(meshText("vtu_huge_counts", "mesh.vtu",
                       vtuTet("0 1 2 3", "4", "10",
                              "NumberOfPoints=\"9000000000000000000\" NumberOfCells=\"9000000000000000000\""),
                       "mesh.vtu:"));
  return c;
}

std::vector<Case> memoryCases() {
  std::vector<Case> c;
  auto sparse = [](const std::string& name, const std::string& file, unsigned long long bytes,
                   const std::vector<std::string>& extra = {}) {
    return Case{"memory", name,
                [file, bytes, extra](Sandbox& s) {
                  const fs::path p = s.write(file, "");
                  fs::resize_file(p, bytes);  // sparse: costs no disk
                  const bool gmsh = file.substr(file.size() - 4) == ".msh";
                  s.write("scene.xml", gmsh ? gmshLoaderScene(file) : vtkLoaderScene(file));
                  std::vector<std::string> args{"check", (s.in() / "scene.xml").string()};
                  args.insert(args.end(), extra.begin(), extra.end());
                  return args;
                },
                1, file + ": mesh file is"};
  };
  c.push_back(sparse("sparse_vtk_4g", "big.vtk", 4ull << 30));
  c.push_back(sparse("sparse_vtu_1g", "big.vtu", 1ull << 30));
  c.push_back(sparse("sparse_msh_100g", "big.msh", 100ull << 30));
  c.push_back(sparse("sparse_vtk_300m", "big.vtk", 300ull << 20));
  c.push_back(sparse("limit_lowered", "small.vtk", 3ull << 20, {"--max-input-mib", "2"}));
  c.push_back(Case{
      "memory", "padding_over_a_lowered_limit",
      [](Sandbox& s) {
        // 300 MiB of blanks after a good mesh: readable once the limit is raised,
        // within the address-space bound of the test.
        const fs::path p = s.write("padded.vtk", legacyTet());
        {
          std::ofstream out(p, std::ios::app);
          out << std::string(1 << 20, ' ');
        }
        s.write("scene.xml", vtkLoaderScene("padded.vtk"));
        return std::vector<std::string>{"check", (s.in() / "scene.xml").string(), "--max-input-mib", "1"};
      },
      1, "padded.vtk: mesh file is 1 MiB"});
  c.push_back(Case{
      "memory", "max_input_mib_not_a_number",
      [](Sandbox& s) {
        s.write("scene.xml", "<Scene/>\n");
        return std::vector<std::string>{"check", (s.in() / "scene.xml").string(), "--max-input-mib", "-1"};
      },
      2, "--max-input-mib"});
  auto generator = [](const std::string& name, const std::string& element, const std::string& needle) {
    return Case{"memory", name,
                [element](Sandbox& s) {
                  s.write("scene.xml", "<Scene>\n  " + element + "\n</Scene>\n");
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                1, needle};
  };
  c.push_back(generator("breast_resolution_200", "<BreastGeometry name=\"breast\" resolution=\"200\"/>",
                        "scene.xml:2"));
  c.push_back(generator("breast_resolution_200_layers_2000",
                        "<BreastGeometry name=\"breast\" resolution=\"200\" angularLayers=\"2000\"/>",
                        "scene.xml:2"));
  c.push_back(generator("breast_resolution_120", "<BreastGeometry name=\"breast\" resolution=\"120\"/>",
                        "scene.xml:2"));
  c.push_back(
      generator("box_int_max",
                "<BoxGenerator name=\"b\" size=\"1 1 1\" divisions=\"2147483647 2147483647 2147483647\"/>",
                "scene.xml:2"));
  c.push_back(generator("box_product_wraps",
                        "<BoxGenerator name=\"b\" size=\"1 1 1\" divisions=\"2097152 2097152 4096\"/>",
                        "scene.xml:2"));
  c.push_back(generator("box_under_cell_cap",
                        "<BoxGenerator name=\"b\" size=\"1 1 1\" divisions=\"3000 3000 5\"/>",
                        "scene.xml:2"));
  c.push_back(generator("box_thin_and_long",
                        "<BoxGenerator name=\"b\" size=\"1 1 1\" divisions=\"40000000 1 1\"/>",
                        "scene.xml:2"));
  c.push_back(Case{"memory", "reference_claims_2g_positions",
                   [](Sandbox& s) {
                     return regressionList(s, "scene block\n",
                                           "sutura-reference 1\nscene block\nstage gravity\n"
                                           "positions 2147483647\n0 0 0 0\nend\n");
                   },
                   1, "block.ref:"});
  return c;
}

std::vector<Case> numberCases() {
  std::vector<Case> c;
  auto mesh = [](const std::string& name, const std::string& file, const std::string& text,
                 const std::string& needle) {
    return Case{"numbers", name,
                [file, text](Sandbox& s) {
                  s.write(file, text);
                  const bool gmsh = file.substr(file.size() - 4) == ".msh";
                  s.write("scene.xml", gmsh ? gmshLoaderScene(file) : vtkLoaderScene(file));
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                1, needle};
  };
  // .vtu: indices, offsets and types are integers; the DataArrays' text starts on lines
  // 10 (connectivity), 13 (offsets), 16 (types).
  c.push_back(mesh("vtu_fractional_connectivity", "m.vtu", vtuTet("0 1 2 3.9", "4", "10"), "m.vtu:12"));
  c.push_back(mesh("vtu_fractional_offset", "m.vtu", vtuTet("0 1 2 3", "3.9", "10"), "m.vtu:15"));
  c.push_back(mesh("vtu_fractional_type", "m.vtu", vtuTet("0 1 2 3", "4", "10.5"), "m.vtu:18"));
  c.push_back(mesh("vtu_exponent_offset", "m.vtu", vtuTet("0 1 2 3", "4e0", "10"), "m.vtu:15"));
  c.push_back(mesh("vtu_type_wraps_to_tetra", "m.vtu", vtuTet("0 1 2 3", "4", "4294967306"), "m.vtu:18"));
  c.push_back(mesh("vtu_type_negative", "m.vtu", vtuTet("0 1 2 3", "4", "-246"), "m.vtu:18"));
  c.push_back(mesh("vtu_index_wraps", "m.vtu", vtuTet("0 1 2 4294967296", "4", "10"), "m.vtu:12"));
  c.push_back(
      mesh("vtu_index_beyond_64_bits", "m.vtu", vtuTet("0 1 2 18446744073709551616", "4", "10"), "m.vtu:12"));
  c.push_back(mesh("vtu_offset_wraps", "m.vtu", vtuTet("0 1 2 3", "18446744073709551620", "10"), "m.vtu:15"));
  c.push_back(mesh("vtu_components_wrap", "m.vtu",
                   "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n<Piece "
                   "NumberOfPoints=\"4\" NumberOfCells=\"1\">\n<Points>\n<DataArray type=\"Float64\" "
                   "NumberOfComponents=\"4294967299\" format=\"ascii\">\n0 0 0\n</DataArray>\n</Points>\n"
                   "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n",
                   "m.vtu:6"));
  c.push_back(mesh("vtu_tuples_times_components_overflow", "m.vtu",
                   vtuTet("0 1 2 3", "4", "10", "NumberOfPoints=\"4611686018427387904\" NumberOfCells=\"1\""),
                   "m.vtu:"));
  // Legacy .vtk.
  c.push_back(mesh("vtk_cell_type_wraps_to_tetra", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n4294967306\n"), "m.vtk:13"));
  c.push_back(mesh("vtk_cell_type_negative", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n-1\n"), "m.vtk:13"));
  c.push_back(mesh("vtk_fractional_index", "m.vtk", legacyTet("CELLS 1 5\n4 0 1 2 3.5\n"), "m.vtk:11"));
  c.push_back(mesh("vtk_index_wraps", "m.vtk", legacyTet("CELLS 1 5\n4 0 1 2 4294967296\n"), "m.vtk:11"));
  c.push_back(mesh("vtk_index_beyond_64_bits", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 99999999999999999999\n"), "m.vtk:11"));
  c.push_back(
      mesh("vtk_node_count_wraps", "m.vtk", legacyTet("CELLS 1 5\n4294967300 0 1 2 3\n"), "m.vtk:11"));
  c.push_back(mesh("vtk_scalars_components_wrap", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n10\n",
                             "CELL_DATA 1\nSCALARS region int 4294967297\nLOOKUP_TABLE default\n1\n"),
                   "m.vtk:15"));
  c.push_back(mesh("vtk_field_components_wrap", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n10\n",
                             "CELL_DATA 1\nFIELD f 1\nregion 4294967297 1 int\n1\n"),
                   "m.vtk:16"));
  c.push_back(mesh("vtk_count_times_components_overflow", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n10\n",
                             "CELL_DATA 1\nFIELD f 1\nregion 2 9223372036854775807 int\n1\n"),
                   "m.vtk:16"));
  c.push_back(mesh("vtk_color_components_wrap", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n10\n",
                             "CELL_DATA 1\nCOLOR_SCALARS c 4294967297\n1\n"),
                   "m.vtk:"));
  c.push_back(mesh("vtk_fractional_tag", "m.vtk",
                   legacyTet("CELLS 1 5\n4 0 1 2 3\n", "CELL_TYPES 1\n10\n",
                             "CELL_DATA 1\nSCALARS region int 1\nLOOKUP_TABLE default\n1.5\n"),
                   "m.vtk:17"));
  // Gmsh.
  c.push_back(mesh("gmsh_physical_tag_wraps_to_1", "m.msh", msh22(kOneName, "1 4 2 4294967297 1 1 2 3 4"),
                   "m.msh:17"));
  c.push_back(
      mesh("gmsh_physical_tag_int_min", "m.msh", msh22(kOneName, "1 4 2 -2147483648 1 1 2 3 4"), "m.msh:17"));
  c.push_back(mesh("gmsh_physical_tag_long_min", "m.msh",
                   msh22(kOneName, "1 4 2 -9223372036854775808 1 1 2 3 4"), "m.msh:17"));
  c.push_back(mesh("gmsh_physical_tag_beyond_64_bits", "m.msh",
                   msh22(kOneName, "1 4 2 99999999999999999999 1 1 2 3 4"), "m.msh:17"));
  c.push_back(mesh("gmsh_named_tag_wraps", "m.msh", msh22("1\n3 4294967297 \"body\"\n", "1 4 2 1 1 1 2 3 4"),
                   "m.msh:6"));
  c.push_back(mesh("gmsh_physical_names_repeated", "m.msh",
                   msh22("2\n3 1 \"body\"\n3 1 \"tissue\"\n", "1 4 2 1 1 1 2 3 4"), "m.msh:7"));
  c.push_back(mesh("gmsh_fractional_node_tag", "m.msh", msh22(kOneName, "1 4 2 1 1 1 2 3 4.5"), "m.msh:"));
  c.push_back(mesh("gmsh_fractional_count", "m.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4.5\n",
                   "m.msh:5"));
  c.push_back(mesh("gmsh_tag_count_wraps", "m.msh", msh22(kOneName, "1 4 18446744073709551618 1 1 1 2 3 4"),
                   "m.msh:17"));
  c.push_back(mesh("gmsh41_entity_tag_wraps", "m.msh",
                   "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 1\n4294967297 0 0 0 1 1 1 1 1 0\n"
                   "$EndEntities\n",
                   "m.msh:6"));
  c.push_back(mesh("gmsh41_entity_physical_int_min", "m.msh",
                   "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 1\n1 0 0 0 1 1 1 1 -2147483648 0\n"
                   "$EndEntities\n",
                   "m.msh:6"));
  return c;
}

std::vector<Case> terminalCases() {
  std::vector<Case> c;
  auto scene = [](const std::string& name, const std::string& text, const std::string& needle) {
    return Case{"terminal", name,
                [text](Sandbox& s) {
                  s.write("scene.xml", text);
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                1, needle};
  };
  c.push_back(
      scene("escape_in_node_name", "<Scene>\n<Node name=\"a&#27;[31mred\"/>\n</Scene>\n", "scene.xml:2"));
  c.push_back(
      scene("escape_in_value", "<Scene>\n<BoxGenerator size=\"1 &#27;[2J 1\"/>\n</Scene>\n", "scene.xml:2"));
  c.push_back(scene("escape_in_link", "<Scene>\n<MechanicalState mesh=\"@&#27;]0;owned&#7;\"/>\n</Scene>\n",
                    "scene.xml:2"));
  c.push_back(
      scene("escape_in_mesh_path", "<Scene>\n<VtkLoader file=\"m&#27;[31m.vtk\"/>\n</Scene>\n", "\\x1b"));
  c.push_back(
      scene("bell_and_backspace", "<Scene>\n<Node name=\"&#7;&#8;&#8;&#8;ok\"/>\n</Scene>\n", "scene.xml:2"));
  c.push_back(scene("carriage_return_in_attribute_name",
                    "<Scene>\n<BoxGenerator size=\"1&#13;all fine\"/>\n</Scene>\n", "scene.xml:2"));
  c.push_back(scene("escape_in_set", "<Scene/>\n", "--set"));
  c.back().setup = [](Sandbox& s) {
    s.write("scene.xml", "<Scene/>\n");
    return std::vector<std::string>{"check", (s.in() / "scene.xml").string(), "--set", "a\x1b[31m.b=1"};
  };
  c.push_back(Case{"terminal", "huge_name_is_cut",
                   [](Sandbox& s) {
                     s.write("scene.xml", "<Scene>\n<BoxGenerator name=\"" + std::string(20u << 20, 'a') +
                                              "\" size=\"x\"/>\n</Scene>\n");
                     return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                   },
                   1, "scene.xml:2"});
  c.push_back(Case{"terminal", "huge_unknown_field_is_cut",
                   [](Sandbox& s) {
                     s.write("scene.xml",
                             "<Scene>\n<BoxGenerator " + std::string(4u << 20, 'b') + "=\"1\"/>\n</Scene>\n");
                     return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                   },
                   1, "scene.xml:2"});
  auto mesh = [](const std::string& name, const std::string& file, const std::string& text,
                 const std::string& needle) {
    return Case{"terminal", name,
                [file, text](Sandbox& s) {
                  s.write(file, text);
                  const bool gmsh = file.substr(file.size() - 4) == ".msh";
                  s.write("scene.xml", gmsh ? gmshLoaderScene(file) : vtkLoaderScene(file));
                  return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                },
                1, needle};
  };
  c.push_back(mesh("escape_in_vtk_token", "m.vtk",
                   "# vtk DataFile Version 3.0\nx\nASCII\nDATASET \x1b[2J\x1b]0;owned\x07\n", "m.vtk:4"));
  c.push_back(mesh("escape_in_vtk_number", "m.vtk", legacyTet("CELLS 1 5\n4 0 1 2 \x1b[31m3\n"), "m.vtk:11"));
  c.push_back(mesh("escape_in_gmsh_line", "m.msh",
                   "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Bogus\x1b[2J\n",
                   "m.msh:"));
  c.push_back(mesh("escape_in_gmsh_end_line", "m.msh", "$MeshFormat\n2.2 0 8\n\x1b[2J\x1b[H\n", "m.msh:3"));
  c.push_back(mesh("escape_in_vtu_array_name", "m.vtu", vtuTet("0 1 2 3", "4", "10").replace(0, 0, "") + "",
                   "m.vtu"));
  c.back().setup = [](Sandbox& s) {
    std::string text = vtuTet("0 1 2 3", "4", "10");
    text.replace(text.find("Name=\"offsets\""), 14, "Name=\"offsets\x1b[31m\"");
    s.write("m.vtu", text);
    s.write("scene.xml", vtkLoaderScene("m.vtu"));
    return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
  };
  c.push_back(mesh("huge_vtk_token_is_cut", "m.vtk",
                   "# vtk DataFile Version 3.0\nx\nASCII\nDATASET " + std::string(8u << 20, 'z') + "\n",
                   "m.vtk:4"));
  return c;
}

std::vector<Case> regressCases() {
  std::vector<Case> c;
  auto list = [](const std::string& name, const std::string& entry, const std::string& needle) {
    return Case{"regress", name,
                [entry](Sandbox& s) {
                  std::vector<std::string> args = regressionList(s, entry);
                  args.insert(args.begin() + 1, "--update");
                  return args;
                },
                1, needle};
  };
  c.push_back(list("update_parent_names", "scene ../../outside/X\n", "list:3"));
  c.push_back(list("update_absolute_name", "scene /tmp/x\n", "list:3"));
  c.push_back(list("update_hidden_name", "scene .x\n", "list:3"));
  c.push_back(list("update_subfolder_name", "scene a/b\n", "list:3"));
  c.push_back(list("update_dotdot_name", "scene ..\n", "list:3"));
  c.push_back(list("update_backslash_name", "scene a\\b\n", "list:3"));
  c.push_back(Case{"regress", "reference_with_escape",
                   [](Sandbox& s) {
                     return regressionList(s, "scene block\n", "sutura-reference 1\n\x1b[2Jscene block\n");
                   },
                   1, "block.ref:"});
  c.push_back(Case{"regress", "reference_truncated",
                   [](Sandbox& s) {
                     return regressionList(s, "scene block\n",
                                           "sutura-reference 1\nscene block\nstage gravity\npositions 3\n");
                   },
                   1, "block.ref:"});
  c.push_back(Case{"regress", "reference_sparse_huge",
                   [](Sandbox& s) {
                     auto args = regressionList(s, "scene block\n", "x");
                     fs::resize_file(s.in() / "reg/references/block.ref", 2ull << 30);
                     return args;
                   },
                   1, "block.ref"});
  return c;
}

// The bad scenes and meshes the suite already has, under the hostile runner's bounds.
std::vector<Case> committedCases() {
  std::vector<Case> c;
  for (const auto& e : fs::directory_iterator(dataDir() + "/scenes/bad")) {
    const std::string file = e.path().string(), stem = e.path().stem().string();
    c.push_back(Case{"scenes_bad", stem,
                     [file](Sandbox&) {
                       return std::vector<std::string>{"check", file};
                     },
                     1, e.path().filename().string() + ":"});
    c.push_back(Case{"scenes_bad",
                     stem + "_run",
                     [file](Sandbox&) {
                       return std::vector<std::string>{"run", file, "--out", "results"};
                     },
                     1,
                     e.path().filename().string() + ":",
                     {},
                     [](const Sandbox& s, const Outcome&) { EXPECT_FALSE(fs::exists(s.results())); }});
  }
  for (const auto& e : fs::directory_iterator(dataDir() + "/meshes/bad")) {
    const std::string file = e.path().string(), name = e.path().filename().string();
    const bool gmsh = e.path().extension() == ".msh";
    c.push_back(Case{"meshes_bad", e.path().stem().string() + "_" + e.path().extension().string().substr(1),
                     [file, gmsh](Sandbox& s) {
                       std::string scene = gmsh ? gmshLoaderScene(file) : vtkLoaderScene(file);
                       if (file.find("non_integer_tags") != std::string::npos)
                         scene.replace(scene.find("/>"), 2, " cellTags=\"region\"/>");
                       s.write("scene.xml", scene);
                       return std::vector<std::string>{"check", (s.in() / "scene.xml").string()};
                     },
                     1, name});
  }
  std::sort(c.begin(), c.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  return c;
}

std::vector<Case> allCases() {
  std::vector<Case> all;
  for (auto part : {pluginCases(), outputCases(), folderCases(), crashCases(), hangCases(), memoryCases(),
                    numberCases(), terminalCases(), regressCases(), committedCases()})
    all.insert(all.end(), part.begin(), part.end());
  return all;
}

class Hostile : public ::testing::TestWithParam<Case> {};

TEST_P(Hostile, IsHandled) {
  const Case& c = GetParam();
  Sandbox sandbox;
  std::vector<std::string> args = c.setup(sandbox);
  const auto before = sandbox.snapshot();
  Limits limits;
  limits.seconds = c.seconds;
  const Outcome o = runProgram(program(), args, sandbox.work(), c.env, limits);
  const std::string shown = o.output.size() > 4000 ? o.output.substr(0, 4000) + "..." : o.output;
  EXPECT_FALSE(o.timedOut) << "did not finish within " << c.seconds << " s\n" << shown;
  EXPECT_EQ(o.signal, 0) << "ended by signal " << o.signal << "\n" << shown;
  EXPECT_TRUE(o.exitCode >= 0 && o.exitCode <= 3) << "exit code " << o.exitCode << "\n" << shown;
  EXPECT_EQ(o.exitCode, c.exit) << shown;
  EXPECT_NE(o.output.find(c.needle), std::string::npos) << "the output does not name '" << c.needle << "':\n"
                                                        << shown;
  EXPECT_LT(o.output.size(), 64u << 10) << "the output is " << o.output.size() << " bytes";
  EXPECT_EQ(o.output.find('\x1b'), std::string::npos) << "a raw escape character reached the output";
  EXPECT_EQ(o.output.find('\x07'), std::string::npos) << "a raw bell character reached the output";
  EXPECT_EQ(o.output.find("internal error"), std::string::npos) << shown;
  const std::string changes = describeChanges(before, sandbox.snapshot());
  EXPECT_EQ(changes, "") << "files outside the results folder changed";
  for (const auto& e : fs::directory_iterator(sandbox.work()))
    EXPECT_EQ(e.path().filename().string().rfind(".results.", 0), std::string::npos)
        << "a temporary folder remains: " << e.path();
  if (c.check) c.check(sandbox, o);
}

INSTANTIATE_TEST_SUITE_P(Cases, Hostile, ::testing::ValuesIn(allCases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.group + "_" + info.param.name;
                         });

// ---- interrupts ----------------------------------------------------------------------------

// A run that takes a few seconds: a denser block, loaded in 40 steps (2 to 3 Newton
// iterations each on one symbolic analysis).
std::string slowScene() {
  return "<Scene>\n"
         "  <BoxGenerator name=\"block\" size=\"0.04 0.04 0.04\" divisions=\"14 14 14\"/>\n"
         "  <Node name=\"gravity\">\n"
         "    <NeoHookean name=\"tissue\" mesh=\"@/block\" youngModulus=\"3000\" poissonRatio=\"0.45\"/>\n"
         "    <Gravity name=\"weight\" mesh=\"@/block\" density=\"1000\" acceleration=\"0 0 -9.81\"/>\n"
         "    <FixedConstraint name=\"base\" mesh=\"@/block\" region=\"zmin\"/>\n"
         "    <MechanicalState name=\"state\" mesh=\"@/block\"/>\n"
         "    <KinsolSolver name=\"solver\" loadSteps=\"40\"/>\n"
         "  </Node>\n"
         "</Scene>\n";
}

bool hasPartial(const Sandbox& s) {
  for (const auto& e : fs::directory_iterator(s.work()))
    if (e.path().filename().string().find(".results.partial") != std::string::npos) return true;
  return false;
}

bool solving(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line))
    if (line.find(" |g| ") != std::string::npos) return true;  // a Newton iteration's line
  return false;
}

// Starts a slow run, waits for its partial folder and its first Newton iteration, sends
// `signal`; returns the outcome, or nullopt when the run ended before the signal could be
// sent. The signal comes after the first iteration, so after the linear solver's symbolic
// analysis: while that analysis runs METIS, a SIGTERM is taken by METIS's own handler
// (components/solvers/SignalDispositions.h; docs/architecture.md, "Signals").
std::optional<Outcome> interruptedRun(const Sandbox& s, int signal) {
  const fs::path scene = s.write("slow.xml", slowScene());
  const fs::path log = s.root() / "interrupted.txt";
  pid_t pid = startProgram(program(), {"run", scene.string(), "--out", "results"}, s.work(), log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!(hasPartial(s) && solving(log)) && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, signal);
  return waitProgram(pid, log, 60);
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, LeavesNoPartialFolder) {
  Sandbox s;
  std::optional<Outcome> o = interruptedRun(s, GetParam());
  if (!o) GTEST_SKIP() << "the run ended before it could be interrupted";
  EXPECT_EQ(o->signal, GetParam()) << "exit " << o->exitCode << "\n" << o->output;
  EXPECT_FALSE(hasPartial(s));
  EXPECT_FALSE(fs::exists(s.results()));
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

TEST(Interrupt, ARunAfterAKilledOneWorks) {
  Sandbox s;
  std::optional<Outcome> killed = interruptedRun(s, SIGKILL);
  if (!killed) GTEST_SKIP() << "the run ended before it could be killed";
  EXPECT_EQ(killed->signal, SIGKILL);
  EXPECT_TRUE(hasPartial(s)) << "SIGKILL cannot be caught: its partial folder remains";
  const fs::path scene = s.write("block.xml", blockScene(""));
  const Outcome o = runProgram(program(), {"run", scene.string(), "--out", "results"}, s.work());
  EXPECT_EQ(o.exitCode, 0) << o.output;
  EXPECT_FALSE(hasPartial(s)) << "the stale partial folder of the killed run was not removed";
  EXPECT_TRUE(fs::exists(s.results() / "run.json"));
}

}  // namespace
}  // namespace sutura::hostile
