#include "rotafold/pchip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "rotafold/error.h"
#include "simd_double2.h"

namespace rotafold {

namespace {
int signOf(double x) {
    return (x > 0.0) - (x < 0.0);
}

// SciPy's end-slope rule: the three-point estimate, set to 0 if its sign differs from the
// first secant, limited to 3 secants where the secants change sign (MATH.md §1.2).
double endSlope(double h0, double h1, double m0, double m1) {
    double d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if (signOf(d) != signOf(m0)) {
        return 0.0;
    }
    if (signOf(m0) != signOf(m1) && std::abs(d) > 3.0 * std::abs(m0)) {
        return 3.0 * m0;
    }
    return d;
}

// PCHIP slopes from the interval lengths and the values.
std::vector<double> slopesFromSteps(const std::vector<double>& steps, const std::vector<double>& y);
}  // namespace

Pchip::Pchip(std::vector<double> values, double length) : m_values(std::move(values)) {
    if (m_values.empty()) {
        throw InvalidInputError("an interpolated quantity needs at least one control value");
    }
    if (!(std::isfinite(length) && length > 0.0)) {
        throw InvalidInputError("the interpolation length must be a finite number > 0 (got " +
                                std::to_string(length) + ")");
    }
    for (double v : m_values) {
        if (!std::isfinite(v)) {
            throw InvalidInputError("control values must be finite numbers (found NaN or Inf)");
        }
    }
    m_length = length;
    const auto count = static_cast<int>(m_values.size());
    m_slopes.assign(m_values.size(), 0.0);
    if (count == 1) {
        m_step = length;
        m_inverseStep = 1.0 / length;
        buildCubics();
        return;
    }
    m_step = length / (count - 1);
    m_inverseStep = (count - 1) / length;
    // The exact step, not differences of positions: evenly spaced slopes stay bit-identical.
    m_slopes = slopesFromSteps(std::vector<double>(count - 1, m_step), m_values);
    buildCubics();
}

// value() of `Count` interpolants that share their grid (length and number of control values) at
// `count` positions, two per vector operation, the interval located once for all of them: the same
// results bit for bit. Sorted positions (the Gauss nodes) stay in one interval for many pairs, so
// its coefficients are loaded when it changes rather than for every pair.
template <std::size_t Count>
void Pchip::valuesOnSharedGrid(const std::array<const Pchip*, Count>& curves, const double* s,
                               std::size_t count, const std::array<double*, Count>& out) {
    using simd::Double2;
    const Pchip& grid = *curves[0];
    const auto last = static_cast<int>(grid.m_cubics.size()) - 1;
    const double length = grid.m_length, inverseStep = grid.m_inverseStep;
    int loaded = -1;  // the interval whose coefficients are in `cubic`
    std::array<std::array<Double2, 4>, Count> cubic{};
    std::size_t i = 0;
    for (; i + 2 <= count; i += 2) {
        // locate() in both lanes.
        const Double2 position = simd::load2(s + i);
        const Double2 clamped =
            simd::select(position < 0.0, simd::broadcast(0.0),
                         simd::select(position > length, simd::broadcast(length), position));
        const Double2 x = clamped * inverseStep;
        const int k0 = static_cast<int>(x[0]) < last ? static_cast<int>(x[0]) : last;
        const int k1 = static_cast<int>(x[1]) < last ? static_cast<int>(x[1]) : last;
        const Double2 t = x - Double2{static_cast<double>(k0), static_cast<double>(k1)};
        if (k0 == k1) {
            if (k0 != loaded) {
                for (std::size_t c = 0; c < Count; ++c) {
                    const std::array<double, 4>& a = curves[c]->m_cubics[k0];
                    for (int e = 0; e < 4; ++e) {
                        cubic[c][e] = simd::broadcast(a[e]);
                    }
                }
                loaded = k0;
            }
            for (std::size_t c = 0; c < Count; ++c) {
                const std::array<Double2, 4>& q = cubic[c];
                simd::store2(out[c] + i, q[0] + t * (q[1] + t * (q[2] + t * q[3])));
            }
        } else {
            for (std::size_t c = 0; c < Count; ++c) {
                const std::array<double, 4>& a = curves[c]->m_cubics[k0];
                const std::array<double, 4>& b = curves[c]->m_cubics[k1];
                const Double2 c0{a[0], b[0]}, c1{a[1], b[1]}, c2{a[2], b[2]}, c3{a[3], b[3]};
                simd::store2(out[c] + i, c0 + t * (c1 + t * (c2 + t * c3)));
            }
        }
    }
    for (; i < count; ++i) {
        for (std::size_t c = 0; c < Count; ++c) {
            out[c][i] = curves[c]->value(s[i]);
        }
    }
}

void Pchip::valuesAt(const double* s, std::size_t count, double* out) const {
    valuesOnSharedGrid<1>({this}, s, count, {out});
}

void Pchip::valuesAt(const Pchip& first, const Pchip& second, const double* s, std::size_t count,
                     double* outFirst, double* outSecond) {
    if (first.m_cubics.size() == second.m_cubics.size() && first.m_length == second.m_length &&
        first.m_inverseStep == second.m_inverseStep) {
        valuesOnSharedGrid<2>({&first, &second}, s, count, {outFirst, outSecond});
    } else {
        first.valuesAt(s, count, outFirst);
        second.valuesAt(s, count, outSecond);
    }
}

std::vector<double> pchipSlopes(const std::vector<double>& x, const std::vector<double>& y) {
    ROTAFOLD_ASSERT(x.size() == y.size() && !x.empty(), "PCHIP needs as many positions as values");
    std::vector<double> steps(x.size() - 1);
    for (std::size_t k = 0; k + 1 < x.size(); ++k) {
        steps[k] = x[k + 1] - x[k];
        ROTAFOLD_ASSERT(steps[k] > 0.0, "PCHIP positions must increase strictly");
    }
    return slopesFromSteps(steps, y);
}

namespace {
std::vector<double> slopesFromSteps(const std::vector<double>& steps,
                                    const std::vector<double>& y) {
    const auto count = static_cast<int>(y.size());
    std::vector<double> slopes(y.size(), 0.0);
    if (count == 1) {
        return slopes;
    }
    std::vector<double> secants(count - 1);
    for (int k = 0; k + 1 < count; ++k) {
        secants[k] = (y[k + 1] - y[k]) / steps[k];
    }
    if (count == 2) {
        slopes[0] = slopes[1] = secants[0];
        return slopes;
    }
    for (int k = 1; k + 1 < count; ++k) {
        const double mPrev = secants[k - 1];
        const double mNext = secants[k];
        if (signOf(mPrev) != signOf(mNext) || mPrev == 0.0 || mNext == 0.0) {
            slopes[k] = 0.0;
        } else {
            // Weighted harmonic mean (Fritsch–Butland); with equal spacing w1 = w2 = 3h.
            const double w1 = 2.0 * steps[k] + steps[k - 1];
            const double w2 = steps[k] + 2.0 * steps[k - 1];
            slopes[k] = (w1 + w2) / (w1 / mPrev + w2 / mNext);
        }
    }
    slopes[0] = endSlope(steps[0], steps[1], secants[0], secants[1]);
    slopes[count - 1] =
        endSlope(steps[count - 2], steps[count - 3], secants[count - 2], secants[count - 3]);
    return slopes;
}
}  // namespace

double hermite(double y0, double y1, double d0, double d1, double h, double u) {
    const double u2 = u * u, u3 = u2 * u;
    return (2.0 * u3 - 3.0 * u2 + 1.0) * y0 + (u3 - 2.0 * u2 + u) * h * d0 +
           (-2.0 * u3 + 3.0 * u2) * y1 + (u3 - u2) * h * d1;
}

void Pchip::buildCubics() {
    // Per interval y(t) = c0 + t(c1 + t(c2 + t c3)), t ∈ [0, 1]: the Hermite form expanded once,
    // so that an evaluation is a Horner scheme (the crease integration evaluates millions).
    const auto count = static_cast<int>(m_values.size());
    m_cubics.assign(count > 1 ? count - 1 : 1, {m_values[0], 0.0, 0.0, 0.0});
    for (int k = 0; k + 1 < count; ++k) {
        const double y0 = m_values[k], y1 = m_values[k + 1];
        const double d0 = m_slopes[k] * m_step, d1 = m_slopes[k + 1] * m_step;
        m_cubics[k] = {y0, d0, 3.0 * (y1 - y0) - 2.0 * d0 - d1, 2.0 * (y0 - y1) + d0 + d1};
    }
}

double Pchip::derivative(double s) const {
    double v = 0.0, d = 0.0;
    evaluate(s, v, d);
    return d;
}

}  // namespace rotafold
