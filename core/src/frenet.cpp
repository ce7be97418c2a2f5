#include "rotafold/frenet.h"

#include <cmath>

namespace rotafold {

void expSe3(const Eigen::Vector3d& w, const Eigen::Vector3d& v, Eigen::Matrix3d& rotation,
            Eigen::Vector3d& translation) {
    const double theta2 = w.squaredNorm();
    const double theta = std::sqrt(theta2);
    double a = 0.0, b = 0.0, c = 0.0;
    if (theta < 0.05) {
        // Taylor series to θ⁶: near 0 the closed forms lose digits to cancellation, and for the
        // small steps of the crease integration this avoids sin and cos. The first omitted term
        // is below 1.3e-16 relative at θ = 0.05.
        const double theta4 = theta2 * theta2;
        const double theta6 = theta4 * theta2;
        a = 1.0 - theta2 / 6.0 + theta4 / 120.0 - theta6 / 5040.0;
        b = 0.5 - theta2 / 24.0 + theta4 / 720.0 - theta6 / 40320.0;
        c = 1.0 / 6.0 - theta2 / 120.0 + theta4 / 5040.0 - theta6 / 362880.0;
    } else {
        const double sinTheta = std::sin(theta);
        const double cosTheta = std::cos(theta);
        a = sinTheta / theta;
        b = (1.0 - cosTheta) / theta2;
        c = (theta - sinTheta) / (theta2 * theta);
    }
    Eigen::Matrix3d wHat;
    wHat << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
    const Eigen::Matrix3d wHat2 = wHat * wHat;
    rotation = Eigen::Matrix3d::Identity() + a * wHat + b * wHat2;
    translation = v + b * (wHat * v) + c * (wHat2 * v);
}

}  // namespace rotafold
