#pragma once
// For the few small functions of the inner loops (segment rebuild, gap evaluation) that GCC at
// -O2 judges too big to inline and then pays a call for, thousands to millions of times.

#if defined(__GNUC__)
#define ROTAFOLD_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define ROTAFOLD_ALWAYS_INLINE inline
#endif
