#include "rotafold/frenet.h"

#include <cmath>

namespace rotafold {

void expSe3(const Eigen::Vector3d& w, const Eigen::Vector3d& v, Eigen::Matrix3d& rotation,
            Eigen::Vector3d& translation) {
    const double theta2 = w.squaredNorm();
    double a = 0.0, b = 0.0, c = 0.0;
    detail::se3Coefficients(theta2, a, b, c);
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
