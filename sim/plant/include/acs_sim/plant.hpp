// SPDX-License-Identifier: Apache-2.0
// Reference plant (truth model) for the simulator and the scenario tests.
//
// Rigid-body attitude motion and centre-of-mass orbit motion, integrated with Boost.Odeint
// (error-controlled Dormand–Prince 5(4)). This model is deliberately independent of the flight
// core: it is written with Eigen directly and shares no formulas with src/core, so the core's
// tests can compare against it.
//
// Conventions (the paper's, as corrected; docs/controller.md):
//  - Quaternion Λ = λ0 + λ, scalar first, Hamilton product ∘ (Eigen::Quaternion<double>).
//  - Λ_IB is the transition quaternion from the inertial frame I to the body frame B. Vector
//    components map as v_B = Λ̃_IB ∘ v_I ∘ Λ_IB, i.e. with Eigen `lambda_IB.conjugate() * v_I`
//    (Eigen's q * v rotates actively, q v q̃), and v_I = lambda_IB * v_B.
//  - Kinematics Λ̇_IB = ½ Λ_IB ∘ ω_B^BI (ω in body axes).
//  - Euler: J ω̇ = −ω × (J ω) + M (M in body axes, N·m).
//  - Orbit in I: r̈ = −μ r/‖r‖³ (+ optional J2, Earth's pole = inertial z axis).
//  - Greenwich frame G turned by the Earth rotation angle θ about z:
//    Λ_IG = cos(θ/2) + sin(θ/2) k, v_G = Λ̃_IG ∘ v_I ∘ Λ_IG (= Rz(−θ) v_I with Rz active),
//    θ(t) = θ0 + θ̇ (t − t0), t0 = the initial state's time (θ0 is the angle at the start).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>

namespace acs::sim {

// Same Eigen types as acs/types.hpp (identical types, so they interoperate with the core), but
// defined here so that the plant does not depend on the core library.
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Quat = Eigen::Quaternion<double>;  // Quat(w, x, y, z): scalar first, Hamilton product

// Physical constants (defaults).
inline constexpr double kEarthMu_m3_s2 = 3.986005e14;      // paper's value
inline constexpr double kEarthRate_rad_s = 7.292115e-5;    // θ̇
inline constexpr double kEarthJ2 = 1.08262668e-3;
inline constexpr double kEarthRadius_m = 6378137.0;        // equatorial radius (WGS84)

// ---------------------------------------------------------------------------------------------
// Orbital elements (elliptic orbits only, 0 <= e < 1), referred to the inertial frame I.
struct KeplerElements {
  double a_m = 0.0;               // semi-major axis
  double e = 0.0;                 // eccentricity, 0 <= e < 1
  double i_rad = 0.0;             // inclination
  double raan_rad = 0.0;          // right ascension (longitude) of the ascending node Ω
  double argp_rad = 0.0;          // argument of periapsis ω
  double mean_anomaly_rad = 0.0;  // mean anomaly M
};

// Solves Kepler's equation E − e sin E = M by Newton iteration (|ΔE| <= 1e-15, at most 50
// iterations) and returns E. Throws std::invalid_argument for e outside [0, 1) or non-finite M.
double solve_kepler_equation(double mean_anomaly_rad, double e);

// Position and velocity in I from orbital elements. Throws std::invalid_argument for a <= 0,
// e outside [0, 1), mu <= 0 or non-finite input.
void kepler_to_cartesian(const KeplerElements& el, double mu, Vec3& r_I, Vec3& v_I);

// Inertial → Greenwich transform: r_G = C_GI r_I, v_G = C_GI (v_I − ω_E × r_I) with
// ω_E = (0, 0, earth_rate) and C_GI = Rz(−θ) (the component map v_G = Λ̃_IG ∘ v_I ∘ Λ_IG).
// v_G is the velocity relative to G, expressed in G (ṙ_G of the paper's eq. 48).
void inertial_to_greenwich(const Vec3& r_I, const Vec3& v_I, double theta_rad,
                           double earth_rate, Vec3& r_G, Vec3& v_G);

// Λ_IG = cos(θ/2) + sin(θ/2) k.
Quat greenwich_quaternion(double theta_rad);

// ---------------------------------------------------------------------------------------------
struct PlantConfig {
  // Inertia tensor in body axes, kg·m². Must be symmetric positive definite and satisfy the
  // triangle inequality of the principal moments (a physical rigid body). Default: Example 1.
  Mat3 J_B = Eigen::DiagonalMatrix<double, 3>(195.0, 121.0, 189.0).toDenseMatrix();
  double mu = kEarthMu_m3_s2;                   // m³/s²
  bool j2 = false;                              // J2 zonal term (pole = inertial z)
  double j2_coefficient = kEarthJ2;
  double earth_radius_m = kEarthRadius_m;
  double earth_rate_rad_s = kEarthRate_rad_s;   // θ̇
  double theta0_rad = 0.0;                      // θ at the initial state's time
  // Odeint error control (default_error_checker): per component the local error must stay
  // below abs_tol + rel_tol·(|x_i| + dt·|ẋ_i|).
  double abs_tol = 1e-12;
  double rel_tol = 1e-12;
  double max_step_s = 10.0;                     // upper bound on the internal step, > 0
  // Guard: accepted integrator steps allowed in one propagate() call (one control period).
  // Normal runs take one or two; a pathological configuration (max_step_s = 1e-300, an
  // inertia of 1e-6 kg·m² under a real torque: stiff) would otherwise spin for hours.
  // Exceeding it throws std::runtime_error (reported by the simulator as a failed run).
  std::uint64_t max_steps_per_call = 10000;
};

struct PlantState {
  double t_s = 0.0;
  Quat lambda_IB = Quat::Identity();
  Vec3 omega_BI_B = Vec3::Zero();   // ω_B^BI, rad/s, body axes
  Vec3 r_I_m = Vec3::Zero();        // position in I, m
  Vec3 v_I_m_s = Vec3::Zero();      // inertial velocity in I, m/s
};

class Plant {
 public:
  Plant() = default;

