#pragma once
// SuiteSparse's large blocks (CHOLMOD's supernodal factor above all) on transparent huge
// pages: framework/base/HugePages.h says why.

namespace sutura {

// Makes SuiteSparse (CHOLMOD, KLU) allocate through malloc/calloc/realloc followed by
// adviseHugePages (SuiteSparse_config's allocator hooks; free stays free, so blocks
// allocated before the call are freed as usual). Idempotent.
void useHugePagesInSuiteSparse();

}  // namespace sutura
