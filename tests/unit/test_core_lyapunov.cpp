// SPDX-License-Identifier: Apache-2.0
// The traditional Lyapunov pointing law (acs/lyapunov_pointing.hpp), the benchmark's peer of
// Theorem 1: its formulas against independent computations (finite differences of analytic
// and RK4-integrated motions), the Lyapunov property, the tuning (same ωn and ζ as Theorem 1,
// measured on the true Euler equations), robustness through the Controller, zero heap.
// Instructions per step are compared by callgrind in tests/bench (never timed here).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

#include "acs/controller.hpp"
#include "acs/lyapunov_pointing.hpp"
#include "acs/stabilization.hpp"
#include "acs/vector_model.hpp"
#ifndef ACS_NO_ALLOC_COUNT
#include "../support/alloc_counter.hpp"
#endif

namespace {

using acs::Mat3;
using acs::PdGains;
using acs::Quat;
using acs::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Independent helpers (Eigen only, not the core): C_BR maps R components to B.
Mat3 c_br(const Quat& lambda_RB) { return lambda_RB.conjugate().toRotationMatrix(); }

Quat qdot(const Quat& q, const Vec3& w) {  // ½ q ∘ (0, w)
  const Quat p = q * Quat(0.0, w.x(), w.y(), w.z());
  return Quat(0.5 * p.w(), 0.5 * p.x(), 0.5 * p.y(), 0.5 * p.z());
}
Quat axpy(const Quat& q, double h, const Quat& d) {
  return Quat(q.w() + h * d.w(), q.x() + h * d.x(), q.y() + h * d.y(), q.z() + h * d.z());
}

// Attitude under a time-varying rate ω(t), RK4 with n steps from 0 to t.
Quat propagate(Quat q, const std::function<Vec3(double)>& w, double t, int n) {
  const double h = t / n;
  for (int i = 0; i < n; ++i) {
    const double ti = i * h;
    const Quat k1 = qdot(q, w(ti));
    const Quat k2 = qdot(axpy(q, 0.5 * h, k1), w(ti + 0.5 * h));
    const Quat k3 = qdot(axpy(q, 0.5 * h, k2), w(ti + 0.5 * h));
    const Quat k4 = qdot(axpy(q, h, k3), w(ti + h));
    q = Quat(q.w() + h / 6 * (k1.w() + 2 * k2.w() + 2 * k3.w() + k4.w()),
             q.x() + h / 6 * (k1.x() + 2 * k2.x() + 2 * k3.x() + k4.x()),
             q.y() + h / 6 * (k1.y() + 2 * k2.y() + 2 * k3.y() + k4.y()),
             q.z() + h / 6 * (k1.z() + 2 * k2.z() + 2 * k3.z() + k4.z()));
  }
  return q.normalized();
}

// (dq/dt)_I and (d²q/dt²)_I in B axes: the rotating frame R (ω_RI_R(t) = w0 + w1 t) carries a
// target q_R(t) = normalize(a + b t + c t²); everything by central differences of the
// RK4-integrated Λ_IR(t), against target_inertial_motion().
TEST(LyapunovFormulas, TargetInertialMotionMatchesFiniteDifferences) {
  const Vec3 w0(0.03, -0.02, 0.05), w1(1e-3, 2e-3, -1e-3);
  const auto w = [&](double t) { return Vec3(w0 + w1 * t); };
  const Vec3 a(0.3, -0.6, 0.7), b(0.05, 0.02, -0.04), c(-0.01, 0.03, 0.02);
  const auto q_R = [&](double t) { return Vec3((a + b * t + c * t * t).normalized()); };
  const Quat lambda_IR0 = Quat(0.9, 0.1, -0.3, 0.2).normalized();
  const auto lambda_IR = [&](double t) { return propagate(lambda_IR0, w, t, 4000); };
  const auto q_I = [&](double t) { return Vec3(lambda_IR(t).toRotationMatrix() * q_R(t)); };
  const double t0 = 2.0, h = 1e-3;
  const Vec3 qI_dot = (q_I(t0 + h) - q_I(t0 - h)) / (2 * h);
  const Vec3 qI_ddot = (q_I(t0 + h) - 2 * q_I(t0) + q_I(t0 - h)) / (h * h);
  const Vec3 qR_dot = (q_R(t0 + h) - q_R(t0 - h)) / (2 * h);
  const Vec3 qR_ddot = (q_R(t0 + h) - 2 * q_R(t0) + q_R(t0 - h)) / (h * h);

  const Quat lambda_RB = Quat(0.5, -0.4, 0.6, 0.48).normalized();
  acs::ReferenceFrameMotion frame;
  frame.omega_RI_R = w(t0);
  frame.omega_RI_R_dot = w1;
  acs::TargetInRef target;
  target.q_R = q_R(t0);
  target.q_R_dot = qR_dot;
  target.q_R_ddot = qR_ddot;
  const acs::VectorState s = acs::vector_state(lambda_RB, Vec3(0.01, 0.02, -0.03), frame, target);
  const acs::TargetInertialMotion m = acs::target_inertial_motion(s);

  const Mat3 C_BI = c_br(lambda_RB) * lambda_IR(t0).toRotationMatrix().transpose();
  EXPECT_LT((m.q_dot_I_B - C_BI * qI_dot).norm(), 1e-7);
  EXPECT_LT((m.q_ddot_I_B - C_BI * qI_ddot).norm(), 1e-6);
  const Vec3 q = C_BI * q_I(t0);
  EXPECT_LT((m.omega_t_B - q.cross(C_BI * qI_dot)).norm(), 1e-7);
  EXPECT_LT((m.omega_t_dot_B - q.cross(C_BI * qI_ddot)).norm(), 1e-6);
  // ω_t × q reproduces (dq/dt)_I: ω_t is the line of sight's rate (exact for q̇_R ⊥ q_R; the
  // finite-difference q̇_R here is perpendicular to 1e-8).
  EXPECT_LT((m.omega_t_B.cross(s.q_B) - m.q_dot_I_B).norm(), 1e-7);
}

// An inertial target turning about a fixed axis n by φ(t) = φ0 + α t + ½ β t² (ω_t = φ̇ n,
// analytic). The torque applied to Euler's equation (solved here independently) must give
// exactly the law's commanded ω̇_err, measured by central differences of
// ω_err_B(t) = ω_BI_B(t) − C_BI(t) ω_t_I(t) along the resulting motion.
TEST(LyapunovFormulas, TorqueRealizesTheCommandedErrorAcceleration) {
  const Vec3 n = Vec3(0.2, -0.5, 0.84).normalized();
  const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
  const double phi0 = 0.3, alpha = 2e-3, beta = -1e-4;
  const auto phi = [&](double t) { return phi0 + alpha * t + 0.5 * beta * t * t; };
  const auto phid = [&](double t) { return alpha + beta * t; };
  const auto q_I = [&](double t) { return Vec3(std::cos(phi(t)) * u + std::sin(phi(t)) * v); };
  const auto q_I_dot = [&](double t) {
    return Vec3(phid(t) * (-std::sin(phi(t)) * u + std::cos(phi(t)) * v));
  };
  const auto q_I_ddot = [&](double t) {
    return Vec3(beta * (-std::sin(phi(t)) * u + std::cos(phi(t)) * v) - phid(t) * phid(t) * q_I(t));
  };
  Mat3 J;
  J << 195.0, 3.0, -2.0, 3.0, 121.0, 1.5, -2.0, 1.5, 189.0;
  const Vec3 a_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  PdGains g;
  g.k1 = Vec3(4e-4, 5e-4, 3e-4);
  g.k2 = Vec3(4e-2, 3e-2, 5e-2);
  const double spin_gain = 0.02;
  const Quat lambda_IB0 = Quat(0.670900566645541, -0.077273729904976, -0.162801536879154,
                               -0.719316939833235).normalized();
  const Vec3 omega0(0.004, 0.01, -0.003);

  // The law at t = 0 (R = I, target from the analytic motion).
  acs::TargetInRef target;
  target.q_R = q_I(0.0);
  target.q_R_dot = q_I_dot(0.0);
  target.q_R_ddot = q_I_ddot(0.0);
  const acs::VectorState s = acs::vector_state(lambda_IB0, omega0, {}, target);
  const Vec3 M = acs::lyapunov_pointing_torque(J, omega0, s, a_B, g, spin_gain);
  const Vec3 omega_dot = J.inverse() * (M - omega0.cross(J * omega0));  // Euler's equation

  // The motion under that (constant) angular acceleration, and ω_err along it.
  const auto omega = [&](double t) { return Vec3(omega0 + omega_dot * t); };
  const auto omega_err = [&](double t) {
    const Quat l = propagate(lambda_IB0, omega, t, 200);
    const Mat3 C_BI = l.conjugate().toRotationMatrix();
    return Vec3(omega(t) - C_BI * (phid(t) * n));
  };
  const double h = 1e-3;
  const Vec3 measured = (omega_err(h) - omega_err(-h)) / (2 * h);

  // The commanded ω̇_err, written out here from the law's definition.
  const Vec3 q_B = lambda_IB0.conjugate().toRotationMatrix() * q_I(0.0);
  const Vec3 w_err = omega_err(0.0);
  const double spin = a_B.dot(w_err);
  const Vec3 w_perp = w_err - spin * a_B;
  const Vec3 commanded = g.k1.cwiseProduct(a_B.cross(q_B)) - g.k2.cwiseProduct(w_perp) -
                         spin_gain * spin * a_B;
  EXPECT_LT((commanded - acs::lyapunov_error_acceleration(q_B, w_err, a_B, g, spin_gain)).norm(),
            1e-15);
  EXPECT_LT((measured - commanded).norm(), 1e-9 * (1.0 + commanded.norm()) + 1e-10)
      << "measured " << measured.transpose() << "\ncommanded " << commanded.transpose();
}

// --- closed loop on the true Euler equations (RK4, torque re-evaluated at every stage) ---

struct Truth {
  Quat lambda_IB;
  Vec3 omega_BI_B;
};

enum class Law { kPaper, kLyapunov };

struct Loop {
  Mat3 J = Vec3(195.0, 121.0, 189.0).asDiagonal();
  Vec3 a_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  Vec3 q_I = Vec3(0.724255717071777, -0.132451352304696, -0.676690694159084);
  PdGains g{};
  Law law = Law::kLyapunov;

