#include "tools/cli/OutputFolder.h"

#include <unistd.h>

#include <string>

#include "framework/base/Error.h"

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

}  // namespace

OutputFolder::OutputFolder(fs::path finalDir) {
  std::error_code ec;
  final_ = fs::weakly_canonical(fs::absolute(finalDir), ec);
  if (ec) final_ = fs::absolute(finalDir).lexically_normal();
  if (final_.filename().empty()) final_ = final_.parent_path();  // "out/x/" -> "out/x"
  fs::path cwd = fs::current_path(ec);
  if (final_ == final_.root_path() || (!ec && isSameOrAncestor(final_, fs::weakly_canonical(cwd, ec))))
    throw InputError(
        "output folder '" + finalDir.string() +
        "' is the working folder or one of its parents; choose a folder for the results, e.g. --out out/run1");
  if (fs::exists(final_, ec)) {
    if (!fs::is_directory(final_, ec))
      throw InputError("output folder '" + finalDir.string() + "' exists and is not a folder");
    bool empty = fs::is_empty(final_, ec);
    if (!empty && !fs::exists(final_ / kMarkerFile, ec))
      throw InputError("output folder '" + finalDir.string() +
                       "' exists and was not written by sutura (it has no " + kMarkerFile +
                       "); remove it or choose another folder");
  }
  fs::create_directories(final_.parent_path(), ec);
  if (ec)
    throw InputError("cannot create the folder '" + final_.parent_path().string() + "': " + ec.message());
  temporary_ =
      final_.parent_path() / ("." + final_.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(temporary_, ec);
  fs::create_directory(temporary_, ec);
  if (ec) throw InputError("cannot create the folder '" + temporary_.string() + "': " + ec.message());
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temporary_, ec);
}

void OutputFolder::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(final_, ec)) {
    old = final_.parent_path() / ("." + final_.filename().string() + ".old-" + std::to_string(::getpid()));
    fs::remove_all(old, ec);
    fs::rename(final_, old, ec);
    if (ec) throw InputError("cannot replace the output folder '" + final_.string() + "': " + ec.message());
  }
  fs::rename(temporary_, final_, ec);
  if (ec) {
    std::error_code ignored;
    if (!old.empty()) fs::rename(old, final_, ignored);  // put the earlier results back
    throw InputError("cannot move the results into '" + final_.string() + "': " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace sutura::cli
