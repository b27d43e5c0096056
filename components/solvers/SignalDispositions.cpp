#include "components/solvers/SignalDispositions.h"

namespace sutura {

SignalDispositions::SignalDispositions() {
  saved_ = ::sigaction(SIGTERM, nullptr, &term_) == 0 && ::sigaction(SIGABRT, nullptr, &abort_) == 0;
}

SignalDispositions::~SignalDispositions() {
  if (!saved_) return;
  ::sigaction(SIGTERM, &term_, nullptr);
  ::sigaction(SIGABRT, &abort_, nullptr);
}

}  // namespace sutura
