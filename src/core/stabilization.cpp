// SPDX-License-Identifier: Apache-2.0
#include "acs/stabilization.hpp"

namespace acs {

Vec3 stabilization_mu(const Vec3& q_B, const Vec3& q_B_dot, const Vec3& e_B,
                      const PdGains& gains) noexcept {
  const Vec3 e = q_B - e_B;                                            // (35)
  return -gains.k1.cwiseProduct(e) - gains.k2.cwiseProduct(q_B_dot);   // (34)
}

Vec3 tracking_mu(const Vec3& q_B, const Vec3& q_B_dot, const Vec3& qhat_B,
                 const Vec3& qhat_B_dot, const Vec3& uhat_B, const PdGains& gains) noexcept {
  const Vec3 e = q_B - qhat_B;               // (76)
  const Vec3 e_dot = q_B_dot - qhat_B_dot;
  return -gains.k1.cwiseProduct(e) - gains.k2.cwiseProduct(e_dot) + uhat_B;  // (83)
}

}  // namespace acs
