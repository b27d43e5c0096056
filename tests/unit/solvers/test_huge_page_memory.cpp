// Huge-page advice (framework/base/HugePages.h) and SuiteSparse's allocator hooks
// (components/solvers/HugePageMemory.h): a hint that never changes contents or results.
#include <gtest/gtest.h>

#include <SuiteSparse_config.h>

#include <cstdlib>
#include <vector>

#include "components/solvers/HugePageMemory.h"
#include "framework/base/HugePages.h"
#include "tests/unit/solvers/SolverTestProblems.h"

namespace sutura {
namespace {

TEST(HugePages, AdviceKeepsTheContentsOfLargeAndSmallBlocks) {
  for (std::size_t bytes : {std::size_t(100), kHugePageBlock - 1, 3 * kHugePageBlock + 12345}) {
    std::vector<unsigned char> block(bytes);
    for (std::size_t i = 0; i < bytes; ++i) block[i] = static_cast<unsigned char>(i * 7 + 3);
    adviseHugePages(block.data(), bytes);
    bool same = true;
    for (std::size_t i = 0; i < bytes; ++i) same = same && block[i] == static_cast<unsigned char>(i * 7 + 3);
    EXPECT_TRUE(same) << bytes << " bytes";
  }
  adviseHugePages(nullptr, 3 * kHugePageBlock);  // nothing to advise: no crash
}

TEST(HugePages, SuiteSparseAllocatesZeroesAndReallocatesThroughTheHooks) {
  useHugePagesInSuiteSparse();
  useHugePagesInSuiteSparse();  // idempotent
  const std::size_t n = 2 * kHugePageBlock / sizeof(double);
  auto* a = static_cast<double*>(SuiteSparse_config.calloc_func(n, sizeof(double)));
  ASSERT_NE(a, nullptr);
  bool zero = true;
  for (std::size_t i = 0; i < n; ++i) zero = zero && a[i] == 0.0;
  EXPECT_TRUE(zero);
  for (std::size_t i = 0; i < n; ++i) a[i] = double(i);
  a = static_cast<double*>(SuiteSparse_config.realloc_func(a, 2 * n * sizeof(double)));
  ASSERT_NE(a, nullptr);
  bool kept = true;
  for (std::size_t i = 0; i < n; ++i) kept = kept && a[i] == double(i);
  EXPECT_TRUE(kept);
  SuiteSparse_config.free_func(a);
  // A CHOLMOD factorisation with the hooks in place solves as before.
  EXPECT_LT(test::cholmodGridResidual(40, 30), 1e-12);
}

}  // namespace
}  // namespace sutura
