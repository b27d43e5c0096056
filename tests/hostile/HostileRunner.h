#pragma once
// Runs the sutura program on hostile input in a sandbox and reports what it did: exit code
// (or the signal that ended it), output, whether it finished within its time bound, and
// every change to the sandbox outside the results folder.
//
// The sandbox is a fresh temporary folder:
//   in/       the hostile files of the case (scenes, meshes, lists, libraries)
//   work/     the working folder of the program; results go to work/results
//   outside/  a folder with a file of its own, where no run may write
// The program runs under an address-space limit (setrlimit RLIMIT_AS) and a timeout (it
// is killed past it), with OMP_NUM_THREADS=1.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace sutura::hostile {

struct Limits {
  double seconds = 20;                           // killed past this
  unsigned long long addressSpace = 3ull << 30;  // bytes
};

struct Outcome {
  int exitCode = -1;  // -1 when ended by a signal
  int signal = 0;
  bool timedOut = false;
  std::string output;  // stdout + stderr
};

class Sandbox {
 public:
  Sandbox();
  ~Sandbox();
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path in() const { return root_ / "in"; }
  std::filesystem::path work() const { return root_ / "work"; }
  std::filesystem::path results() const { return root_ / "work" / "results"; }
  std::filesystem::path outside() const { return root_ / "outside"; }

  // Writes `text` to in/<relative> (folders made as needed); returns the path.
  std::filesystem::path write(const std::string& relative, const std::string& text) const;

  // Every entry under the root but the results folder and its temporary siblings
  // (.results.partial-*, checked apart): path -> type, size, mode, mtime.
  std::map<std::string, std::string> snapshot() const;

 private:
  std::filesystem::path root_;
};

// Runs `program args` in `workDir`, with the environment `env` added (NAME=VALUE; an
// entry "NAME=" unsets NAME), under `limits`.
Outcome runProgram(const std::string& program, const std::vector<std::string>& args,
                   const std::filesystem::path& workDir, const std::vector<std::string>& env = {},
                   const Limits& limits = {});

// What changed between two snapshots, one line per entry ("" when nothing).
std::string describeChanges(const std::map<std::string, std::string>& before,
                            const std::map<std::string, std::string>& after);

// Runs the program, started in the background; returns its pid (the caller signals it and
// calls waitProgram).
pid_t startProgram(const std::string& program, const std::vector<std::string>& args,
                   const std::filesystem::path& workDir, const std::filesystem::path& outputFile);
Outcome waitProgram(pid_t pid, const std::filesystem::path& outputFile, double seconds);

}  // namespace sutura::hostile
