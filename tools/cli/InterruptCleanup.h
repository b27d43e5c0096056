#pragma once
// Ctrl-C (SIGINT) or SIGTERM during a run removes the run's temporary results folder before
// the program ends, so that no ".NAME.partial-..." folder is left behind. The signal
// handler only writes the signal's number into a pipe (async-signal-safe, whichever thread
// the signal lands on); a cleanup thread reads it and removes the folder in ordinary code.
// After the cleanup the signal is raised again with its default action, so the shell sees
// the program ended by it. A signal that was ignored when sutura started (nohup) stays
// ignored. (SIGKILL cannot be caught: the next
// run removes partial folders of processes that no longer exist, OutputFolder.h.)
#include <filesystem>

namespace sutura::cli {

// Call at the start of main().
void installInterruptCleanup();
// The folder to remove on a signal ("" for none). Thread-safe.
void setInterruptCleanupFolder(const std::filesystem::path& folder);
// Held while a results folder is moved into place: a signal waits for it to end.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  // setInterruptCleanupFolder() for the holder of the guard.
  void setFolder(const std::filesystem::path& folder);
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

}  // namespace sutura::cli