  acs::VectorState state(const Truth& x) const {
    acs::TargetInRef t;
    t.q_R = q_I;
    return acs::vector_state(x.lambda_IB, x.omega_BI_B, {}, t);
  }
  Vec3 torque(const Truth& x) const {
    const acs::VectorState s = state(x);
    if (law == Law::kLyapunov) {
      return acs::lyapunov_pointing_torque(J, x.omega_BI_B, s, a_B, g, 0.0);
    }
    const Vec3 mu = acs::stabilization_mu(s.q_B, s.q_B_dot, a_B, g);
    return acs::torque_for(J, x.omega_BI_B, s, mu);
  }
  void deriv(const Truth& x, Quat& dl, Vec3& dw) const {
    const Vec3 M = torque(x);
    dl = qdot(x.lambda_IB, x.omega_BI_B);
    dw = J.inverse() * (M - x.omega_BI_B.cross(J * x.omega_BI_B));
  }
  void rk4(Truth& x, double h) const {
    Quat l1, l2, l3, l4;
    Vec3 w1, w2, w3, w4;
    deriv(x, l1, w1);
    deriv({axpy(x.lambda_IB, 0.5 * h, l1), x.omega_BI_B + 0.5 * h * w1}, l2, w2);
    deriv({axpy(x.lambda_IB, 0.5 * h, l2), x.omega_BI_B + 0.5 * h * w2}, l3, w3);
    deriv({axpy(x.lambda_IB, h, l3), x.omega_BI_B + h * w3}, l4, w4);
    Quat l = x.lambda_IB;
    l = Quat(l.w() + h / 6 * (l1.w() + 2 * l2.w() + 2 * l3.w() + l4.w()),
             l.x() + h / 6 * (l1.x() + 2 * l2.x() + 2 * l3.x() + l4.x()),
             l.y() + h / 6 * (l1.y() + 2 * l2.y() + 2 * l3.y() + l4.y()),
             l.z() + h / 6 * (l1.z() + 2 * l2.z() + 2 * l3.z() + l4.z()));
    x.lambda_IB = l.normalized();
    x.omega_BI_B += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
  }
  // Angle between a_B and q_B, and the signed error along a fixed unit direction d_B.
  double psi(const Truth& x) const {
    const Vec3 q = state(x).q_B;
    return std::atan2(q.cross(a_B).norm(), q.dot(a_B));
  }
};

// An attitude whose q_B is a_B turned by angle psi about the body axis n_B (⊥ a_B), at rest
// relative to the (inertially fixed) target.
Truth start(const Loop& loop, double psi_rad, const Vec3& n_B) {
  // q_B = R(n, psi) a_B. Choose Λ_IB with C_BI q_I = q_B: rotate the minimal rotation.
  const Vec3 q_B = Eigen::AngleAxisd(psi_rad, n_B) * loop.a_B;
  const Quat lambda_IB = Quat::FromTwoVectors(q_B, loop.q_I);  // C_IB q_B = q_I
  return {lambda_IB, Vec3::Zero()};
}

TEST(LyapunovClosedLoop, LyapunovFunctionNeverIncreasesAndTheAxisConverges) {
  Loop loop;
  Truth x = start(loop, 120.0 * kDeg, Vec3(0.0, 0.894427190999916, 0.447213595499958));
  x.omega_BI_B = Vec3(0.004, -0.006, 0.003);
  const auto V = [&](const Truth& y) {
    const acs::VectorState s = loop.state(y);
    const acs::TargetInertialMotion m = acs::target_inertial_motion(s);
    return acs::lyapunov_function(s.q_B, y.omega_BI_B - m.omega_t_B, loop.a_B, loop.g);
  };
  double v_prev = V(x);
  double worst_increase = 0.0;
  for (int i = 0; i < 20000; ++i) {  // 2000 s at 0.1 s
    loop.rk4(x, 0.1);
    const double v = V(x);
    worst_increase = std::fmax(worst_increase, v - v_prev);
    v_prev = v;
  }
  EXPECT_LT(worst_increase, 1e-15);
  EXPECT_LT(loop.psi(x), 1e-6 * kDeg);
}

// Signed pointing error after a small step about n_B: q_B·(n_B × a_B) (the step is in that
// plane, and with zero initial rate it stays there to first order).
struct StepResponse {
  double overshoot = 0.0;     // −min / initial
  double t_peak_s = 0.0;      // time of the first minimum
  double err_at[3] = {};      // at 50, 100, 200 s, relative to the initial error
};

StepResponse small_step(Law law, const PdGains& g) {
  Loop loop;
  loop.law = law;
  loop.g = g;
  const Vec3 n_B = loop.a_B.unitOrthogonal();
  const Vec3 d_B = n_B.cross(loop.a_B);
  Truth x = start(loop, 0.5 * kDeg, n_B);
  const auto signed_err = [&](const Truth& y) { return loop.state(y).q_B.dot(d_B); };
  const double e0 = signed_err(x);
  StepResponse r;
  double e_min = e0;
  const double h = 0.05;
  for (int i = 1; i <= 16000; ++i) {  // 800 s
    loop.rk4(x, h);
    const double t = i * h;
    const double e = signed_err(x);
    if (e < e_min) {
      e_min = e;
      r.t_peak_s = t;
    }
    if (i == 1000) r.err_at[0] = e / e0;
    if (i == 2000) r.err_at[1] = e / e0;
    if (i == 4000) r.err_at[2] = e / e0;
  }
  r.overshoot = -e_min / e0;
  return r;
}

// Critically damped (the configured gains, ωn = 0.02 rad/s, ζ = 1): both laws follow
// e(t)/e0 = (1 + ωn t) e^(−ωn t) on the true Euler equations.
TEST(LyapunovTuning, SmallStepMatchesTheSecondOrderLinkOfTheorem1) {
  const PdGains g;  // 4e-4, 4e-2
  const double wn = 0.02;
  const double times[3] = {50.0, 100.0, 200.0};
  for (Law law : {Law::kPaper, Law::kLyapunov}) {
    const StepResponse r = small_step(law, g);
    for (int k = 0; k < 3; ++k) {
      const double expected = (1.0 + wn * times[k]) * std::exp(-wn * times[k]);
      EXPECT_NEAR(r.err_at[k], expected, 2e-3) << "law " << static_cast<int>(law) << " t "
                                               << times[k];
    }
  }
}

// Under-damped (ζ = 0.5 by k2 = 2 ζ ωn): ζ and ωn fitted from the measured overshoot and
// peak time, ζ = −ln OS / √(π² + ln² OS), ωn = π / (t_p √(1 − ζ²)), agree for both laws.
TEST(LyapunovTuning, FittedNaturalFrequencyAndDampingAgreeWithTheorem1) {
  PdGains g;
  const double wn = 0.02, zeta = 0.5;
  g.k1 = Vec3::Constant(wn * wn);
  g.k2 = Vec3::Constant(2.0 * zeta * wn);
  double fitted[2][2] = {};
  int i = 0;
  for (Law law : {Law::kPaper, Law::kLyapunov}) {
    const StepResponse r = small_step(law, g);
    const double l = std::log(r.overshoot);
    const double z = -l / std::sqrt(kPi * kPi + l * l);
    const double w = kPi / (r.t_peak_s * std::sqrt(1.0 - z * z));
    std::printf("law %s: overshoot %.4f, peak %.2f s -> zeta %.4f, wn %.5f rad/s\n",
                law == Law::kPaper ? "vector_model" : "lyapunov", r.overshoot, r.t_peak_s, z, w);
    EXPECT_NEAR(z, zeta, 0.01);
    EXPECT_NEAR(w, wn, 0.0004);
    fitted[i][0] = z;
    fitted[i][1] = w;
    ++i;
  }
  EXPECT_NEAR(fitted[0][0], fitted[1][0], 0.005);
  EXPECT_NEAR(fitted[0][1], fitted[1][1], 0.0002);
}

// --- through the Controller ---

acs::ControllerParams lyapunov_params() {
  acs::ControllerParams p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.guidance.kind = acs::GuidanceKind::kInertialDirection;
  p.guidance.q_I = Vec3(0.724255717071777, -0.132451352304696, -0.676690694159084);
  p.torque_limit_B_Nm = Vec3::Constant(0.5);
  p.law = acs::StabilizationLaw::kLyapunov;
  return p;
}

TEST(LyapunovController, ValidateRejectsAnUnknownLaw) {
  acs::ControllerParams p = lyapunov_params();
  EXPECT_EQ(acs::validate(p).status, acs::Status::kOk);
  p.law = static_cast<acs::StabilizationLaw>(7);
  const acs::ValidationResult v = acs::validate(p);
  EXPECT_EQ(v.status, acs::Status::kBadMode);
  EXPECT_STREQ(v.field, "law");
  EXPECT_STREQ(acs::to_string(acs::StabilizationLaw::kLyapunov), "lyapunov");
  EXPECT_STREQ(acs::to_string(acs::StabilizationLaw::kVectorModel), "vector_model");
}

// The Controller's torque is the law's torque (unsaturated), and differs from Theorem 1's.
TEST(LyapunovController, StepUsesTheLawAndTheLimit) {
  const acs::ControllerParams p = lyapunov_params();
  acs::Controller c;
  ASSERT_EQ(c.configure(p).status, acs::Status::kOk);
  acs::ControllerInputs in;
  in.t_ns = 1'000'000'000;
  in.lambda_IB = Quat(0.670900566645541, -0.077273729904976, -0.162801536879154,
                      -0.719316939833235).normalized();
  in.omega_BI_B = Vec3(0.0, 0.001, 0.0);
  in.omega_valid = in.attitude_valid = true;
  acs::ControllerOutputs out;
  ASSERT_EQ(c.step(in, out), acs::Status::kOk);
  acs::TargetInRef t;
  t.q_R = p.guidance.q_I;
  const acs::VectorState s = acs::vector_state(in.lambda_IB, in.omega_BI_B, {}, t);
  const Vec3 expected = acs::lyapunov_pointing_torque(p.J_B, in.omega_BI_B, s, p.e_B,
                                                      p.stabilization, 0.0);
  EXPECT_LT((out.torque_unlimited_B_Nm - expected).norm(), 1e-15);
  acs::ControllerParams q = p;
  q.law = acs::StabilizationLaw::kVectorModel;
  acs::Controller paper;
  ASSERT_EQ(paper.configure(q).status, acs::Status::kOk);
  acs::ControllerOutputs out2;
  ASSERT_EQ(paper.step(in, out2), acs::Status::kOk);
  EXPECT_GT((out2.torque_unlimited_B_Nm - out.torque_unlimited_B_Nm).norm(), 1e-6);
  EXPECT_LE(out.torque_B_Nm.cwiseAbs().maxCoeff(), 0.5);
}

// Bad, extreme and antipodal inputs: the torque is finite and within the limits every step.
TEST(LyapunovController, TorqueFiniteAndBoundedForBadInputs) {
  acs::Controller c;
  ASSERT_EQ(c.configure(lyapunov_params()).status, acs::Status::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3 rates[] = {Vec3(nan, 0, 0), Vec3(inf, 0, 0), Vec3(0.99, 0, 0), Vec3(1e300, 0, 0),
                        Vec3(0, 0, 0), Vec3(1e-300, -1e-300, 0)};
  const Quat atts[] = {Quat(nan, 0, 0, 0), Quat(0, 0, 0, 0), Quat(1.0005, 0, 0, 0),
                       Quat(1, 0, 0, 0), Quat(0.5, -0.5, 0.5, 0.5),
                       Quat::FromTwoVectors(-Vec3(0.25, 0.433012701892219, -0.866025403784439),
                                            Vec3(0.724255717071777, -0.132451352304696,
                                                 -0.676690694159084))};  // exact antipodal
  std::int64_t t = 0;
  int steps = 0;
  for (const Vec3& w : rates) {
    for (const Quat& l : atts) {
      for (int k = 0; k < 3; ++k) {
        acs::ControllerInputs in;
        in.t_ns = (t += 100'000'000);
        in.omega_BI_B = w;
        in.lambda_IB = l;
        in.omega_valid = in.attitude_valid = true;
        acs::ControllerOutputs out;
        (void)c.step(in, out);
        ++steps;
        for (int i = 0; i < 3; ++i) {
          ASSERT_TRUE(std::isfinite(out.torque_B_Nm[i]));
          ASSERT_LE(std::fabs(out.torque_B_Nm[i]), 0.5);
        }
      }
    }
  }
  EXPECT_EQ(steps, 108);
}

// From the exact antipodal attitude the escape goal moves the axis off −e_B and the law
// converges (closed loop through the Controller, truth integrated here with RK4, ZOH 10 Hz).
TEST(LyapunovController, ExactAntipodalStartEscapesAndConverges) {
  const acs::ControllerParams p = lyapunov_params();
  acs::Controller c;
  ASSERT_EQ(c.configure(p).status, acs::Status::kOk);
  Loop loop;  // only for its truth integration with a held torque
  Truth x{Quat::FromTwoVectors(-p.e_B, p.guidance.q_I), Vec3::Zero()};
  double psi_final = kPi;
  for (int i = 0; i < 25000; ++i) {  // 2500 s
    acs::ControllerInputs in;
    in.t_ns = static_cast<std::int64_t>(i) * 100'000'000;
    in.lambda_IB = x.lambda_IB;
    in.omega_BI_B = x.omega_BI_B;
    in.omega_valid = in.attitude_valid = true;
    acs::ControllerOutputs out;
    (void)c.step(in, out);
    const Vec3 M = out.torque_B_Nm;
    // Held torque over the period (RK4 with the torque constant).
    const Mat3 Jinv = p.J_B.inverse();
    const auto f = [&](const Truth& y, Quat& dl, Vec3& dw) {
      dl = qdot(y.lambda_IB, y.omega_BI_B);
      dw = Jinv * (M - y.omega_BI_B.cross(p.J_B * y.omega_BI_B));
    };
    for (int k = 0; k < 2; ++k) {
      const double h = 0.05;
      Quat l1, l2, l3, l4;
      Vec3 w1, w2, w3, w4;
      f(x, l1, w1);
      f({axpy(x.lambda_IB, 0.5 * h, l1), x.omega_BI_B + 0.5 * h * w1}, l2, w2);
      f({axpy(x.lambda_IB, 0.5 * h, l2), x.omega_BI_B + 0.5 * h * w2}, l3, w3);
      f({axpy(x.lambda_IB, h, l3), x.omega_BI_B + h * w3}, l4, w4);
      const Quat l = x.lambda_IB;
      x.lambda_IB = Quat(l.w() + h / 6 * (l1.w() + 2 * l2.w() + 2 * l3.w() + l4.w()),
                         l.x() + h / 6 * (l1.x() + 2 * l2.x() + 2 * l3.x() + l4.x()),
                         l.y() + h / 6 * (l1.y() + 2 * l2.y() + 2 * l3.y() + l4.y()),
                         l.z() + h / 6 * (l1.z() + 2 * l2.z() + 2 * l3.z() + l4.z()))
                        .normalized();
      x.omega_BI_B += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
    }
    psi_final = out.psi_rad;
  }
  EXPECT_GT(c.counters().antipodal_escapes, 0u);
  EXPECT_LT(psi_final, 1e-4 * kDeg);
}

#ifndef ACS_NO_ALLOC_COUNT
TEST(LyapunovController, NoAllocationIn10000Steps) {
  acs::ControllerParams p = lyapunov_params();
  p.guidance.kind = acs::GuidanceKind::kGroundStation;
  p.guidance.station_lat_rad = 45.0 * kDeg;
  p.guidance.station_lon_rad = 60.0 * kDeg;
  acs::Controller c;
  ASSERT_EQ(c.configure(p).status, acs::Status::kOk);
  acs::ControllerOutputs out;
  std::uint64_t ok_steps = 0;
  acs::test::start_counting_allocations();
  for (std::int64_t i = 0; i < 10000; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    acs::ControllerInputs in;
    in.t_ns = (i + 1) * 100'000'000LL;
    in.omega_BI_B = Vec3(1e-3 * std::sin(1e-3 * t), 1e-3, -2e-4);
    in.lambda_IB = Quat(0.670900566645541, -0.077273729904976, -0.16280153687915 + 1e-6 * t,
                        -0.719316939833235).normalized();
    const double nn = 1.07e-3 * t;
    in.r_G_m = Vec3(7.028e6 * std::cos(nn), 7.028e6 * std::sin(nn), 1.0e5);
    in.v_G_m_s = Vec3(-7.5e3 * std::sin(nn), 7.5e3 * std::cos(nn), 10.0);
    in.omega_valid = in.attitude_valid = in.nav_valid = (i % 97) != 5;
    ok_steps += c.step(in, out) == acs::Status::kOk ? 1 : 0;
  }
  const std::uint64_t n = acs::test::stop_counting_allocations();
  EXPECT_EQ(n, 0u);
  EXPECT_GT(ok_steps, 9000u);
}
#endif

// The diagonal-inertia overload (the controller's path for J_B in principal axes) gives the
// full matrix's torques to the last bit.
TEST(CoreLyapunov, DiagonalInertiaIsTheFullMatrixProduct) {
  std::uint64_t state = 0x5eed4001;
  auto uni = [&state](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1p-53;
  };
  PdGains g;
  g.k1 = Vec3(4e-4, 5e-4, 3e-4);
  g.k2 = Vec3(4e-2, 3e-2, 5e-2);
  for (int n = 0; n < 500; ++n) {
    const Vec3 d(uni(1e-3, 300), uni(1e-3, 300), uni(1e-3, 300));
    const Quat l = Quat(uni(-1, 1), uni(-1, 1), uni(-1, 1), uni(-1, 1)).normalized();
    const Vec3 w(uni(-0.05, 0.05), uni(-0.05, 0.05), uni(-0.05, 0.05));
    acs::ReferenceFrameMotion frame;
    frame.omega_RI_R = Vec3(uni(-1e-3, 1e-3), uni(-1e-3, 1e-3), uni(-1e-3, 1e-3));
    acs::TargetInRef target;
    target.q_R = Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)).normalized();
    target.q_R_dot = target.q_R.cross(Vec3(uni(-1e-3, 1e-3), uni(-1e-3, 1e-3), uni(-1e-3, 1e-3)));
    target.q_R_ddot = Vec3(uni(-1e-6, 1e-6), uni(-1e-6, 1e-6), uni(-1e-6, 1e-6));
    const acs::VectorState s = acs::vector_state(l, w, frame, target);
    const Vec3 a_B = Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)).normalized();
    const double spin = n % 2 == 0 ? 0.0 : 0.02;
    const Mat3 J = d.asDiagonal();
    const Vec3 full = acs::lyapunov_pointing_torque(J, w, s, a_B, g, spin);
    const Vec3 diag = acs::lyapunov_pointing_torque(acs::Diag3(d), w, s, a_B, g, spin);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(diag[i], full[i]) << n << " " << i;
    }
  }
}

}  // namespace
