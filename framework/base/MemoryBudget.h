#pragma once
// What a run may plan to allocate: half the smaller of the machine's physical memory and
// the process's address-space limit (ulimit -v). Sizes that come from input (a generated
// mesh's resolution, counts announced by a file) are turned into an estimate of bytes and
// checked here before anything is allocated, so that a size too large is an input error
// (exit 1) naming the field, never an exhausted memory.
#include <cstdint>
#include <string>

#include "framework/base/Error.h"

namespace sutura {

std::uint64_t memoryBudgetBytes();
// Throws InputError(`what` + the estimate and the budget, where, component, field) when
// `estimatedBytes` (a double: estimates may be astronomically large) exceeds the budget.
void checkMemoryEstimate(double estimatedBytes, const std::string& what, const SourceLocation& where = {},
                         const std::string& component = {}, const std::string& field = {});

// What solving a linear tetrahedral mesh costs, roughly and on the high side: per
// tetrahedron its element data and sparse-matrix entries, per node its vectors and the
// factorisation fill (about 1.5 KiB and 1 KiB). For estimates before a mesh is made.
double tetMeshRunBytes(double nodes, double tetrahedra);

}  // namespace sutura
