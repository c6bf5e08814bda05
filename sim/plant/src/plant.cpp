// SPDX-License-Identifier: Apache-2.0
// Reference plant (truth model): see acs_sim/plant.hpp for the conventions.
#include "acs_sim/plant.hpp"

#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <stdexcept>

namespace acs::sim {
namespace {

namespace odeint = boost::numeric::odeint;

// ODE state: [λ0 λ1 λ2 λ3 | ωx ωy ωz | rx ry rz | vx vy vz] (quaternion scalar first).
using OdeState = std::array<double, 13>;
constexpr std::size_t kQ = 0;
constexpr std::size_t kW = 4;
constexpr std::size_t kR = 7;
constexpr std::size_t kV = 10;

bool finite(const Vec3& v) { return v.allFinite(); }
bool finite(double x) { return std::isfinite(x); }

// Gravitational acceleration in I: two-body, plus the J2 zonal term with the pole along z.
Vec3 gravity_I(const Vec3& r, double mu, bool j2, double j2_coefficient, double radius) {
  const double r2 = r.squaredNorm();
  const double rn = std::sqrt(r2);
  Vec3 a = (-mu / (r2 * rn)) * r;
  if (j2) {
    const double z2_r2 = r.z() * r.z() / r2;
    const double f = -1.5 * j2_coefficient * mu * radius * radius / (r2 * r2 * rn);
    a.x() += f * r.x() * (1.0 - 5.0 * z2_r2);
    a.y() += f * r.y() * (1.0 - 5.0 * z2_r2);
    a.z() += f * r.z() * (3.0 - 5.0 * z2_r2);
  }
  return a;
}

// Right-hand side of the 13-state ODE. Autonomous (J2 is written in I with the pole along z,
// so the Earth's rotation angle does not enter the dynamics).
struct PlantRhs {
  Mat3 J;
  Mat3 J_inv;
  Vec3 torque_B;
  double mu;
  bool j2;
  double j2_coefficient;
  double radius;

