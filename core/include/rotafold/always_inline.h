#pragma once
// For the few small functions of the inner loops (segment rebuild, gap evaluation) that GCC at
// -O2 judges too big to inline and then pays a call for, thousands to millions of times.
// ROTAFOLD_ALWAYS_INLINE_LAMBDA goes after a lambda's parameter list: [&](int j) MACRO { … }.

#if defined(__GNUC__)
#define ROTAFOLD_ALWAYS_INLINE inline __attribute__((always_inline))
#define ROTAFOLD_ALWAYS_INLINE_LAMBDA __attribute__((always_inline))
#else
#define ROTAFOLD_ALWAYS_INLINE inline
#define ROTAFOLD_ALWAYS_INLINE_LAMBDA
#endif
