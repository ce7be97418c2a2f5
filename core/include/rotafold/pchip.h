#pragma once
// Monotone piecewise cubic Hermite interpolation (PCHIP, Fritsch–Butland slopes) of control
// values at evenly spaced positions over [0, length]; identical to SciPy's PchipInterpolator
// (MATH.md §1.2). One control value means a constant, two mean a straight line.

#include <array>
#include <cstddef>
#include <vector>

namespace rotafold {

class Pchip {
public:
    // The zero function.
    Pchip() = default;
    // Throws InvalidInputError for no values, a non-finite value or a length that is not > 0.
    Pchip(std::vector<double> values, double length);

    // Inline: the segment rebuild evaluates these at every Gauss node and crease sample, and a
    // call per evaluation was a tenth of its time.
    double value(double s) const {
        double t = 0.0;
        const std::array<double, 4>& c = m_cubics[locate(s, t)];
        return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
    }
    // value() at `count` positions into `out`, two positions per vector operation: the same
    // results bit for bit (the segment rebuild evaluates the fold at 1280 Gauss nodes).
    void valuesAt(const double* s, std::size_t count, double* out) const;
    // valuesAt() of two interpolants at the same positions; where they share their grid (the
    // fold angle and the torsion of a key frame usually do) the intervals are located once.
    static void valuesAt(const Pchip& first, const Pchip& second, const double* s,
                         std::size_t count, double* outFirst, double* outSecond);
    double derivative(double s) const;
    // Value and first derivative at s in one evaluation; s is clamped to [0, length].
    void evaluate(double s, double& value, double& derivative) const {
        double t = 0.0;
        const std::array<double, 4>& c = m_cubics[locate(s, t)];
        value = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
        derivative = (c[1] + t * (2.0 * c[2] + t * 3.0 * c[3])) * m_inverseStep;
    }

    const std::vector<double>& values() const { return m_values; }
    const std::vector<double>& slopes() const { return m_slopes; }
    double length() const { return m_length; }

private:
    template <std::size_t Count>
    static void valuesOnSharedGrid(const std::array<const Pchip*, Count>& curves, const double* s,
                                   std::size_t count, const std::array<double*, Count>& out);
    void buildCubics();
    // The interval containing s (clamped to [0, length]) and the local parameter t ∈ [0, 1].
    int locate(double s, double& t) const {
        const auto last = static_cast<int>(m_cubics.size()) - 1;
        const double clamped = s < 0.0 ? 0.0 : (s > m_length ? m_length : s);
        const double x = clamped * m_inverseStep;
        const int k = static_cast<int>(x) < last ? static_cast<int>(x) : last;
        t = x - k;
        return k;
    }

    std::vector<double> m_values{0.0};
    std::vector<double> m_slopes{0.0};
    double m_length = 1.0;
    double m_step = 1.0;
    double m_inverseStep = 1.0;
    std::vector<std::array<double, 4>> m_cubics{{0.0, 0.0, 0.0, 0.0}};
};

// PCHIP slopes (the same Fritsch–Butland rule) at strictly increasing positions that need not be
// evenly spaced: key frames in time (MATH.md §6). Monotone data give a monotone interpolant.
std::vector<double> pchipSlopes(const std::vector<double>& x, const std::vector<double>& y);
// The cubic Hermite interpolant through (0, y0) and (h, y1) with slopes d0, d1, at u·h, u ∈ [0, 1].
double hermite(double y0, double y1, double d0, double d1, double h, double u);

}  // namespace rotafold