  void operator()(const OdeState& x, OdeState& dxdt, double /*t*/) const {
    // Kinematics Λ̇ = ½ Λ ∘ (0, ω): scalar −½ λ·ω, vector ½ (λ0 ω + λ × ω).
    const double q0 = x[kQ + 0];
    const Vec3 qv(x[kQ + 1], x[kQ + 2], x[kQ + 3]);
    const Vec3 w(x[kW + 0], x[kW + 1], x[kW + 2]);
    const Vec3 qv_dot = 0.5 * (q0 * w + qv.cross(w));
    dxdt[kQ + 0] = -0.5 * qv.dot(w);
    dxdt[kQ + 1] = qv_dot.x();
    dxdt[kQ + 2] = qv_dot.y();
    dxdt[kQ + 3] = qv_dot.z();

    // Euler: J ω̇ = −ω × (J ω) + M.
    const Vec3 w_dot = J_inv * (torque_B - w.cross(J * w));
    dxdt[kW + 0] = w_dot.x();
    dxdt[kW + 1] = w_dot.y();
    dxdt[kW + 2] = w_dot.z();

    // Orbit in I.
    const Vec3 r(x[kR + 0], x[kR + 1], x[kR + 2]);
    const Vec3 a = gravity_I(r, mu, j2, j2_coefficient, radius);
    dxdt[kR + 0] = x[kV + 0];
    dxdt[kR + 1] = x[kV + 1];
    dxdt[kR + 2] = x[kV + 2];
    dxdt[kV + 0] = a.x();
    dxdt[kV + 1] = a.y();
    dxdt[kV + 2] = a.z();
  }
};

// C_GI = Rz(−θ) (active Rz): the component map v_G = Λ̃_IG ∘ v_I ∘ Λ_IG.
Vec3 rotate_I_to_G(const Vec3& v_I, double theta_rad) {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  return Vec3(c * v_I.x() + s * v_I.y(), -s * v_I.x() + c * v_I.y(), v_I.z());
}

}  // namespace

// ---------------------------------------------------------------------------------------------
double solve_kepler_equation(double mean_anomaly_rad, double e) {
  if (!(e >= 0.0 && e < 1.0)) {
    throw std::invalid_argument("solve_kepler_equation: eccentricity must be in [0, 1)");
  }
  if (!std::isfinite(mean_anomaly_rad)) {
    throw std::invalid_argument("solve_kepler_equation: mean anomaly is not finite");
  }
  // Reduce M to (−π, π]; E is then returned in the same revolution as the input M.
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double revolutions = std::round(mean_anomaly_rad / kTwoPi);
  const double m = mean_anomaly_rad - revolutions * kTwoPi;
  // Starting value: M + e sin M is good for small e; E0 = π·sign(M) is safe for high e.
  double E = (e < 0.8) ? m + e * std::sin(m) : (m >= 0.0 ? std::numbers::pi : -std::numbers::pi);
  constexpr int kMaxIterations = 50;
  for (int k = 0; k < kMaxIterations; ++k) {
    const double f = E - e * std::sin(E) - m;
    const double fp = 1.0 - e * std::cos(E);
    const double dE = f / fp;
    E -= dE;
    if (std::abs(dE) <= 1e-15 * std::max(1.0, std::abs(E))) {
      break;
    }
  }
  return E + revolutions * kTwoPi;
}

void kepler_to_cartesian(const KeplerElements& el, double mu, Vec3& r_I, Vec3& v_I) {
  if (!(el.a_m > 0.0) || !std::isfinite(el.a_m)) {
    throw std::invalid_argument("kepler_to_cartesian: a must be positive and finite");
  }
  if (!(mu > 0.0) || !std::isfinite(mu)) {
    throw std::invalid_argument("kepler_to_cartesian: mu must be positive and finite");
  }
  if (!std::isfinite(el.i_rad) || !std::isfinite(el.raan_rad) || !std::isfinite(el.argp_rad)) {
    throw std::invalid_argument("kepler_to_cartesian: angles must be finite");
  }
  const double E = solve_kepler_equation(el.mean_anomaly_rad, el.e);
  const double cE = std::cos(E);
  const double sE = std::sin(E);
  const double b_over_a = std::sqrt(1.0 - el.e * el.e);
  const double r = el.a_m * (1.0 - el.e * cE);

  // Perifocal frame: x to periapsis, z along the angular momentum.
  const Vec3 r_pf(el.a_m * (cE - el.e), el.a_m * b_over_a * sE, 0.0);
  const double k = std::sqrt(mu * el.a_m) / r;
  const Vec3 v_pf(-k * sE, k * b_over_a * cE, 0.0);

  // Perifocal → I: Rz(Ω) Rx(i) Rz(ω) (active rotations).
  const Mat3 R = (Eigen::AngleAxisd(el.raan_rad, Vec3::UnitZ()) *
                  Eigen::AngleAxisd(el.i_rad, Vec3::UnitX()) *
                  Eigen::AngleAxisd(el.argp_rad, Vec3::UnitZ()))
                     .toRotationMatrix();
  r_I = R * r_pf;
  v_I = R * v_pf;
}

void inertial_to_greenwich(const Vec3& r_I, const Vec3& v_I, double theta_rad,
                           double earth_rate, Vec3& r_G, Vec3& v_G) {
  const Vec3 omega_E(0.0, 0.0, earth_rate);
  const Vec3 v_rel_I = v_I - omega_E.cross(r_I);
  r_G = rotate_I_to_G(r_I, theta_rad);
  v_G = rotate_I_to_G(v_rel_I, theta_rad);
}

Quat greenwich_quaternion(double theta_rad) {
  return Quat(std::cos(0.5 * theta_rad), 0.0, 0.0, std::sin(0.5 * theta_rad));
}

// ---------------------------------------------------------------------------------------------
bool Plant::configure(const PlantConfig& config, const PlantState& initial, std::string* error) {
  configured_ = false;
  auto fail = [error](const char* why) {
    if (error != nullptr) {
      *error = why;
    }
    return false;
  };

  // Inertia: finite, symmetric, positive definite, triangle inequality.
  if (!config.J_B.allFinite()) return fail("J_B is not finite");
  const double j_scale = config.J_B.cwiseAbs().maxCoeff();
  if (!(j_scale > 0.0)) return fail("J_B is zero");
  if ((config.J_B - config.J_B.transpose()).cwiseAbs().maxCoeff() > 1e-9 * j_scale) {
    return fail("J_B is not symmetric");
  }
  const Mat3 J = 0.5 * (config.J_B + config.J_B.transpose());
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(J, Eigen::EigenvaluesOnly);
  const Vec3 principal = eig.eigenvalues();  // ascending
  if (!(principal.x() > 0.0)) return fail("J_B is not positive definite");
  if (principal.x() + principal.y() < principal.z() * (1.0 - 1e-9)) {
    return fail("J_B violates the triangle inequality of principal moments (not a rigid body)");
  }

  if (!(config.mu > 0.0) || !finite(config.mu)) return fail("mu must be positive and finite");
  if (config.j2 && (!(config.j2_coefficient >= 0.0) || !finite(config.j2_coefficient) ||
                    !(config.earth_radius_m > 0.0) || !finite(config.earth_radius_m))) {
    return fail("J2 coefficient / Earth radius invalid");
  }
  if (!finite(config.earth_rate_rad_s) || !finite(config.theta0_rad)) {
    return fail("Earth rate / theta0 not finite");
  }
  if (!(config.abs_tol > 0.0) || !(config.rel_tol >= 0.0) || !finite(config.abs_tol) ||
      !finite(config.rel_tol)) {
    return fail("tolerances must be abs_tol > 0, rel_tol >= 0");
  }
  if (!(config.max_step_s > 0.0) || !finite(config.max_step_s)) {
    return fail("max_step_s must be positive and finite");
  }
  if (config.max_steps_per_call < 1) {
    return fail("max_steps_per_call must be at least 1");
  }

  // Initial state.
  if (!finite(initial.t_s)) return fail("initial time not finite");
  if (!initial.lambda_IB.coeffs().allFinite()) return fail("initial quaternion not finite");
  const double qn = initial.lambda_IB.norm();
  if (std::abs(qn - 1.0) > 1e-6) return fail("initial quaternion is not unit (|norm-1| > 1e-6)");
  if (!finite(initial.omega_BI_B) || !finite(initial.r_I_m) || !finite(initial.v_I_m_s)) {
    return fail("initial rate / position / velocity not finite");
  }
  if (!(initial.r_I_m.norm() > 1.0)) return fail("initial position too close to the origin");

  config_ = config;
  config_.J_B = J;
  J_inv_ = J.inverse();
  state_ = initial;
  state_.lambda_IB.normalize();
  t0_s_ = initial.t_s;
  t_sum_ = initial.t_s;
  t_comp_ = 0.0;
  steps_taken_ = 0;
  configured_ = true;
  return true;
}

void Plant::propagate(double dt_s, const Vec3& torque_B_Nm) {
  if (!configured_) throw std::logic_error("Plant::propagate: plant not configured");
  if (!(dt_s >= 0.0) || !finite(dt_s)) {
    throw std::invalid_argument("Plant::propagate: dt must be finite and >= 0");
  }
  if (!finite(torque_B_Nm)) throw std::invalid_argument("Plant::propagate: torque not finite");
  if (dt_s == 0.0) return;

  OdeState x{};
  x[kQ + 0] = state_.lambda_IB.w();
  x[kQ + 1] = state_.lambda_IB.x();
  x[kQ + 2] = state_.lambda_IB.y();
  x[kQ + 3] = state_.lambda_IB.z();
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    x[kW + i] = state_.omega_BI_B[k];
    x[kR + i] = state_.r_I_m[k];
    x[kV + i] = state_.v_I_m_s[k];
  }

