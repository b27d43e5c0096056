// SignalDispositions (components/solvers/SignalDispositions.h): CHOLMOD's analysis runs
// METIS, whose GKlib swaps the handlers of SIGTERM and SIGABRT while it runs and puts them
// back with System V semantics; the solver must leave them exactly as the program set them.
#include <gtest/gtest.h>

#include <csignal>

#include "components/solvers/SignalDispositions.h"
#include "tests/unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

extern "C" void noteSignal(int) {}

struct Installed {
  struct sigaction term {
  }, abort{};
};

Installed read() {
  Installed now;
  sigaction(SIGTERM, nullptr, &now.term);
  sigaction(SIGABRT, nullptr, &now.abort);
  return now;
}

// A handler installed the way the program installs its own (sigaction, SA_RESTART, not
// one-shot), and the previous dispositions put back at the end of the test.
class ProgramHandlers : public ::testing::Test {
 protected:
  void SetUp() override {
    before_ = read();
    struct sigaction a {};
    a.sa_handler = noteSignal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESTART;
    sigaction(SIGTERM, &a, nullptr);
    sigaction(SIGABRT, &a, nullptr);
  }
  void TearDown() override {
    sigaction(SIGTERM, &before_.term, nullptr);
    sigaction(SIGABRT, &before_.abort, nullptr);
  }
  static void expectProgramHandlers(const char* where) {
    const Installed now = read();
    for (const struct sigaction* s : {&now.term, &now.abort}) {
      EXPECT_EQ(s->sa_handler, noteSignal) << where;
      EXPECT_TRUE(s->sa_flags & SA_RESTART) << where;
      EXPECT_FALSE(s->sa_flags & SA_RESETHAND) << where << ": the handler became one-shot";
      EXPECT_FALSE(s->sa_flags & SA_NODEFER) << where;
    }
  }

 private:
  Installed before_;
};

TEST_F(ProgramHandlers, TheGuardRestoresWhatSysVSignalReplaced) {
  {
    const SignalDispositions keep;
    // What GKlib does: its own handler, then the old one back through System V signal().
    sysv_signal(SIGTERM, SIG_IGN);
    sysv_signal(SIGABRT, SIG_IGN);
    sysv_signal(SIGTERM, noteSignal);
    sysv_signal(SIGABRT, noteSignal);
  }
  expectProgramHandlers("after the guard");
}

// The analysis itself (AMD and METIS both tried) leaves the program's handlers as they were.
TEST_F(ProgramHandlers, CholmodAnalysisLeavesTheProgramsHandlers) {
  EXPECT_LT(test::cholmodGridResidual(60, 50), 1e-12);
  expectProgramHandlers("after cholmod_analyze");
}

}  // namespace
}  // namespace sutura
