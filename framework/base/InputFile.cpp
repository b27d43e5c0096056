#include "framework/base/InputFile.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

#include "framework/base/PrintableText.h"

namespace sutura {

namespace fs = std::filesystem;

namespace {
std::atomic<std::uint64_t> gLimit{256ull << 20};
std::mutex gReadMutex;
std::vector<std::string> gRead;

}  // namespace

void noteInputFile(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  std::lock_guard<std::mutex> lock(gReadMutex);
  gRead.push_back(p.string());
}

std::vector<std::string> inputFilesRead() {
  std::lock_guard<std::mutex> lock(gReadMutex);
  return gRead;
}

std::uint64_t inputFileLimit() { return gLimit.load(); }
void setInputFileLimit(std::uint64_t bytes) { gLimit.store(bytes); }

std::string inputFileProblem(const std::string& path, const std::string& what) {
  std::error_code ec;
  fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) return what + " not found";
  if (fs::is_directory(status)) return what + " is a folder, not a file";
  if (!fs::is_regular_file(status)) return what + " is not a regular file (a device or a pipe?)";
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return "cannot read the size of the " + what + ": " + ec.message();
  if (size > inputFileLimit())
    return what + " is " + std::to_string(size >> 20) + " MiB, more than the limit of " +
           std::to_string(inputFileLimit() >> 20) +
           " MiB (raise it with --max-input-mib if the file is right)";
  return {};
}

template <class Error>
std::string readInputFile(const std::string& path, const std::string& what) {
  if (std::string why = inputFileProblem(path, what); !why.empty()) throw Error(why, {path, 0});
  noteInputFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open the " + what + ": " + std::strerror(errno), {path, 0});
  std::string text;
  // Read at most the limit + 1 bytes: a file that grows while it is read is still bounded.
  const std::uint64_t limit = inputFileLimit();
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit) throw Error(what + " grew past the limit while it was read", {path, 0});
  }
  if (in.bad()) throw Error("error while reading the " + what, {path, 0});
  return text;
}

template std::string readInputFile<InputError>(const std::string&, const std::string&);
template std::string readInputFile<MeshError>(const std::string&, const std::string&);

}  // namespace sutura