  const PlantRhs rhs{config_.J_B, J_inv_,         torque_B_Nm,          config_.mu,
                     config_.j2,  config_.j2_coefficient, config_.earth_radius_m};

  // A fresh controlled Dormand–Prince stepper per call: the FSAL derivative cached by a
  // controlled dopri5 would be stale after the torque changes or the quaternion is
  // renormalized, so it must not be carried over between calls. Local time runs over [0, dt]
  // (the RHS is autonomous), which keeps the end point exact.
  using Dopri5 = odeint::runge_kutta_dopri5<OdeState>;
  auto stepper = odeint::make_controlled(config_.abs_tol, config_.rel_tol, config_.max_step_s,
                                         Dopri5());
  const double first_step = std::min(dt_s, config_.max_step_s);
  // dt / max_step_s is a lower bound on the steps: refuse at once what cannot finish.
  const double cap = static_cast<double>(config_.max_steps_per_call);
  if (dt_s / config_.max_step_s > cap) {
    throw std::runtime_error("Plant::propagate: " + std::to_string(dt_s) + " s with max_step_s = " +
                             std::to_string(config_.max_step_s) + " s needs more than " +
                             std::to_string(config_.max_steps_per_call) + " integrator steps");
  }
  // The observer sees every accepted step (integrate_adaptive calls it once per step and at
  // the end): it stops an integration that would not end in reasonable time. It does not
  // change the steps taken, so the results are those of the unobserved call.
  std::uint64_t observed = 0;
  const std::uint64_t max_calls = config_.max_steps_per_call + 1;
  auto guard = [&observed, max_calls, dt_s, this](const OdeState&, double t) {
    if (++observed > max_calls) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "Plant::propagate: the integrator needed more than %llu steps for one "
                    "interval of %.6g s (reached %.6g s): stiff dynamics (a tiny inertia, a huge "
                    "torque or rate?) or a tiny integrator.max_step_s (%.6g s)",
                    static_cast<unsigned long long>(config_.max_steps_per_call), dt_s, t,
                    config_.max_step_s);
      throw std::runtime_error(msg);
    }
  };
  const std::size_t steps =
      odeint::integrate_adaptive(stepper, rhs, x, 0.0, dt_s, first_step, guard);

  if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) {
    throw std::runtime_error("Plant::propagate: integration produced a non-finite state");
  }

  // Renormalize the quaternion once per call.
  Quat q(x[kQ + 0], x[kQ + 1], x[kQ + 2], x[kQ + 3]);
  q.normalize();
  state_.lambda_IB = q;
  state_.omega_BI_B = Vec3(x[kW + 0], x[kW + 1], x[kW + 2]);
  state_.r_I_m = Vec3(x[kR + 0], x[kR + 1], x[kR + 2]);
  state_.v_I_m_s = Vec3(x[kV + 0], x[kV + 1], x[kV + 2]);

  // Neumaier summation of the time.
  const double s = t_sum_ + dt_s;
  if (std::abs(t_sum_) >= std::abs(dt_s)) {
    t_comp_ += (t_sum_ - s) + dt_s;
  } else {
    t_comp_ += (dt_s - s) + t_sum_;
  }
  t_sum_ = s;
  state_.t_s = t_sum_ + t_comp_;
  steps_taken_ += steps;
}

