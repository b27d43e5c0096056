#pragma once
// Reading an input file (a mesh, a regression reference) whole, bounded: it must be a
// regular file (not a device, pipe or folder) and at most inputFileLimit() bytes, checked
// before anything is read, so that a huge or sparse file is an input error naming the
// file instead of an exhausted memory. The limit (default 256 MiB) is raised by the
// command line (--max-input-mib) for the rare real mesh that is larger.
#include <cstdint>
#include <string>
#include <vector>

#include "framework/base/Error.h"

namespace sutura {

std::uint64_t inputFileLimit();
void setInputFileLimit(std::uint64_t bytes);

// The bytes of `path`. `what` names the kind of file in messages ("mesh file"). Throws
// `Error` (InputError or MeshError) naming the path when it is missing, not a regular
// file, over the limit or unreadable.
template <class Error = InputError>
std::string readInputFile(const std::string& path, const std::string& what);

// Every input file read so far (scene files, includes, meshes, references), as absolute
// canonical paths: the results folder may not contain any of them (tools/cli/OutputFolder).
void noteInputFile(const std::string& path);
std::vector<std::string> inputFilesRead();

// Why `path` cannot be read as an input file, "" when it can (used by readInputFile).
std::string inputFileProblem(const std::string& path, const std::string& what);

}  // namespace sutura
