#include "rotafold/pchip.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rotafold/error.h"

namespace rotafold {

namespace {
int signOf(double x) {
    return (x > 0.0) - (x < 0.0);
}

// SciPy's end-slope rule: the three-point estimate, set to 0 if its sign differs from the
// first secant, limited to 3 secants where the secants change sign (math.md §1.2).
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
        return;
    }
    m_step = length / (count - 1);
    m_inverseStep = (count - 1) / length;
    const double h = m_step;
    std::vector<double> secants(count - 1);
    for (int k = 0; k + 1 < count; ++k) {
        secants[k] = (m_values[k + 1] - m_values[k]) / h;
    }
    if (count == 2) {
        m_slopes[0] = m_slopes[1] = secants[0];
        return;
    }
    for (int k = 1; k + 1 < count; ++k) {
        const double mPrev = secants[k - 1];
        const double mNext = secants[k];
        if (signOf(mPrev) != signOf(mNext) || mPrev == 0.0 || mNext == 0.0) {
            m_slopes[k] = 0.0;
        } else {
            // Weighted harmonic mean (Fritsch–Butland); with equal spacing w1 = w2 = 3h.
            const double w1 = 3.0 * h;
            const double w2 = 3.0 * h;
            m_slopes[k] = (w1 + w2) / (w1 / mPrev + w2 / mNext);
        }
    }
    m_slopes[0] = endSlope(h, h, secants[0], secants[1]);
    m_slopes[count - 1] = endSlope(h, h, secants[count - 2], secants[count - 3]);
}

void Pchip::evaluate(double s, double& value, double& derivative) const {
    const auto count = static_cast<int>(m_values.size());
    if (count == 1) {
        value = m_values[0];
        derivative = 0.0;
        return;
    }
    s = std::clamp(s, 0.0, m_length);
    const int k = std::min(static_cast<int>(s * m_inverseStep), count - 2);
    const double h = m_step;
    const double t = s * m_inverseStep - k;
    const double y0 = m_values[k], y1 = m_values[k + 1];
    const double d0 = m_slopes[k] * h, d1 = m_slopes[k + 1] * h;
    const double t2 = t * t, t3 = t2 * t;
    value = (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * y1 +
            (t3 - t2) * d1;
    derivative = ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * d0 + (-6 * t2 + 6 * t) * y1 +
                  (3 * t2 - 2 * t) * d1) /
                 h;
}

double Pchip::value(double s) const {
    double v = 0.0, d = 0.0;
    evaluate(s, v, d);
    return v;
}

double Pchip::derivative(double s) const {
    double v = 0.0, d = 0.0;
    evaluate(s, v, d);
    return d;
}

}  // namespace rotafold
