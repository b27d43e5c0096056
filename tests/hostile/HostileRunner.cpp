#include "HostileRunner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace sutura::hostile {

namespace fs = std::filesystem;

Sandbox::Sandbox() {
  std::string pattern = (fs::temp_directory_path() / "sutura-hostile-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  root_ = pattern;
  fs::create_directories(in());
  fs::create_directories(work());
  fs::create_directories(outside());
  std::ofstream(outside() / "keep.txt") << "a file of the user's own\n";
  std::ofstream(work() / "notes.txt") << "the user's notes\n";
}

Sandbox::~Sandbox() {
  std::error_code ec;
  // Make everything removable again (some cases make files read-only or writable).
  fs::remove_all(root_, ec);
}

fs::path Sandbox::write(const std::string& relative, const std::string& text) const {
  fs::path p = in() / relative;
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
  return p;
}

std::map<std::string, std::string> Sandbox::snapshot() const {
  std::map<std::string, std::string> entries;
  const std::string skip = results().string();
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root_, fs::directory_options::none, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string path = it->path().string();
    // The results folder and sutura's temporary siblings of it (checked apart: none may remain).
    const bool sibling = it->path().parent_path() == results().parent_path() &&
                         it->path().filename().string().rfind(".results.", 0) == 0;
    if (sibling) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (path == skip || path.rfind(skip + "/", 0) == 0) {
      if (it->is_directory() && path == skip) it.disable_recursion_pending();
      continue;
    }
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) continue;
    std::ostringstream d;
    d << (S_ISDIR(st.st_mode)   ? "dir"
          : S_ISLNK(st.st_mode) ? "link"
                                : "file")
      << " mode " << std::oct << (st.st_mode & 07777) << std::dec;
    if (!S_ISDIR(st.st_mode))
      d << " size " << st.st_size << " mtime " << st.st_mtim.tv_sec << "." << st.st_mtim.tv_nsec;
    entries[path.substr(root_.string().size())] = d.str();
  }
  return entries;
}

std::string describeChanges(const std::map<std::string, std::string>& before,
                            const std::map<std::string, std::string>& after) {
  std::string changes;
  for (const auto& [path, what] : before) {
    auto it = after.find(path);
    if (it == after.end())
      changes += "removed " + path + "\n";
    else if (it->second != what)
      changes += "changed " + path + ": " + what + " -> " + it->second + "\n";
  }
  for (const auto& [path, what] : after)
    if (!before.count(path)) changes += "added " + path + " (" + what + ")\n";
  return changes;
}

namespace {

[[noreturn]] void execChild(const std::string& program, const std::vector<std::string>& args,
                            const fs::path& workDir, const std::vector<std::string>& env,
                            const Limits& limits, int outFd) {
  ::dup2(outFd, 1);
  ::dup2(outFd, 2);
  ::close(outFd);
  int devNull = ::open("/dev/null", O_RDONLY);
  if (devNull >= 0) ::dup2(devNull, 0);
  if (::chdir(workDir.c_str()) != 0) ::_exit(120);
  rlimit as{limits.addressSpace, limits.addressSpace};
  ::setrlimit(RLIMIT_AS, &as);
  rlimit core{0, 0};
  ::setrlimit(RLIMIT_CORE, &core);
  ::setenv("OMP_NUM_THREADS", "1", 1);
  ::unsetenv("SUTURA_PLUGIN_PATH");
  for (const std::string& e : env) {
    const auto eq = e.find('=');
    if (eq == e.size() - 1)
      ::unsetenv(e.substr(0, eq).c_str());
    else
      ::setenv(e.substr(0, eq).c_str(), e.substr(eq + 1).c_str(), 1);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(program.c_str(), argv.data());
  ::_exit(127);
}

pid_t start(const std::string& program, const std::vector<std::string>& args, const fs::path& workDir,
            const std::vector<std::string>& env, const Limits& limits, const fs::path& outputFile) {
  int fd = ::open(outputFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) throw std::runtime_error("cannot open " + outputFile.string());
  pid_t pid = ::fork();
  if (pid == 0) execChild(program, args, workDir, env, limits, fd);
  ::close(fd);
  if (pid < 0) throw std::runtime_error("fork failed");
  return pid;
}

}  // namespace

Outcome waitProgram(pid_t pid, const fs::path& outputFile, double seconds) {
  Outcome o;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  for (;;) {
    pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      o.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (WIFEXITED(status)) o.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  std::ifstream in(outputFile, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  o.output = text.str();
  std::error_code ec;
  fs::remove(outputFile, ec);
  return o;
}

Outcome runProgram(const std::string& program, const std::vector<std::string>& args, const fs::path& workDir,
                   const std::vector<std::string>& env, const Limits& limits) {
  const fs::path output = workDir.parent_path() / ".output.txt";
  pid_t pid = start(program, args, workDir, env, limits, output);
  return waitProgram(pid, output, limits.seconds);
}

pid_t startProgram(const std::string& program, const std::vector<std::string>& args, const fs::path& workDir,
                   const fs::path& outputFile) {
  return start(program, args, workDir, {}, Limits{}, outputFile);
}

}  // namespace sutura::hostile
