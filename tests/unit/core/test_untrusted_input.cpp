// The pieces that make the core safe on untrusted input: printable messages, plain output
// names, bounded input files, memory estimates, hashed name lookups, link walks without
// recursion, the include byte budget, the ELF entry-point check.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "CoreTestSupport.h"
#include "framework/base/InputFile.h"
#include "framework/base/MemoryBudget.h"
#include "framework/base/PrintableText.h"
#include "framework/core/ElfSymbols.h"
#include "framework/core/OutputName.h"
#include "framework/core/Scene.h"

using namespace sutura;
using namespace sutura::test;
namespace fs = std::filesystem;

TEST(PrintableText, EscapesControlCharactersAndCuts) {
  EXPECT_EQ(printableText("a\x1b[31mb"), "a\\x1b[31mb");
  EXPECT_EQ(printableText(std::string(100, 'x'), 5), "xxxxx...");
  EXPECT_EQ(printableMessage("line one\nline\x07two"), "line one\nline\\x07two");
  const std::string cut = printableMessage(std::string(10000, 'y'), 100);
  EXPECT_EQ(cut.substr(0, 100), std::string(100, 'y'));
  EXPECT_CONTAINS(cut, "9900 more characters not shown");
  // Messages go through it: a raw escape never reaches the terminal.
  Message m;
  m.severity = Severity::Warning;
  m.text = "bad \x1b]0;title\x07";
  m.where = SourceLocation{"f.xml", 2};
  EXPECT_EQ(m.format(), "warning: f.xml:2: bad \\x1b]0;title\\x07");
}

TEST(OutputName, OnlyPlainNames) {
  EXPECT_EQ(outputNameProblem("metrics.json"), "");
  EXPECT_EQ(outputNameProblem("gravity_front.svg"), "");
  for (const char* bad : {"../x.json", "/tmp/x.json", "sub/x", "..", ".", ".hidden", "run.json",
                          ".sutura-results", "a\\b", "", "a\nb"})
    EXPECT_NE(outputNameProblem(bad), "") << bad;
  RunContext context("/results", Messages::fallback());
  EXPECT_CONTAINS(inputErrorOf([&] { context.outputFile("../escaped.json"); }), "plain file name");
  EXPECT_EQ(context.outputFile("a.json"), fs::path("/results/a.json"));
}

