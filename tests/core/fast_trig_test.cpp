// The polynomial sine and cosine of the segment rebuild against the C library (fast_trig.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "rotafold/fast_trig.h"

namespace rotafold {
namespace {

// Distance in units in the last place of `expected`.
double ulpsFrom(double value, double expected) {
    const double magnitude = std::abs(expected);
    const double ulp =
        std::nextafter(magnitude, std::numeric_limits<double>::infinity()) - magnitude;
    return std::abs(value - expected) / ulp;
}

TEST(FastTrig, AgreesWithTheLibraryToTwoUlpOverHalfATurn) {
    constexpr double kHalfPi = 0.5 * std::numbers::pi;
    constexpr int kPoints = 2'000'000;
    double worstSine = 0.0, worstCosine = 0.0;
    auto check = [&](double x) {
        double sine = 0.0, cosine = 0.0;
        sinCosHalfTurn(x, sine, cosine);
        worstSine = std::max(worstSine, x == 0.0 ? std::abs(sine) : ulpsFrom(sine, std::sin(x)));
        worstCosine = std::max(worstCosine, ulpsFrom(cosine, std::cos(x)));
        EXPECT_EQ(cosHalfTurn(x), cosine);
    };
    for (int k = 0; k <= kPoints; ++k) {
        check(-kHalfPi + 2.0 * kHalfPi * k / kPoints);
    }
    // Where the two branches meet, and next to ±π/2 where cos x is tiny and needs its digits.
    for (double x :
         {0.25 * std::numbers::pi, std::nextafter(0.25 * std::numbers::pi, 1.0), kHalfPi,
          std::nextafter(kHalfPi, 0.0), kHalfPi - 1e-9, kHalfPi - 1e-13, 1e-300, 1e-8, 0.1}) {
        check(x);
        check(-x);
    }
    EXPECT_LE(worstSine, 2.0);
    EXPECT_LE(worstCosine, 2.0);
}

TEST(FastTrig, KeepsSignsAndSymmetry) {
    for (double x : {0.3, 0.9, 1.5}) {
        double sine = 0.0, cosine = 0.0, sineNegative = 0.0, cosineNegative = 0.0;
        sinCosHalfTurn(x, sine, cosine);
        sinCosHalfTurn(-x, sineNegative, cosineNegative);
        EXPECT_GT(sine, 0.0);
        EXPECT_EQ(sineNegative, -sine);
        EXPECT_EQ(cosineNegative, cosine);
    }
    double sine = 1.0, cosine = 0.0;
    sinCosHalfTurn(0.0, sine, cosine);
    EXPECT_EQ(sine, 0.0);
    EXPECT_EQ(cosine, 1.0);
}

}  // namespace
}  // namespace rotafold
