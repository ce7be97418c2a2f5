#pragma once
// Sine and cosine of a half fold angle, |x| <= π/2, without a library call.
//
// The segment rebuild evaluates cos α at every Gauss point of the crease integration and sin α,
// cos α at every crease sample (MATH.md §3.2, §3.3): these library calls (with tan and atan2) were
// a quarter of a rebuild's time, and the polynomials take half as long. α = ρ/2 with |ρ| < π, so no
// general range reduction is needed: one reflection about π/4 and two short Taylor polynomials give
// the correctly rounded result to within 2 ulp (tests/core/fast_trig_test.cpp checks it against
// std::sin/std::cos).

#include <cstddef>

#include "rotafold/always_inline.h"

namespace rotafold {

namespace detail {
// Taylor polynomials on |y| <= π/4. The first omitted terms, y¹⁷/17! and y¹⁸/18!, are below
// 5e-17 and 2e-18 there: under half an ulp of the results (sin y ≈ y, cos y >= 0.7).
// Coefficients of y^(2k+1) and y^(2k): ±1/(2k+1)! and ±1/(2k)!.
inline constexpr double kSineTerms[] = {1.0,
                                        -1.0 / 6.0,
                                        1.0 / 120.0,
                                        -1.0 / 5040.0,
                                        1.0 / 362880.0,
                                        -1.0 / 39916800.0,
                                        1.0 / 6227020800.0,
                                        -1.0 / 1307674368000.0};
inline constexpr double kCosineTerms[] = {1.0,
                                          -1.0 / 2.0,
                                          1.0 / 24.0,
                                          -1.0 / 720.0,
                                          1.0 / 40320.0,
                                          -1.0 / 3628800.0,
                                          1.0 / 479001600.0,
                                          -1.0 / 87178291200.0,
                                          1.0 / 20922789888000.0};

// c0 + c1 z + … in z = y², eight or nine coefficients. The three leading terms by Horner's rule
// (the last additions decide the rounding: within 2 ulp), the small tail by Estrin's scheme: five
// multiplications deep instead of eight. The rebuild evaluates these at every Gauss node, one
// after another, and the shorter dependency chain lets the processor overlap them (Horner's
// chain was a fifth of a rebuild's time; Estrin's scheme throughout costs a third ulp).
// `Value` is double or a vector of doubles (simd_double2.h): the same operations lane by lane,
// so a vectorised pass gives every lane the scalar result bit for bit.
template <class Value, std::size_t Count>
ROTAFOLD_ALWAYS_INLINE Value evenPolynomial(const double (&c)[Count], Value z) {
    static_assert(Count == 8 || Count == 9);
    const Value z2 = z * z;
    const Value z4 = z2 * z2;
    Value tail = (c[3] + c[4] * z) + z2 * (c[5] + c[6] * z);
    if constexpr (Count == 8) {
        tail += z4 * c[7];
    } else {
        tail += z4 * (c[7] + c[8] * z);
    }
    return c[0] + z * (c[1] + z * (c[2] + z * tail));
}

inline constexpr double kQuarterPi = 0.78539816339744830962;
inline constexpr double kHalfPiHigh = 1.5707963267948966;       // nearest double to π/2
inline constexpr double kHalfPiLow = 6.123233995736766036e-17;  // π/2 − kHalfPiHigh

template <class Value>
ROTAFOLD_ALWAYS_INLINE Value sinQuarter(Value y) {
    return y * evenPolynomial(kSineTerms, y * y);
}
template <class Value>
ROTAFOLD_ALWAYS_INLINE Value cosQuarter(Value y) {
    return evenPolynomial(kCosineTerms, y * y);
}
}  // namespace detail

// sin x and cos x for |x| <= π/2 (a little beyond is still accurate; the caller guarantees the
// range). For |x| > π/4 they come from the reflection y = π/2 − |x|, with π/2 split in two
// doubles (Cody–Waite) so that y keeps its digits near ±π/2, where cos x is small and κ = κ2D/cos α
// needs it to full relative accuracy.
ROTAFOLD_ALWAYS_INLINE void sinCosHalfTurn(double x, double& sine, double& cosine) {
    const double magnitude = x < 0.0 ? -x : x;
    if (magnitude <= detail::kQuarterPi) {
        sine = detail::sinQuarter(x);
        cosine = detail::cosQuarter(x);
        return;
    }
    const double y = (detail::kHalfPiHigh - magnitude) + detail::kHalfPiLow;
    const double s = detail::cosQuarter(y);
    sine = x < 0.0 ? -s : s;
    cosine = detail::sinQuarter(y);
}

// cos x alone, the same value as sinCosHalfTurn's: one polynomial, small enough to be inlined
// into the rebuild's loop over the Gauss nodes.
ROTAFOLD_ALWAYS_INLINE double cosHalfTurn(double x) {
    const double magnitude = x < 0.0 ? -x : x;
    if (magnitude <= detail::kQuarterPi) {
        return detail::cosQuarter(x);
    }
    return detail::sinQuarter((detail::kHalfPiHigh - magnitude) + detail::kHalfPiLow);
}

}  // namespace rotafold
