#include "rotafold/frenet.h"

#include <cmath>

namespace rotafold {

void expSe3(const Eigen::Vector3d& w, const Eigen::Vector3d& v, Eigen::Matrix3d& rotation,
            Eigen::Vector3d& translation) {
    const double theta2 = w.squaredNorm();
    double a = 0.0, b = 0.0, c = 0.0;
    detail::se3Coefficients(theta2, a, b, c);
    // V v = v + b (w × v) + c (w × (w × v)) written out (Eigen's cross() needs the Geometry
    // module).
    const double x = w.x(), y = w.y(), z = w.z();
    detail::se3Rotation(x, y, z, a, b, theta2, rotation);
    const Eigen::Vector3d wv(y * v.z() - z * v.y(), z * v.x() - x * v.z(), x * v.y() - y * v.x());
    const double wDotV = x * v.x() + y * v.y() + z * v.z();
    translation = v + b * wv + c * (wDotV * w - theta2 * v);
}

}  // namespace rotafold
