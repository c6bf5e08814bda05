// SPDX-License-Identifier: Apache-2.0
// Tests of the reference plant (sim/plant): every check is against an independent fact
// (conservation law, closed-form solution, an ODE integrated here in another frame, or an
// explicitly written rotation), never against the plant's own formulas.
#include "acs_sim/plant.hpp"

#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace {

using acs::sim::KeplerElements;
using acs::sim::Mat3;
using acs::sim::Plant;
using acs::sim::PlantConfig;
using acs::sim::PlantState;
using acs::sim::Quat;
using acs::sim::Vec3;

constexpr double kMu = 3.986005e14;
constexpr double kPi = std::numbers::pi;

// Example 1 of the paper (elements inertial at t0).
KeplerElements example1_elements() {
  return KeplerElements{7028e3, 0.001, 1.439897, 1.523599, 0.0, 1.23};
}

Quat example1_attitude() {
  return Quat(0.670900566645541, -0.077273729904976, -0.1628015368791540, -0.719316939833235)
      .normalized();
}

PlantState example1_state() {
  PlantState s;
  s.t_s = 0.0;
  s.lambda_IB = example1_attitude();
  s.omega_BI_B = Vec3(0.0, 0.001, 0.0);
  acs::sim::kepler_to_cartesian(example1_elements(), kMu, s.r_I_m, s.v_I_m_s);
  return s;
}

Plant make_plant(const PlantConfig& cfg, const PlantState& s) {
  Plant p;
  std::string err;
  const bool ok = p.configure(cfg, s, &err);
  EXPECT_TRUE(ok) << err;
  return p;
}

