// `sutura regress` end to end, in a temporary folder with its own list, scenes and
// references: a missing reference fails with a hint, --update writes only the named scene,
// a rerun passes, a perturbed reference fails, a changed tolerance in the list is honoured.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/TestPaths.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string output;
};

Result regress(const fs::path& dir, const std::string& args) {
  const std::string command = "cd '" + dir.string() + "' && '" + sutura::test::suturaProgram() +
                              "' regress --list regression.list " + args + " 2>/dev/null";
  Result r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kScene = R"(<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="2 2 2"/>
  <Node name="gravity">
    <NeoHookean name="tissue" mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <Gravity name="weight" mesh="@/block" density="1000" acceleration="0 0 -9.81"/>
    <FixedConstraint name="base" mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver name="solver"/>
  </Node>
</Scene>
)";

class RegressCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(sutura::test::suturaProgram())) GTEST_SKIP() << "no sutura program built";
    dir_ = fs::temp_directory_path() / ("sutura-regress-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "scenes");
    write(dir_ / "scenes" / "block.xml", kScene);
    writeList("1e-9");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  void writeList(const std::string& absTolerance) {
    write(dir_ / "regression.list", "scenes scenes\nreferences refs\ntolerance abs=" + absTolerance +
                                        " rel=0\n"
                                        "scene block\n"
                                        "scene heavy\n  file block.xml\n  set gravity/weight.density=1200\n");
  }
  fs::path dir_;
};

TEST_F(RegressCommand, MissingUpdatePassPerturbTolerance) {
  Result r = regress(dir_, "block");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("MISSING"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--update block"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "refs" / "block.ref"));  // never created silently

  r = regress(dir_, "--update block");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("created"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "refs" / "block.ref"));
  EXPECT_FALSE(fs::exists(dir_ / "refs" / "heavy.ref"));  // only what was asked

  r = regress(dir_, "block");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos) << r.output;

  // Move node 13 (the middle of the block) by 1e-6 m in x in the reference.
  std::string ref = read(dir_ / "refs" / "block.ref");
  const auto at = ref.find("\n13 ");
  ASSERT_NE(at, std::string::npos);
  const auto end = ref.find(' ', at + 4);
  const double x = std::stod(ref.substr(at + 4, end - at - 4));
  char moved[40];
  std::snprintf(moved, sizeof moved, "%.17g", x + 1e-6);
  ref.replace(at + 4, end - at - 4, moved);
  write(dir_ / "refs" / "block.ref", ref);
  r = regress(dir_, "block");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("node 13"), std::string::npos) << r.output;

  // A looser tolerance in the list accepts the same difference.
  writeList("2e-6");
  r = regress(dir_, "block");
  EXPECT_EQ(r.code, 0) << r.output;

  // The other entry has no reference yet: running all of them fails on it alone.
  r = regress(dir_, "");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("heavy"), std::string::npos);
  EXPECT_NE(r.output.find("1 of 2"), std::string::npos) << r.output;

  // Unknown names are input errors, not silently skipped.
  EXPECT_EQ(regress(dir_, "nosuch").code, 1);
}

// The same equilibrium reached in more solver iterations than the reference's allows
// (default 1.5x + 2) fails `regress`; the list can state another factor. The slow run is
// made by a reference that claims fewer iterations than the solver needs.
TEST_F(RegressCommand, IterationGrowthFails) {
  ASSERT_EQ(regress(dir_, "--update block").code, 0);
  const std::string ref = read(dir_ / "refs" / "block.ref");
  const auto at = ref.find("\niterations ");
  ASSERT_NE(at, std::string::npos) << ref;
  const auto end = ref.find('\n', at + 1);
  const int taken = std::stoi(ref.substr(at + 12, end - at - 12));
  ASSERT_GE(taken, 3) << "the block needs a few Newton iterations";
  // Claim a count n with 1.5 n + 2 < taken: taken = 3 or more needs n = 0.
  std::string claimed = ref;
  claimed.replace(at + 12, end - at - 12, "0");
  write(dir_ / "refs" / "block.ref", claimed);
  Result r = regress(dir_, "block");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find(std::to_string(taken) + " solver iterations, the reference took 0"),
            std::string::npos)
      << r.output;
  // A list that allows 1x + (taken) accepts it; 1x + (taken - 1) does not.
  auto list = [&](int slack) {
    write(dir_ / "regression.list",
          "scenes scenes\nreferences refs\ntolerance abs=1e-9 rel=0 iterations=1x+" + std::to_string(slack) +
              "\nscene block\n");
  };
  list(taken);
  EXPECT_EQ(regress(dir_, "block").code, 0);
  list(taken - 1);
  EXPECT_EQ(regress(dir_, "block").code, 1);
}

}  // namespace