  // Validates and stores the configuration and the initial state (the quaternion is
  // normalized; its norm must be within 1e-6 of 1; J_B is stored symmetrized, ½(J + Jᵀ)).
  // On failure returns false, writes a reason to *error (if non-null) and leaves the plant
  // unconfigured.
  bool configure(const PlantConfig& config, const PlantState& initial, std::string* error);
  bool configured() const { return configured_; }

  // Advances the state by dt_s >= 0 with the body torque M_B held constant over the interval
  // (zero-order hold). Integration: odeint integrate_adaptive with a controlled
  // runge_kutta_dopri5 over [t, t + dt]; the first trial step is min(dt, max_step_s).
  // The quaternion is renormalized once at the end of every call (the ODE preserves ‖Λ‖ only
  // up to the integration error; renormalizing keeps it a rotation without touching ω, r, v).
  // Throws std::logic_error if not configured, std::invalid_argument for dt < 0 or non-finite
  // input, std::runtime_error (odeint) if step control fails or more than max_steps_per_call
  // steps would be needed; the state is unchanged then.
  void propagate(double dt_s, const Vec3& torque_B_Nm);

  const PlantState& state() const { return state_; }
  const PlantConfig& config() const { return config_; }

  // Earth rotation angle θ(t) = θ0 + θ̇ (t − t0) (not wrapped) and Λ_IG(θ).
  double theta_rad() const;
  Quat lambda_IG() const;
  // Λ_GB = Λ̃_IG ∘ Λ_IB (attitude relative to the Greenwich frame).
  Quat lambda_GB() const;

  Vec3 r_G() const;         // position in G
  Vec3 v_G() const;         // velocity relative to G, in G: C_GI (v_I − ω_E × r_I)
  Vec3 a_I_truth() const;   // gravitational acceleration in I (two-body + J2 if enabled)
  // Acceleration relative to G, in G: C_GI a_I − ω×(ω×r_G) − 2 ω×v_G, ω = (0, 0, θ̇).
  Vec3 a_G_truth() const;

  double rotational_energy() const;   // ½ ωᵀ J ω, J (joules)
  Vec3 angular_momentum_B() const;    // J ω, body axes
  Vec3 angular_momentum_I() const;    // Λ_IB ∘ (J ω) ∘ Λ̃_IB, inertial axes

  // Diagnostics: accepted odeint steps over the plant's life.
  std::uint64_t steps_taken() const { return steps_taken_; }

 private:
  PlantConfig config_{};
  PlantState state_{};
  Mat3 J_inv_ = Mat3::Identity();
  double t0_s_ = 0.0;
  // t_s is accumulated with Neumaier (compensated) summation so that many small dt's add up
  // without drift: state_.t_s = t_sum_ + t_comp_.
  double t_sum_ = 0.0;
  double t_comp_ = 0.0;
  std::uint64_t steps_taken_ = 0;
  bool configured_ = false;
};

}  // namespace acs::sim
