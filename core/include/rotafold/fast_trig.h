#pragma once
// Sine and cosine of a half fold angle, |x| <= π/2, without a library call.
//
// The segment rebuild evaluates cos α at every Gauss point of the crease integration and sin α,
// cos α at every crease sample (math.md §3.2, §3.3): these library calls (with tan and atan2) were
// a quarter of a rebuild's time, and the polynomials take half as long. α = ρ/2 with |ρ| < π, so no
// general range reduction is needed: one reflection about π/4 and two short Taylor polynomials give
// the correctly rounded result to within 2 ulp (tests/core/fast_trig_test.cpp checks it against
// std::sin/std::cos).

#include <cstddef>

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

// Horner's scheme in y², highest term first.
template <std::size_t Count>
double evenPolynomial(const double (&terms)[Count], double y2) {
    double sum = terms[Count - 1];
    for (std::size_t k = Count - 1; k-- > 0;) {
        sum = sum * y2 + terms[k];
    }
    return sum;
}

inline double sinQuarter(double y) {
    return y * evenPolynomial(kSineTerms, y * y);
}
inline double cosQuarter(double y) {
    return evenPolynomial(kCosineTerms, y * y);
}
}  // namespace detail

// sin x and cos x for |x| <= π/2 (a little beyond is still accurate; the caller guarantees the
// range). For |x| > π/4 they come from the reflection y = π/2 − |x|, with π/2 split in two
// doubles (Cody–Waite) so that y keeps its digits near ±π/2, where cos x is small and κ = κ2D/cos α
// needs it to full relative accuracy.
inline void sinCosHalfTurn(double x, double& sine, double& cosine) {
    constexpr double kQuarterPi = 0.78539816339744830962;
    constexpr double kHalfPiHigh = 1.5707963267948966;       // nearest double to π/2
    constexpr double kHalfPiLow = 6.123233995736766036e-17;  // π/2 − kHalfPiHigh
    const double magnitude = x < 0.0 ? -x : x;
    if (magnitude <= kQuarterPi) {
        sine = detail::sinQuarter(x);
        cosine = detail::cosQuarter(x);
        return;
    }
    const double y = (kHalfPiHigh - magnitude) + kHalfPiLow;
    const double s = detail::cosQuarter(y);
    sine = x < 0.0 ? -s : s;
    cosine = detail::sinQuarter(y);
}

inline double cosHalfTurn(double x) {
    double sine = 0.0, cosine = 0.0;
    sinCosHalfTurn(x, sine, cosine);
    return cosine;
}

}  // namespace rotafold
