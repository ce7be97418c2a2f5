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
    // R = I + a[w]× + b[w]×², V v = v + b (w × v) + c (w × (w × v)), with [w]×² = w wᵀ − θ² I
    // written out (Eigen's cross() needs the Geometry module; this also avoids 3×3 products).
    const double x = w.x(), y = w.y(), z = w.z();
    const double bx = b * x, by = b * y, bz = b * z;
    const double diagonal = 1.0 - b * theta2;
    rotation << diagonal + bx * x, bx * y - a * z, bx * z + a * y,  //
        by * x + a * z, diagonal + by * y, by * z - a * x,          //
        bz * x - a * y, bz * y + a * x, diagonal + bz * z;
    const Eigen::Vector3d wv(y * v.z() - z * v.y(), z * v.x() - x * v.z(), x * v.y() - y * v.x());
    const double wDotV = x * v.x() + y * v.y() + z * v.z();
    translation = v + b * wv + c * (wDotV * w - theta2 * v);
}

}  // namespace rotafold
