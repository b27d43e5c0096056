#include "tools/cli/OutputFolder.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <string>

#include "framework/base/Error.h"
#include "framework/base/InputFile.h"
#include "framework/base/PrintableText.h"
#include "framework/core/OutputName.h"
#include "tools/cli/InterruptCleanup.h"

namespace sutura::cli {

namespace fs = std::filesystem;

namespace {

bool isSameOrAncestor(const fs::path& maybeAncestor, const fs::path& path) {
  auto a = maybeAncestor.begin(), p = path.begin();
  for (; a != maybeAncestor.end(); ++a, ++p) {
    if (a->empty()) continue;  // trailing separator
    if (p == path.end() || *a != *p) return false;
  }
  return true;
}

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || !name[0]) return "host";
  std::string h;
  for (const char* c = name; *c; ++c)
    h += (std::isalnum(static_cast<unsigned char>(*c)) || *c == '-') ? *c : '_';
  return h;
}

// ".NAME.partial-HOST-PID" and ".NAME.old-HOST-PID" of this host whose process is gone.
void removeStaleSiblings(const fs::path& final) {
  const std::string name = final.filename().string(), host = hostName();
  std::error_code ec;
  for (const auto& kind : {".partial-", ".old-"}) {
    const std::string prefix = "." + name + kind + host + "-";
    for (fs::directory_iterator it(final.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
      const std::string entry = it->path().filename().string();
      if (entry.rfind(prefix, 0) != 0) continue;
      const std::string pid = entry.substr(prefix.size());
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
      const pid_t p = static_cast<pid_t>(std::stol(pid));
      if (p == ::getpid() || ::kill(p, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
      std::error_code ignored;
      if (std::string(kind) == ".old-" && !fs::exists(final, ignored))
        fs::rename(it->path(), final, ignored);  // a replace cut short: its results are the last ones
      else
        fs::remove_all(it->path(), ignored);
    }
  }
}

fs::path markerPath(const fs::path& folder) { return folder / kResultsMarkerFile; }

}  // namespace

bool OutputFolder::readMarker(const fs::path& folder, std::vector<std::string>& files) {
  files.clear();
  std::error_code ec;
  const fs::path marker = markerPath(folder);
  if (!fs::is_regular_file(fs::symlink_status(marker, ec)) || fs::file_size(marker, ec) > (1u << 20))
    return false;
  std::ifstream in(marker);
  std::string line;
  if (!std::getline(in, line) || line != kMarkerHeader) return false;
  while (std::getline(in, line)) {
    if (line.rfind("file ", 0) != 0) return false;
    std::string name = line.substr(5);
    if (!outputNameProblem(name).empty() && name != kRunRecordFile) return false;
    files.push_back(name);
  }
  return true;
}

void OutputFolder::refuseInputsInside() const {
  for (const std::string& input : inputFilesRead())
    if (isSameOrAncestor(final_, fs::path(input)))
      throw InputError(
          "output folder '" + final_.string() + "' holds '" + printableText(input, 200) +
          "', a file this run reads; results go into a folder of their own, e.g. --out out/run1");
}

OutputFolder::OutputFolder(fs::path finalDir) {
  std::error_code ec;
  const std::string given = printableText(finalDir.string(), 200);
  final_ = fs::weakly_canonical(fs::absolute(finalDir), ec);
  if (ec) final_ = fs::absolute(finalDir).lexically_normal();
  if (final_.filename().empty()) final_ = final_.parent_path();  // "out/x/" -> "out/x"
  fs::path cwd = fs::current_path(ec);
  if (final_ == final_.root_path() || (!ec && isSameOrAncestor(final_, fs::weakly_canonical(cwd, ec))))
    throw InputError(
        "output folder '" + given +
        "' is the working folder or one of its parents; choose a folder for the results, e.g. --out out/run1");
  refuseInputsInside();
  const fs::file_status status = fs::symlink_status(final_, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw InputError("output folder '" + given + "' exists and is not a folder");
    std::vector<std::string> files;
    if (!fs::is_empty(final_, ec) && !readMarker(final_, files))
      throw InputError("output folder '" + given +
                       "' exists, is not empty and was not written by sutura (it has no " +
                       kResultsMarkerFile + " marker); remove it or choose another folder");
  }
  fs::create_directories(final_.parent_path(), ec);
  if (ec)
    throw InputError("cannot create the folder '" + final_.parent_path().string() + "': " + ec.message());
  removeStaleSiblings(final_);
  temporary_ = final_.parent_path() / ("." + final_.filename().string() + ".partial-" + hostName() + "-" +
                                       std::to_string(::getpid()));
  fs::remove_all(temporary_, ec);
  setInterruptCleanupFolder(temporary_);
  fs::create_directory(temporary_, ec);
  if (ec) {
    setInterruptCleanupFolder({});
    throw InputError("cannot create the folder '" + temporary_.string() + "': " + ec.message());
  }
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temporary_, ec);
  setInterruptCleanupFolder({});
}

void OutputFolder::commit() {
  refuseInputsInside();  // a component may have read a file during the run
  std::error_code ec;
  {
    // The marker: every file of the run, written last.
    std::vector<std::string> names;
    for (fs::directory_iterator it(temporary_, ec), end; !ec && it != end; it.increment(ec))
      names.push_back(it->path().filename().string());
    std::ofstream out(markerPath(temporary_));
    out << kMarkerHeader << '\n';
    for (const auto& n : names) out << "file " << n << '\n';
    out.close();
    if (!out) throw InputError("cannot write " + markerPath(temporary_).string());
  }
  InterruptGuard guard;  // Ctrl-C now waits until the results are in place
  std::vector<std::string> earlier;
  const bool exists = fs::exists(fs::symlink_status(final_, ec));
  if (exists && !fs::is_empty(final_, ec) && !readMarker(final_, earlier))
    throw InputError("output folder '" + final_.string() + "' changed during the run and is not sutura's");
  if (exists) {
    // Only what sutura wrote there, then its marker.
    for (const auto& name : earlier) fs::remove_all(final_ / name, ec);
    fs::remove(markerPath(final_), ec);
  }
  if (!exists || fs::is_empty(final_, ec)) {
    if (exists) fs::remove(final_, ec);
    fs::rename(temporary_, final_, ec);
    if (ec) throw InputError("cannot move the results into '" + final_.string() + "': " + ec.message());
  } else {
    // The user's own files stay: sutura's files move in beside them.
    for (fs::directory_iterator it(temporary_, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code moved;
      fs::rename(it->path(), final_ / it->path().filename(), moved);
      if (moved)
        throw InputError("cannot move " + it->path().filename().string() + " into '" + final_.string() +
                         "': " + moved.message());
    }
    fs::remove_all(temporary_, ec);
  }
  committed_ = true;
  guard.setFolder({});
}

}  // namespace sutura::cli
