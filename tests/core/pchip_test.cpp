// MATH.md §7 test 1: PCHIP against SciPy's PchipInterpolator.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rotafold