// Hamilton product written out (scalar first), independent of Eigen's operator*.
std::array<double, 4> hamilton(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

// Λ̃ ∘ v ∘ Λ with the explicit product.
Vec3 map_components(const Quat& L, const Vec3& v) {
  const std::array<double, 4> l{L.w(), L.x(), L.y(), L.z()};
  const std::array<double, 4> lc{L.w(), -L.x(), -L.y(), -L.z()};
  const std::array<double, 4> p = hamilton(hamilton(lc, {0.0, v.x(), v.y(), v.z()}), l);
  return Vec3(p[1], p[2], p[3]);
}

double raan_of(const Vec3& r, const Vec3& v) {
  const Vec3 h = r.cross(v);
  return std::atan2(h.x(), -h.y());
}

double wrap_pi(double a) { return std::remainder(a, 2.0 * kPi); }

// Propagate for total seconds in steps of dt (plus one remainder step).
void run(Plant& p, double total, double dt, const Vec3& torque = Vec3::Zero()) {
  const auto n = static_cast<long>(std::floor(total / dt + 1e-9));
  for (long k = 0; k < n; ++k) p.propagate(dt, torque);
  const double rest = total - static_cast<double>(n) * dt;
  if (rest > 1e-12) p.propagate(rest, torque);
}

// ---------------------------------------------------------------------------------------------
TEST(PlantConventions, ComponentMapMatchesExplicitHamiltonProduct) {
  const Quat L = example1_attitude();
  const Vec3 v(1.5, -0.3, 2.0);
  const Vec3 expected = map_components(L, v);
  EXPECT_LT((L.conjugate() * v - expected).norm(), 1e-14);
}

TEST(PlantConventions, GreenwichQuaternionMatchesRotationMatrix) {
  for (double theta : {0.0, 0.3, -1.2, 2.9, 7.0}) {
    const Quat L = acs::sim::greenwich_quaternion(theta);
    const double c = std::cos(theta), s = std::sin(theta);
    Mat3 Rz_minus;  // Rz(−θ)
    Rz_minus << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
    const Vec3 v(7e6, -1e6, 3e5);
    EXPECT_LT((map_components(L, v) - Rz_minus * v).norm(), 1e-7 * v.norm()) << theta;
  }
}

TEST(PlantGreenwich, InertialToGreenwichMatchesExplicitRotation) {
  const double w = 7.292115e-5;
  const Vec3 r_I(6.0e6, -2.5e6, 1.7e6);
  const Vec3 v_I(1200.0, 6500.0, -3100.0);
  for (double theta : {0.0, 0.4, 1.9, -2.2, 12.0}) {
    const double c = std::cos(theta), s = std::sin(theta);
    Mat3 R;  // C_GI = Rz(−θ)
    R << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
    Mat3 dR;  // dR/dθ
    dR << -s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0;
    Vec3 r_G, v_G;
    acs::sim::inertial_to_greenwich(r_I, v_I, theta, w, r_G, v_G);
    EXPECT_LT((r_G - R * r_I).norm(), 1e-8) << theta;
    // d/dt (R(θ(t)) r_I(t)) = θ̇ dR/dθ r_I + R v_I: the velocity relative to G.
    const Vec3 v_expected = w * dR * r_I + R * v_I;
    EXPECT_LT((v_G - v_expected).norm(), 1e-10) << theta;
  }
}

TEST(PlantGreenwich, PlantFrameAccessorsAreConsistentWithTheta) {
  PlantConfig cfg;
  cfg.theta0_rad = 0.7;
  Plant p = make_plant(cfg, example1_state());
  run(p, 123.4, 0.1);
  EXPECT_NEAR(p.theta_rad(), 0.7 + 7.292115e-5 * 123.4, 1e-13);
  const Vec3 r_I = p.state().r_I_m;
  EXPECT_LT((p.r_G() - map_components(p.lambda_IG(), r_I)).norm(), 1e-8);
  EXPECT_LT((p.lambda_GB().coeffs() -
             (p.lambda_IG().conjugate() * p.state().lambda_IB).coeffs()).norm(), 1e-15);
}

// v_G and a_G_truth are the time derivatives of r_G and v_G (central differences).
TEST(PlantGreenwich, VelocityAndAccelerationAreDerivativesInG) {
  PlantConfig cfg;
  cfg.j2 = true;
  cfg.theta0_rad = 0.3;
  Plant before = make_plant(cfg, example1_state());
  run(before, 200.0, 1.0);
  const double h = 0.05;
  Plant mid = before;
  mid.propagate(h, Vec3::Zero());
  Plant after = mid;
  after.propagate(h, Vec3::Zero());
  const Vec3 dr = (after.r_G() - before.r_G()) / (2.0 * h);
  const Vec3 dv = (after.v_G() - before.v_G()) / (2.0 * h);
  // Truncation h²/6·|f'''|: ~4e-6 m/s for r (jerk ~1e-2 m/s³), far less for v.
  EXPECT_LT((dr - mid.v_G()).norm(), 1e-5);
  EXPECT_LT((dv - mid.a_G_truth()).norm(), 1e-7);  // the J2 part of a is ~1e-2 m/s²
  // And the J2 term is really in there: the two-body acceleration misses by far more.
  Vec3 a_two_body = -kMu / std::pow(mid.r_G().norm(), 3) * mid.r_G();
  const Vec3 om(0.0, 0.0, cfg.earth_rate_rad_s);
  a_two_body += -om.cross(om.cross(mid.r_G())) - 2.0 * om.cross(mid.v_G());
  EXPECT_GT((dv - a_two_body).norm(), 1e-3);
}

// ---------------------------------------------------------------------------------------------
TEST(PlantKepler, KeplerEquationResidual) {
  for (double e : {0.0, 0.001, 0.1, 0.5, 0.9, 0.99}) {
    for (double M : {-3.0, -1.0, 0.0, 0.5, 1.23, 3.1, 3.14159, 10.0}) {
      const double E = acs::sim::solve_kepler_equation(M, e);
      EXPECT_NEAR(E - e * std::sin(E), M, 1e-14 * std::max(1.0, std::abs(M)))
          << "e=" << e << " M=" << M;
    }
  }
  EXPECT_THROW(acs::sim::solve_kepler_equation(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(acs::sim::solve_kepler_equation(1.0, -0.1), std::invalid_argument);
}

TEST(PlantKepler, EnergyAndAngularMomentumFromElements) {
  for (const KeplerElements& el :
       {example1_elements(), KeplerElements{7028e3, 0.3, 0.5, 2.0, 1.0, 4.0},
        KeplerElements{42164e3, 0.0, 0.0, 0.0, 0.0, 0.0},
        KeplerElements{26560e3, 0.7, 1.1, -0.4, 2.5, 0.2}}) {
    Vec3 r, v;
    acs::sim::kepler_to_cartesian(el, kMu, r, v);
    const double energy = 0.5 * v.squaredNorm() - kMu / r.norm();
    EXPECT_NEAR(energy / (-kMu / (2.0 * el.a_m)), 1.0, 1e-13);
    const Vec3 h = r.cross(v);
    EXPECT_NEAR(h.norm() / std::sqrt(kMu * el.a_m * (1.0 - el.e * el.e)), 1.0, 1e-13);
    // Orbit plane orientation: h ∥ (sin i sin Ω, −sin i cos Ω, cos i).
    const Vec3 h_dir(std::sin(el.i_rad) * std::sin(el.raan_rad),
                     -std::sin(el.i_rad) * std::cos(el.raan_rad), std::cos(el.i_rad));
    EXPECT_LT((h.normalized() - h_dir).norm(), 1e-13);
    // Eccentricity vector: magnitude e, direction of periapsis.
    const Vec3 e_vec = v.cross(h) / kMu - r.normalized();
    EXPECT_NEAR(e_vec.norm(), el.e, 1e-12);
  }
  // Circular, equatorial, M = 0: position on the x axis, velocity along +y.
  Vec3 r, v;
  acs::sim::kepler_to_cartesian(KeplerElements{7e6, 0.0, 0.0, 0.0, 0.0, 0.0}, kMu, r, v);
  EXPECT_LT((r - Vec3(7e6, 0.0, 0.0)).norm(), 1e-6);
  EXPECT_LT((v - Vec3(0.0, std::sqrt(kMu / 7e6), 0.0)).norm(), 1e-9);
  EXPECT_THROW(acs::sim::kepler_to_cartesian(KeplerElements{-1.0, 0.0, 0, 0, 0, 0}, kMu, r, v),
               std::invalid_argument);
}

TEST(PlantOrbit, TwoBodyOrbitClosesAfterOnePeriod) {
  const KeplerElements el = example1_elements();
  const PlantState s0 = example1_state();
  Plant p = make_plant(PlantConfig{}, s0);
  const double T = 2.0 * kPi * std::sqrt(el.a_m * el.a_m * el.a_m / kMu);
  run(p, T, 0.1);
  EXPECT_NEAR(p.state().t_s, T, 1e-9);
  EXPECT_LT((p.state().r_I_m - s0.r_I_m).norm(), 1e-5);      // m    (measured 2.8e-7)
  EXPECT_LT((p.state().v_I_m_s - s0.v_I_m_s).norm(), 1e-8);  // m/s  (measured 3.8e-10)
}

TEST(PlantOrbit, TwoBodyOrbitClosesWithLongCalls) {
  // Same with 60 s calls: the step size is then chosen by the error control.
  const KeplerElements el{7028e3, 0.2, 0.9, 0.3, 1.0, 0.0};
  PlantState s0 = example1_state();
  acs::sim::kepler_to_cartesian(el, kMu, s0.r_I_m, s0.v_I_m_s);
  Plant p = make_plant(PlantConfig{}, s0);
  const double T = 2.0 * kPi * std::sqrt(el.a_m * el.a_m * el.a_m / kMu);
  run(p, T, 60.0);
  EXPECT_LT((p.state().r_I_m - s0.r_I_m).norm(), 5e-4);      // m    (measured 2.7e-5)
  EXPECT_LT((p.state().v_I_m_s - s0.v_I_m_s).norm(), 5e-7);  // m/s  (measured 3.5e-8)
}

TEST(PlantOrbit, J2ChangesOrbitAndRegressesNode) {
  for (double inc : {0.5, 1.439897, 1.75, 2.6}) {  // prograde (i < 90°) and retrograde
    KeplerElements el = example1_elements();
    el.i_rad = inc;
    PlantState s0 = example1_state();
    acs::sim::kepler_to_cartesian(el, kMu, s0.r_I_m, s0.v_I_m_s);
    PlantConfig two_body;
    PlantConfig with_j2;
    with_j2.j2 = true;
    Plant a = make_plant(two_body, s0);
    Plant b = make_plant(with_j2, s0);
    const double T = 2.0 * kPi * std::sqrt(el.a_m * el.a_m * el.a_m / kMu);
    run(a, T, 1.0);
    run(b, T, 1.0);
    // A measurable effect: tens of kilometres after one revolution at ~650 km altitude.
    EXPECT_GT((a.state().r_I_m - b.state().r_I_m).norm(), 1e4) << inc;

    const double d_raan = wrap_pi(raan_of(b.state().r_I_m, b.state().v_I_m_s) -
                                  raan_of(s0.r_I_m, s0.v_I_m_s));
    // Secular nodal regression per revolution: −3π J2 (Re/p)² cos i.
    const double p_semi = el.a_m * (1.0 - el.e * el.e);
    const double Re = 6378137.0;
    const double expected = -3.0 * kPi * 1.08262668e-3 * (Re / p_semi) * (Re / p_semi) *
                            std::cos(inc);
    if (std::cos(inc) > 0.0) {
      EXPECT_LT(d_raan, 0.0) << inc;
    } else {
      EXPECT_GT(d_raan, 0.0) << inc;
    }
    // Osculating node after one period vs the secular rate (measured within 0.8 %).
    EXPECT_NEAR(d_raan, expected, 0.02 * std::abs(expected)) << inc;
    // The two-body node does not move.
    EXPECT_NEAR(wrap_pi(raan_of(a.state().r_I_m, a.state().v_I_m_s) -
                        raan_of(s0.r_I_m, s0.v_I_m_s)),
                0.0, 1e-12)
        << inc;
  }
}

// Corrected eq. (48) integrated here in the rotating frame G vs the plant's inertial
// propagation converted to G.
TEST(PlantOrbit, RotatingFrameEquationAgreesWithInertialPropagation) {
  namespace odeint = boost::numeric::odeint;
  for (double theta0 : {0.0, 0.8}) {
    PlantConfig cfg;
    cfg.theta0_rad = theta0;
    Plant p = make_plant(cfg, example1_state());
    const Vec3 r0 = p.r_G();
    const Vec3 v0 = p.v_G();
    const double w = cfg.earth_rate_rad_s;

    using S = std::array<double, 6>;
    S x{r0.x(), r0.y(), r0.z(), v0.x(), v0.y(), v0.z()};
    auto rhs = [w](const S& y, S& dy, double) {
      const Vec3 r(y[0], y[1], y[2]);
      const Vec3 v(y[3], y[4], y[5]);
      const Vec3 om(0.0, 0.0, w);
      const Vec3 a = -kMu / std::pow(r.norm(), 3) * r - om.cross(om.cross(r)) - 2.0 * om.cross(v);
      dy = {v.x(), v.y(), v.z(), a.x(), a.y(), a.z()};
    };
    // Bulirsch–Stoer (extrapolation): a different method from the plant's Dormand–Prince.
    odeint::integrate_adaptive(odeint::bulirsch_stoer<S>(1e-12, 1e-14), rhs, x, 0.0, 1000.0,
                               1.0);
    run(p, 1000.0, 0.1);
    const Vec3 r_ref(x[0], x[1], x[2]);
    const Vec3 v_ref(x[3], x[4], x[5]);
    EXPECT_LT((p.r_G() - r_ref).norm(), 1e-5) << theta0;  // m    (measured 6e-8)
    EXPECT_LT((p.v_G() - v_ref).norm(), 1e-8) << theta0;  // m/s  (measured 5e-11)
    // The motion over 1000 s is large compared with the bound (not a trivial pass).
    EXPECT_GT((r_ref - r0).norm(), 1e6);
  }
}

// ---------------------------------------------------------------------------------------------
class PlantTorqueFree : public ::testing::TestWithParam<int> {};

TEST_P(PlantTorqueFree, EnergyAndInertialAngularMomentumConserved) {
  PlantConfig cfg;
  if (GetParam() == 0) {
    cfg.J_B = Eigen::DiagonalMatrix<double, 3>(195.0, 121.0, 189.0).toDenseMatrix();
  } else {
    cfg.J_B << 195.0, 12.0, -7.5, 12.0, 121.0, 9.0, -7.5, 9.0, 189.0;
  }
  PlantState s = example1_state();
  s.omega_BI_B = Vec3(0.031, -0.042, 0.024);  // ~0.057 rad/s, not near a principal axis
  Plant p = make_plant(cfg, s);
  const double E0 = p.rotational_energy();
  const Vec3 H0 = p.angular_momentum_I();
  EXPECT_NEAR(E0, 0.5 * s.omega_BI_B.dot(cfg.J_B * s.omega_BI_B), 1e-15);
  double max_qnorm_err = 0.0;
  for (int k = 0; k < 10000; ++k) {
    p.propagate(0.1, Vec3::Zero());
    max_qnorm_err = std::max(max_qnorm_err, std::abs(p.state().lambda_IB.norm() - 1.0));
  }
  EXPECT_NEAR(p.state().t_s, 1000.0, 1e-12);
  EXPECT_LT(max_qnorm_err, 1e-12);
  // The plant renormalizes after every call: the norm is 1 to rounding.
  EXPECT_LT(max_qnorm_err, 1e-15);
  // Required 1e-9; asserted 1e-11 (measured ~2e-14).
  EXPECT_LT(std::abs(p.rotational_energy() - E0) / E0, 1e-11);
  // H_I computed here from the explicit product Λ ∘ (Jω) ∘ Λ̃.
  const Vec3 HB = cfg.J_B * p.state().omega_BI_B;
  const Vec3 H_I = map_components(p.state().lambda_IB.conjugate(), HB);
  EXPECT_LT((H_I - H0).norm() / H0.norm(), 1e-11);
  EXPECT_LT((p.angular_momentum_I() - H_I).norm(), 1e-12 * H0.norm());
  // The body really tumbled (the rate changed direction in body axes).
  EXPECT_GT((p.state().omega_BI_B - s.omega_BI_B).norm(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(DiagonalAndFull, PlantTorqueFree, ::testing::Values(0, 1));

// Axisymmetric body, closed form: ω3 const, (ω1 + iω2) rotates at λ = (C − A) ω3 / A.
TEST(PlantTorqueFreeAxisymmetric, MatchesClosedFormPolhode) {
  const double A = 150.0, C = 210.0;
  PlantConfig cfg;
  cfg.J_B = Eigen::DiagonalMatrix<double, 3>(A, A, C).toDenseMatrix();
  PlantState s = example1_state();
  s.omega_BI_B = Vec3(0.02, 0.01, 0.05);
  Plant p = make_plant(cfg, s);
  run(p, 500.0, 0.1);
  const double lam = (C - A) * 0.05 / A;
  const double t = 500.0;
  const Vec3 expected(0.02 * std::cos(lam * t) - 0.01 * std::sin(lam * t),
                      0.02 * std::sin(lam * t) + 0.01 * std::cos(lam * t), 0.05);
  EXPECT_LT((p.state().omega_BI_B - expected).norm(), 1e-11);
}

TEST(PlantTorque, ConstantPrincipalTorqueFromRest) {
  const Vec3 Jd(195.0, 121.0, 189.0);
  // From identity and from Example 1's attitude Λ0: a body-axis rotation composes on the
  // right, Λ(t) = Λ0 ∘ (cos(φ/2) + sin(φ/2) e_axis) (from Λ̇ = ½ Λ ∘ ω).
  for (int run_index = 0; run_index < 6; ++run_index) {
    const int axis = run_index % 3;
    const Quat L0 = run_index < 3 ? Quat::Identity() : example1_attitude();
    PlantConfig cfg;
    PlantState s = example1_state();
    s.lambda_IB = L0;
    s.omega_BI_B = Vec3::Zero();
    Plant p = make_plant(cfg, s);
    const double M = 0.05;
    Vec3 torque = Vec3::Zero();
    torque[axis] = M;
    for (int k = 1; k <= 1000; ++k) {
      p.propagate(0.1, torque);
      if (k % 100 == 0) {
        const double t = 0.1 * k;
        Vec3 w_expected = Vec3::Zero();
        w_expected[axis] = M * t / Jd[axis];
        EXPECT_LT((p.state().omega_BI_B - w_expected).norm(), 1e-12) << axis << " t=" << t;
        // Λ = cos(φ/2) + sin(φ/2) e_axis with φ = ½ (M/J) t² (positive rotation about the axis).
        const double phi = 0.5 * M / Jd[axis] * t * t;
        Vec3 qv = Vec3::Zero();
        qv[axis] = std::sin(0.5 * phi);
        const std::array<double, 4> rot{std::cos(0.5 * phi), qv.x(), qv.y(), qv.z()};
        const std::array<double, 4> e = hamilton({L0.w(), L0.x(), L0.y(), L0.z()}, rot);
        const Quat q = p.state().lambda_IB;
        EXPECT_NEAR(q.w(), e[0], 1e-12) << run_index << " t=" << t;
        EXPECT_LT((q.vec() - Vec3(e[1], e[2], e[3])).norm(), 1e-12)
            << run_index << " t=" << t;  // measured 2e-14
      }
    }
    // The final angle is large (several radians for the smallest inertia).
    EXPECT_GT(0.5 * M / Jd[axis] * 100.0 * 100.0, 1.0);
  }
}

// ---------------------------------------------------------------------------------------------
TEST(PlantConfigure, RejectsInvalidInput) {
  std::string err;
  Plant p;
  EXPECT_FALSE(p.configured());
  EXPECT_THROW(p.propagate(0.1, Vec3::Zero()), std::logic_error);

  PlantConfig bad_j;
  bad_j.J_B << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0;
  EXPECT_FALSE(p.configure(bad_j, example1_state(), &err));
  EXPECT_FALSE(err.empty());

  PlantConfig asym;
  asym.J_B(0, 1) = 5.0;
  EXPECT_FALSE(p.configure(asym, example1_state(), &err));

  PlantConfig rod;  // violates the triangle inequality
  rod.J_B = Eigen::DiagonalMatrix<double, 3>(1.0, 1.0, 10.0).toDenseMatrix();
  EXPECT_FALSE(p.configure(rod, example1_state(), &err));

  PlantState bad_q = example1_state();
  bad_q.lambda_IB = Quat(2.0, 0.0, 0.0, 0.0);
  EXPECT_FALSE(p.configure(PlantConfig{}, bad_q, &err));

  PlantState at_origin = example1_state();
  at_origin.r_I_m = Vec3::Zero();
  EXPECT_FALSE(p.configure(PlantConfig{}, at_origin, nullptr));
  EXPECT_FALSE(p.configured());

  ASSERT_TRUE(p.configure(PlantConfig{}, example1_state(), &err)) << err;
  EXPECT_THROW(p.propagate(-0.1, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(p.propagate(0.1, Vec3(NAN, 0.0, 0.0)), std::invalid_argument);
  const PlantState before = p.state();
  p.propagate(0.0, Vec3::Zero());
  EXPECT_EQ(p.state().t_s, before.t_s);
}

TEST(PlantConfigure, Example1InitialStateAndTimeAccumulation) {
  Plant p = make_plant(PlantConfig{}, example1_state());
  EXPECT_NEAR(p.state().r_I_m.norm(), 7028e3 * (1.0 - 0.001 * std::cos(
                                                    acs::sim::solve_kepler_equation(1.23, 0.001))),
              1e-6);
  for (int k = 0; k < 15000; ++k) p.propagate(0.1, Vec3(0.01, -0.02, 0.005));
  EXPECT_NEAR(p.state().t_s, 1500.0, 1e-12);
  EXPECT_NEAR(p.theta_rad(), 7.292115e-5 * 1500.0, 1e-15);
}

}  // namespace
