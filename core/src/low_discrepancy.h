#pragma once
// Roberts' R_d low-discrepancy sequence (M. Roberts, "The unreasonable effectiveness of
// quasirandom sequences", 2018): u_k,i = frac(1/2 + (k + 1)·α_i), α_i = g^−(i+1) with g the
// root of x^(d+1) = x + 1. Any prefix covers the unit cube evenly, so a search's first samples
// already spread over every dimension; portable (no random engine).

#include <cmath>
#include <vector>

namespace rotafold::detail {

class RobertsSequence {
public:
    explicit RobertsSequence(int dimensions) : m_alpha(static_cast<std::size_t>(dimensions)) {
        double g = 1.5;
        for (int i = 0; i < 80; ++i) {
            g = std::pow(1.0 + g, 1.0 / (dimensions + 1));
        }
        double power = 1.0;
        for (double& alpha : m_alpha) {
            power /= g;
            alpha = power;
        }
    }
    // Element k's coordinate i, in [0, 1).
    double at(int k, int i) const {
        const double x = 0.5 + (k + 1) * m_alpha[static_cast<std::size_t>(i)];
        return x - std::floor(x);
    }

private:
    std::vector<double> m_alpha;
};

}  // namespace rotafold::detail
