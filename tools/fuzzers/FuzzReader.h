#pragma once
// The body shared by the file-reader fuzzers: any input must be read, or refused with an
// InputError (MeshError is one); any other exception, a crash, a sanitizer report, a hang
// or an allocation over libFuzzer's limit is a defect.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/base/Error.h"

namespace sutura::fuzz {

template <class Read>
int fuzzReader(const std::uint8_t* data, std::size_t size, Read read) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    read(std::move(text));
  } catch (const InputError&) {
    // The expected outcome for bad input.
  }
  return 0;
}

}  // namespace sutura::fuzz
