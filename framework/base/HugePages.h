#pragma once
// Transparent huge pages for large blocks. Where the kernel gives huge pages only on request
// (/sys/kernel/mm/transparent_hugepage/enabled = madvise, Debian's default), every 4 KiB
// page of a fresh block costs a page fault on its first touch, and a fault is dear in a
// virtual machine: on the 20k-tetrahedron peer-benchmark cap (bench/peers) the faults of
// the Cholesky factor, the Hessian and the scatter plan were about a fifth of a whole
// `sutura run`. With MADV_HUGEPAGE the kernel maps 2 MiB pages there instead. A hint only:
// contents and results are the same with or without it.
#include <cstddef>

namespace sutura {

// Blocks smaller than this are left alone (a huge page needs 2 MiB of aligned room).
constexpr std::size_t kHugePageBlock = std::size_t(4) << 20;

// Asks for huge pages on the whole pages of [p, p + bytes) (madvise MADV_HUGEPAGE), before
// they are first written; does nothing for blocks below kHugePageBlock or without madvise.
void adviseHugePages(void* p, std::size_t bytes);

}  // namespace sutura
