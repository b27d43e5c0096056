#include "tools/cli/InterruptCleanup.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <thread>

namespace sutura::cli {

namespace fs = std::filesystem;

namespace {

std::mutex& cleanupMutex() {
  static std::mutex m;
  return m;
}
fs::path& cleanupFolder() {
  static fs::path folder;
  return folder;
}

// The self-pipe: the handler only writes the signal's number into it (write() is
// async-signal-safe); the cleanup thread reads it and does the work in ordinary code.
int gPipe[2] = {-1, -1};

extern "C" void onInterrupt(int signal) {
  const int saved = errno;
  const unsigned char number = static_cast<unsigned char>(signal);
  ssize_t ignored = ::write(gPipe[1], &number, 1);
  (void)ignored;
  errno = saved;
}

}  // namespace

void installInterruptCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (::pipe2(gPipe, O_CLOEXEC) != 0) return;
    for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (sigaction(signal, nullptr, &old) != 0) continue;
      if (old.sa_handler == SIG_IGN)
        continue;  // ignored by who started us (nohup, a background job): stays so
      struct sigaction action {};
      action.sa_handler = onInterrupt;
      sigemptyset(&action.sa_mask);
      action.sa_flags = SA_RESTART;
      sigaction(signal, &action, nullptr);
    }
    std::thread([] {
      unsigned char number = 0;
      for (;;) {
        const ssize_t n = ::read(gPipe[0], &number, 1);
        if (n == 1) break;
        if (n < 0 && errno == EINTR) continue;
        return;
      }
      const int signal = number;
      std::lock_guard<std::mutex> lock(cleanupMutex());  // waits for a commit in progress
      std::error_code ec;
      if (!cleanupFolder().empty()) fs::remove_all(cleanupFolder(), ec);
      cleanupFolder().clear();
      // Die of the signal, as the shell expects, with the lock held: no commit can start.
      struct sigaction dfl {};
      dfl.sa_handler = SIG_DFL;
      sigemptyset(&dfl.sa_mask);
      sigaction(signal, &dfl, nullptr);
      sigset_t one;
      sigemptyset(&one);
      sigaddset(&one, signal);
      pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
      ::raise(signal);
      ::_exit(128 + signal);
    }).detach();
  });
}

void setInterruptCleanupFolder(const fs::path& folder) {
  std::lock_guard<std::mutex> lock(cleanupMutex());
  cleanupFolder() = folder;
}

InterruptGuard::InterruptGuard() { cleanupMutex().lock(); }
InterruptGuard::~InterruptGuard() { cleanupMutex().unlock(); }
void InterruptGuard::setFolder(const fs::path& folder) { cleanupFolder() = folder; }

}  // namespace sutura::cli
