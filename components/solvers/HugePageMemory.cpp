#include "components/solvers/HugePageMemory.h"

#include <SuiteSparse_config.h>

#include <cstdint>
#include <cstdlib>

#include "framework/base/HugePages.h"

namespace sutura {

namespace {
void* hugeMalloc(std::size_t bytes) {
  void* p = std::malloc(bytes);
  adviseHugePages(p, bytes);
  return p;
}
void* hugeCalloc(std::size_t count, std::size_t size) {
  void* p = std::calloc(count, size);
  if (size && count <= SIZE_MAX / size) adviseHugePages(p, count * size);
  return p;
}
void* hugeRealloc(void* old, std::size_t bytes) {
  void* p = std::realloc(old, bytes);
  adviseHugePages(p, bytes);
  return p;
}
}  // namespace

void useHugePagesInSuiteSparse() {
  SuiteSparse_config.malloc_func = hugeMalloc;
  SuiteSparse_config.calloc_func = hugeCalloc;
  SuiteSparse_config.realloc_func = hugeRealloc;
  SuiteSparse_config.free_func = std::free;
}

}  // namespace sutura
