#pragma once
// Two doubles in one 128-bit register (SSE2, the x86-64 baseline) through the GCC/Clang vector
// extension, for the segment rebuild's passes whose iterations are independent: the fold at the
// Gauss nodes and the Magnus increments of the crease integration (MATH.md §3.2).
//
// Only the IEEE operations the scalar code performs (+ − × ÷, comparisons, selection), lane by
// lane and in the same order, so each lane is the scalar result bit for bit: no FMA or AVX
// instruction enters, results and goldens do not depend on the processor, and the scalar code
// stays the reference the tests compare with.

#include <cstring>

#include "rotafold/always_inline.h"

namespace rotafold::simd {

using Double2 = double __attribute__((vector_size(16)));
// What a comparison of two Double2 gives: all bits set in a lane where it holds.
using Mask2 = decltype(Double2{} < Double2{});

ROTAFOLD_ALWAYS_INLINE Double2 load2(const double* p) {
    Double2 v;
    std::memcpy(&v, p, sizeof v);  // unaligned
    return v;
}

ROTAFOLD_ALWAYS_INLINE void store2(double* p, Double2 v) {
    std::memcpy(p, &v, sizeof v);
}

ROTAFOLD_ALWAYS_INLINE Double2 broadcast(double x) {
    return Double2{x, x};
}

ROTAFOLD_ALWAYS_INLINE Double2 select(Mask2 condition, Double2 whenTrue, Double2 whenFalse) {
    return condition ? whenTrue : whenFalse;
}

// Whether the condition holds in both lanes.
ROTAFOLD_ALWAYS_INLINE bool all(Mask2 condition) {
    return condition[0] != 0 && condition[1] != 0;
}

// Whether the condition holds in neither lane.
ROTAFOLD_ALWAYS_INLINE bool none(Mask2 condition) {
    return condition[0] == 0 && condition[1] == 0;
}

}  // namespace rotafold::simd
