#include "framework/base/MemoryBudget.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sutura {

std::uint64_t memoryBudgetBytes() {
  std::uint64_t total = UINT64_MAX;
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0)
    total = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize);
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    total = std::min<std::uint64_t>(total, limit.rlim_cur);
  return total / 2;
}

void checkMemoryEstimate(double estimatedBytes, const std::string& what, const SourceLocation& where,
                         const std::string& component, const std::string& field) {
  const double budget = static_cast<double>(memoryBudgetBytes());
  if (std::isfinite(estimatedBytes) && estimatedBytes <= budget) return;
  char text[160];
  std::snprintf(text, sizeof text, " would need about %.3g GiB, more than the %.3g GiB this machine allows",
                estimatedBytes / double(1ull << 30), budget / double(1ull << 30));
  throw InputError(what + text, where, component, field);
}

double tetMeshRunBytes(double nodes, double tetrahedra) { return 1536.0 * tetrahedra + 1024.0 * nodes; }

}  // namespace sutura