double Plant::theta_rad() const {
  return config_.theta0_rad + config_.earth_rate_rad_s * (state_.t_s - t0_s_);
}

Quat Plant::lambda_IG() const { return greenwich_quaternion(theta_rad()); }

Quat Plant::lambda_GB() const { return lambda_IG().conjugate() * state_.lambda_IB; }

Vec3 Plant::r_G() const { return rotate_I_to_G(state_.r_I_m, theta_rad()); }

Vec3 Plant::v_G() const {
  Vec3 r;
  Vec3 v;
  inertial_to_greenwich(state_.r_I_m, state_.v_I_m_s, theta_rad(), config_.earth_rate_rad_s, r, v);
  return v;
}

Vec3 Plant::a_I_truth() const {
  return gravity_I(state_.r_I_m, config_.mu, config_.j2, config_.j2_coefficient,
                   config_.earth_radius_m);
}

Vec3 Plant::a_G_truth() const {
  Vec3 r;
  Vec3 v;
  inertial_to_greenwich(state_.r_I_m, state_.v_I_m_s, theta_rad(), config_.earth_rate_rad_s, r, v);
  const Vec3 w(0.0, 0.0, config_.earth_rate_rad_s);
  return rotate_I_to_G(a_I_truth(), theta_rad()) - w.cross(w.cross(r)) - 2.0 * w.cross(v);
}

double Plant::rotational_energy() const {
  return 0.5 * state_.omega_BI_B.dot(config_.J_B * state_.omega_BI_B);
}

Vec3 Plant::angular_momentum_B() const { return config_.J_B * state_.omega_BI_B; }

Vec3 Plant::angular_momentum_I() const { return state_.lambda_IB * angular_momentum_B(); }

}  // namespace acs::sim