TEST(InputFile, IsBoundedBeforeItIsRead) {
  const fs::path dir = fs::temp_directory_path() / ("sutura-input-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "big.msh";
  std::ofstream(file) << "x";
  fs::resize_file(file, 3u << 20);  // sparse
  const std::uint64_t saved = inputFileLimit();
  setInputFileLimit(2u << 20);
  EXPECT_CONTAINS(inputErrorOf([&] { readInputFile(file.string(), "mesh file"); }),
                  "mesh file is 3 MiB, more than the limit of 2 MiB");
  setInputFileLimit(4u << 20);
  EXPECT_EQ(readInputFile(file.string(), "mesh file").size(), 3u << 20);
  setInputFileLimit(saved);
  EXPECT_CONTAINS(inputErrorOf([&] { readInputFile(dir.string(), "mesh file"); }), "is a folder");
  EXPECT_CONTAINS(inputErrorOf([&] { readInputFile("/dev/zero", "mesh file"); }), "not a regular file");
  bool noted = false;
  for (const auto& f : inputFilesRead()) noted = noted || f == fs::weakly_canonical(file).string();
  EXPECT_TRUE(noted);
  fs::remove_all(dir);
}

TEST(MemoryBudget, RefusesEstimatesBeyondTheMachine) {
  EXPECT_GT(memoryBudgetBytes(), 0u);
  checkMemoryEstimate(1e6, "a small thing");
  EXPECT_CONTAINS(inputErrorOf([] {
                    checkMemoryEstimate(1e30, "a huge mesh", {"s.xml", 3}, "Box 'b'", "n");
                  }),
                  "s.xml:3: Box 'b' field 'n': a huge mesh would need about");
  EXPECT_CONTAINS(inputErrorOf([] { checkMemoryEstimate(std::nan(""), "nothing"); }), "would need");
}

TEST(NodeIndex, FindsByNameAndNamesManyUnnamedInLinearTime) {
  std::string xml = "<Scene>\n";
  for (int i = 0; i < 5000; ++i) xml += "<TestProbe/>\n";
  xml += "<TestProbe name=\"TestProbe7\"/>\n</Scene>";
  auto scene = loadSceneFromString(xml, "/scenes/many.xml");
  Node& root = scene->root();
  ASSERT_EQ(root.components().size(), 5001u);
  // The given name keeps its name; the unnamed ones skip it.
  EXPECT_EQ(root.component("TestProbe7"), root.components().back());
  EXPECT_EQ(root.components()[0]->name(), "TestProbe");
  EXPECT_EQ(root.components()[6]->name(), "TestProbe8");
  EXPECT_NE(root.component("TestProbe5001"), nullptr);
  EXPECT_EQ(root.component("TestProbe5002"), nullptr);
  scene->link();
}

TEST(LinkWalks, LongChainsNeedNoRecursion) {
  const int n = 20000;
  std::string chain = "<Scene>\n";
  for (int i = 0; i < n; ++i)
    chain += "<TestProbe name=\"p" + std::to_string(i) + "\" peer=\"@p" + std::to_string(i + 1) +
             "\" number=\"@p" + std::to_string(i + 1) + ".number\"/>\n";
  chain += "<TestProbe name=\"p" + std::to_string(n) + "\" number=\"2\"/>\n</Scene>";
  auto scene = loadSceneFromString(chain, "/scenes/chain.xml");
  scene->link();
  // The value read through the whole chain, without recursion.
  auto* first = dynamic_cast<TestProbe*>(scene->root().component("p0"));
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->number(), 2.0);
  EXPECT_EQ(scene->initOrder().front()->name(), "p" + std::to_string(n));
  // Closed into a ring: both cycles are found.
  std::string ring = chain;
  ring.replace(ring.find("name=\"p" + std::to_string(n) + "\" number=\"2\""),
               std::string("name=\"p" + std::to_string(n) + "\" number=\"2\"").size(),
               "name=\"p" + std::to_string(n) + "\" peer=\"@p0\"");
  EXPECT_CONTAINS(inputErrorOf([&] { loadSceneFromString(ring, "/scenes/ring.xml")->link(); }),
                  "component links form a cycle");
  std::string fieldRing = chain;
  fieldRing.replace(fieldRing.find("number=\"2\""), 10, "number=\"@p0.number\"");
  EXPECT_CONTAINS(inputErrorOf([&] { loadSceneFromString(fieldRing, "/scenes/ring.xml")->link(); }),
                  "field links form a cycle");
}

TEST(IncludeBudget, FanOutIsRefusedByBytesNotByTime) {
  const fs::path dir = fs::temp_directory_path() / ("sutura-fanout-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "part.xml") << "<Scene><!-- " << std::string(1u << 20, 'x') << " --></Scene>\n";
  {
    std::ofstream mid(dir / "mid.xml");
    mid << "<Scene>\n";
    for (int i = 0; i < 50; ++i) mid << "<Include file=\"part.xml\"/>\n";
    mid << "</Scene>\n";
    std::ofstream main(dir / "main.xml");
    main << "<Scene>\n";
    for (int i = 0; i < 50; ++i) main << "<Include file=\"mid.xml\"/>\n";
    main << "</Scene>\n";
  }
  EXPECT_CONTAINS(inputErrorOf([&] { loadScene((dir / "main.xml").string()); }),
                  "more than 64 MiB of text (includes that fan out?)");
  fs::remove_all(dir);
}

TEST(ElfSymbols, ReadsTheEntryPointWithoutLoading) {
  std::string why;
  EXPECT_TRUE(elfDefinesSymbol(std::string(SUTURA_BINARY_DIR) + "/lib/libsutura_example.so",
                               "sutura_component_library_name", why))
      << why;
  EXPECT_FALSE(
      elfDefinesSymbol(std::string(SUTURA_BINARY_DIR) + "/lib/libsutura_example.so", "no_such_symbol", why));
  EXPECT_CONTAINS(why, "does not define no_such_symbol");
  EXPECT_FALSE(elfDefinesSymbol("/etc/hostname", "x", why));
  EXPECT_CONTAINS(why, "not a 64-bit ELF");
}
