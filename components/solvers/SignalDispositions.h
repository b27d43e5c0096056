#pragma once
// METIS (the nested-dissection ordering CHOLMOD's analysis calls) traps SIGTERM and SIGABRT
// while it runs: GKlib installs its own handlers with signal() and puts the previous ones
// back the same way, that is with System V semantics (a one-shot handler, no SA_RESTART),
// which is not how the program installed them. This guard saves the dispositions of those
// two signals and restores them exactly when it goes out of scope. (A SIGTERM that arrives
// while METIS runs is taken by GKlib's handler and ends METIS, not the program: the guard
// cannot give it back; docs/architecture.md, "Signals".)
#include <csignal>

namespace sutura {

class SignalDispositions {
 public:
  SignalDispositions();
  ~SignalDispositions();
  SignalDispositions(const SignalDispositions&) = delete;
  SignalDispositions& operator=(const SignalDispositions&) = delete;

 private:
  struct sigaction term_ {
  }, abort_{};
  bool saved_ = false;
};

}  // namespace sutura
