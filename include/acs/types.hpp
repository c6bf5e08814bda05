// SPDX-License-Identifier: Apache-2.0
// Fixed-size linear-algebra types used by the flight core (no dynamic Eigen types).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace acs {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
// A diagonal 3×3 matrix (an inertia tensor in principal axes): products without the zeros.
using Diag3 = Eigen::DiagonalMatrix<double, 3>;
// Scalar-first Hamilton quaternion: Quat(w, x, y, z). Eigen's product is the Hamilton product.
using Quat = Eigen::Quaternion<double>;

}  // namespace acs
