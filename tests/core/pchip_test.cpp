// MATH.md §7 test 1: PCHIP against SciPy's PchipInterpolator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/pchip.h"

namespace rotafold {
namespace {

using test::kDeg;

TEST(Pchip, MatchesScipySlopesAndValuesOnCaseC) {
    const auto& ref = test::referenceValues()["pchip"];
    const double length = ref["L"];
    const Pchip pchip({84 * kDeg, 87 * kDeg, 90 * kDeg, 92 * kDeg, 94 * kDeg}, length);
    const auto& slopes = ref["slopes"];
    ASSERT_EQ(pchip.slopes().size(), slopes.size());
    for (std::size_t k = 0; k < slopes.size(); ++k) {
        EXPECT_NEAR(pchip.slopes()[k], slopes[k].get<double>(), 1e-14) << "slope " << k;
    }
    const auto& s = ref["s"];
    for (std::size_t k = 0; k < s.size(); ++k) {
        EXPECT_NEAR(pchip.value(s[k]), ref["value_rad"][k].get<double>(), 1e-14) << "s=" << s[k];
        EXPECT_NEAR(pchip.derivative(s[k]), ref["deriv_rad_per_mm"][k].get<double>(), 1e-14);
    }
    EXPECT_NEAR(pchip.value(10.0), 1.4780418174853844, 1e-14);
    EXPECT_NEAR(pchip.value(87.5), 1.5707772390241488, 1e-14);
}

TEST(Pchip, OneValueIsConstantAndTwoAreLinear) {
    const Pchip constant({0.25}, 10.0);
    EXPECT_DOUBLE_EQ(constant.value(3.0), 0.25);
    EXPECT_DOUBLE_EQ(constant.derivative(3.0), 0.0);
    const Pchip line({1.0, 3.0}, 4.0);
    EXPECT_NEAR(line.value(1.0), 1.5, 1e-15);
    EXPECT_NEAR(line.derivative(2.5), 0.5, 1e-15);
}

TEST(Pchip, NeverOvershootsMonotoneData) {
    const Pchip pchip({0.0, 0.0, 1.0, 1.0, 5.0}, 4.0);
    for (int k = 0; k <= 400; ++k) {
        const double s = 4.0 * k / 400;
        const double v = pchip.value(s);
        EXPECT_GE(v, -1e-15);
        EXPECT_LE(v, 5.0 + 1e-15);
        if (s <= 1.0) {
            EXPECT_NEAR(v, 0.0, 1e-15);  // flat between equal values
        }
    }
}

TEST(Pchip, RejectsEmptyAndNonFiniteInput) {
    EXPECT_THROW(Pchip({}, 1.0), InvalidInputError);
    EXPECT_THROW(Pchip({1.0, std::nan("")}, 1.0), InvalidInputError);
    EXPECT_THROW(Pchip({1.0}, 0.0), InvalidInputError);
}

// valuesAt() (two positions per vector operation, the rebuild's) against value(), bit for bit:
// sorted positions as the Gauss nodes are (long runs in one interval), shuffled ones (every pair
// straddling intervals), positions outside [0, length] (clamped), odd counts, and the pair
// version on a shared grid and on two different grids.
TEST(Pchip, BatchValuesAreTheSingleValuesBitForBit) {
    auto sameBits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    std::mt19937_64 random(3);
    std::uniform_real_distribution<double> value(-2.0, 2.0);
    auto curve = [&](int count, double length) {
        std::vector<double> values(count);
        for (double& v : values) {
            v = value(random);
        }
        return Pchip(values, length);
    };
    const double length = 173.25;
    const Pchip first = curve(9, length), second = curve(9, length), other = curve(4, length);
    const Pchip constant = curve(1, length);
    for (std::size_t count : {0u, 1u, 2u, 5u, 1281u}) {
        std::vector<double> positions(count);
        std::uniform_real_distribution<double> position(-5.0, length + 5.0);
        for (double& s : positions) {
            s = position(random);
        }
        std::sort(positions.begin(), positions.end());
        for (bool shuffled : {false, true}) {
            if (shuffled) {
                std::shuffle(positions.begin(), positions.end(), random);
            }
            for (const Pchip* a : {&first, &other, &constant}) {
                std::vector<double> single(count), paired(count), partner(count);
                a->valuesAt(positions.data(), count, single.data());
                const Pchip& b = a == &first ? second : first;
                Pchip::valuesAt(*a, b, positions.data(), count, paired.data(), partner.data());
                for (std::size_t i = 0; i < count; ++i) {
                    ASSERT_TRUE(sameBits(single[i], a->value(positions[i])))
                        << "s = " << positions[i] << " of " << count;
                    ASSERT_TRUE(sameBits(paired[i], a->value(positions[i])));
                    ASSERT_TRUE(sameBits(partner[i], b.value(positions[i])));
                }
            }
        }
    }
}

}  // namespace
}  // namespace rotafold
