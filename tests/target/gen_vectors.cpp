// SPDX-License-Identifier: Apache-2.0
// Host tool: writes the Controller::step test vectors, tests/target/vectors.inc.
//   cmake --build build --target regen_target_vectors
// (runs gen_target_vectors <source>/tests/target/vectors.inc; without an argument it writes
// to stdout). Run once; the file is committed. The host check (test_vectors_host) and the
// Cortex-M7 program replay it.
//
// Inputs come from a small closed loop — a rigid body (J ω̇ = M − ω × Jω, Λ̇_IB = ½ Λ_IB ∘ ω,
// RK4) on a circular orbit near Example 1's, driven by the controller once a second — so the
// recorded steps follow a real manoeuvre; every k-th sample is recorded. The expected outputs
// are then computed the way the replaying programs do it: a fresh controller, only the
// recorded steps, in order (vector_cases.hpp, run_cases()).
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <vector>

#include "acs/controller.hpp"
#include "acs/quaternion.hpp"
#include "vector_cases.hpp"

namespace {

using acs::Controller;
using acs::ControllerInputs;
using acs::ControllerOutputs;
using acs::Quat;
using acs::Vec3;
using acs::target::Command;
using acs::target::ParamSet;
using acs::target::VectorCase;
using acs::target::VectorStep;

constexpr std::int64_t kSecond_ns = 1'000'000'000LL;
constexpr double kMu = 3.986005e14;
constexpr double kEarthRate = 7.292115e-5;

// Circular orbit with Example 1's a, i, Ω and initial argument of latitude; position and
// velocity in the Greenwich frame G (θ = θ̇ t, θ0 = 0).
void orbit_G(double t_s, Vec3& r_G, Vec3& v_G) {
  const double a = 7028.0e3, inc = 1.439897, raan = 1.523599, u0 = 1.23;
  const double n = std::sqrt(kMu / (a * a * a));
  const Vec3 P(std::cos(raan), std::sin(raan), 0.0);
  const Vec3 Q(-std::cos(inc) * std::sin(raan), std::cos(inc) * std::cos(raan), std::sin(inc));
  const double u = u0 + n * t_s;
  const Vec3 r_I = a * (std::cos(u) * P + std::sin(u) * Q);
  const Vec3 v_I = a * n * (-std::sin(u) * P + std::cos(u) * Q);
  const Vec3 w(0.0, 0.0, kEarthRate);
  const double th = kEarthRate * t_s;
  const Eigen::Matrix3d C_GI = Eigen::AngleAxisd(-th, Vec3::UnitZ()).toRotationMatrix();
  r_G = C_GI * r_I;
  v_G = C_GI * (v_I - w.cross(r_I));
}

struct Body {
  Quat lambda_IB;
  Vec3 omega;
};

struct BodyRate {
  Quat dlambda;
  Vec3 domega;
};

BodyRate rate(const Body& b, const Eigen::Matrix3d& J, const Eigen::Matrix3d& J_inv,
              const Vec3& M) {
  return {acs::kinematics_rate(b.lambda_IB, b.omega), J_inv * (M - b.omega.cross(J * b.omega))};
}

Body add(const Body& b, const BodyRate& r, double h) {
  Body o;
  o.lambda_IB.coeffs() = b.lambda_IB.coeffs() + h * r.dlambda.coeffs();
  o.omega = b.omega + h * r.domega;
  return o;
}

void propagate(Body& b, const Eigen::Matrix3d& J, const Vec3& M, double dt, int substeps) {
  const Eigen::Matrix3d J_inv = J.inverse();
  const double h = dt / substeps;
  for (int k = 0; k < substeps; ++k) {
    const BodyRate k1 = rate(b, J, J_inv, M);
    const BodyRate k2 = rate(add(b, k1, 0.5 * h), J, J_inv, M);
    const BodyRate k3 = rate(add(b, k2, 0.5 * h), J, J_inv, M);
    const BodyRate k4 = rate(add(b, k3, h), J, J_inv, M);
    b.lambda_IB.coeffs() += h / 6.0 *
        (k1.dlambda.coeffs() + 2.0 * k2.dlambda.coeffs() + 2.0 * k3.dlambda.coeffs() +
         k4.dlambda.coeffs());
    b.omega += h / 6.0 * (k1.domega + 2.0 * k2.domega + 2.0 * k3.domega + k4.domega);
    b.lambda_IB.normalize();
  }
}

VectorStep make_step(std::int64_t t_ns, const Body& b, std::uint8_t valid, Command cmd) {
  VectorStep s{};
  s.t_ns = t_ns;
  for (int i = 0; i < 3; ++i) s.omega_BI_B[i] = b.omega[i];
  s.lambda_IB[0] = b.lambda_IB.w();
  s.lambda_IB[1] = b.lambda_IB.x();
  s.lambda_IB[2] = b.lambda_IB.y();
  s.lambda_IB[3] = b.lambda_IB.z();
  s.q_B_meas[0] = 0.0;
  s.q_B_meas[1] = 0.0;
  s.q_B_meas[2] = 1.0;
  Vec3 r, v;
  orbit_G(static_cast<double>(t_ns) * 1e-9, r, v);
  for (int i = 0; i < 3; ++i) {
    s.r_G_m[i] = r[i];
    s.v_G_m_s[i] = v[i];
  }
  s.valid = valid;
  s.command = cmd;
  return s;
}

constexpr std::uint8_t kAllValid =
    acs::target::kOmegaValid | acs::target::kAttitudeValid | acs::target::kNavValid;

const Quat kLambda0(0.670900566645541, -0.077273729904976, -0.1628015368791540,
                    -0.719316939833235);

// Closed loop at 1 Hz from `b0` for `duration_s`; records every `every`-th sample.
std::vector<VectorStep> closed_loop(ParamSet set, Body b, Command first_command, int duration_s,
                                    int every) {
  Controller c;
  const acs::ControllerParams p = acs::target::case_params(set);
  (void)c.configure(p);
  std::vector<VectorStep> rec;
  for (int k = 0; k <= duration_s; ++k) {
    const Command cmd = k == 0 ? first_command : Command::kNone;
    const VectorStep s = make_step(k * kSecond_ns, b, kAllValid, cmd);
    (void)acs::target::apply_command(c, cmd);
    ControllerOutputs out;
    (void)c.step(acs::target::to_inputs(s), out);
    if (k % every == 0) rec.push_back(s);
    propagate(b, p.J_B, out.torque_B_Nm, 1.0, 10);
  }
  return rec;
}

std::vector<VectorStep> stabilize_case() {
  std::vector<VectorStep> v =
      closed_loop(ParamSet::kExample1, Body{kLambda0, Vec3(0.0, 0.001, 0.0)}, Command::kNone,
                  600, 5);
  // Off-nominal samples: a quaternion 4e-4 off unit norm (renormalized), a navigation dropout
  // (input_missing, rate damping for that step).
  for (double& l : v[40].lambda_IB) l *= 1.0 + 4e-4;
  v[60].valid = acs::target::kOmegaValid | acs::target::kAttitudeValid;
  return v;
}

std::vector<VectorStep> reorient_case() {
  // Example 2: ω_BI_B(t0) = q̇_B(t0) × q_B(t0) (docs/errata.md: the smallest rate consistent
  // with it).
  const Vec3 q0(-0.162161484770419, 0.635129976541619, -0.755191078969618);
  const Vec3 qd0 = Vec3(0.296186315679564, -0.828484883752114, -0.760371266945204) * 1e-4;
  return closed_loop(ParamSet::kExample2, Body{kLambda0, qd0.cross(q0)},
                     Command::kReorientExample2, 1200, 10);
}

std::vector<VectorStep> safe_case() {
  using acs::target::kAttitudeValid;
  using acs::target::kOmegaValid;
  const Body b{kLambda0, Vec3(0.008, -0.009, 0.004)};
  std::vector<VectorStep> v;
  auto add_step = [&](std::int64_t t_s, std::uint8_t valid, Command cmd) {
    v.push_back(make_step(t_s * kSecond_ns, b, valid, cmd));
  };
  std::int64_t t = 0;
  for (int k = 0; k < 5; ++k) add_step(t++, kAllValid, Command::kNone);  // STABILIZE
  for (int k = 0; k < 7; ++k) add_step(t++, kOmegaValid | kAttitudeValid, Command::kNone);
  for (int k = 0; k < 7; ++k) add_step(t++, kAllValid, Command::kNone);  // recovery after 5
  add_step(t++, kAllValid, Command::kSafe);                              // commanded SAFE
  for (int k = 0; k < 5; ++k) add_step(t++, kAllValid, Command::kNone);
  for (int k = 0; k < 3; ++k) add_step(t++, kAttitudeValid | acs::target::kNavValid,
                                       Command::kNone);  // no rate: zero torque
  add_step(t - 1, kAllValid, Command::kNone);             // time not increasing
  add_step(t++, kAllValid, Command::kStabilize);
  for (int k = 0; k < 5; ++k) add_step(t++, kAllValid, Command::kNone);
  add_step(t++, kAllValid, Command::kNone);
  for (double& l : v.back().lambda_IB) l *= 1.5;  // not a unit quaternion: rejected
  for (int k = 0; k < 4; ++k) add_step(t++, kAllValid, Command::kNone);
  return v;
}

void print_doubles(const double* d, int n) {
  std::printf("{");
  for (int i = 0; i < n; ++i) std::printf("%s%a", i ? ", " : "", d[i]);
  std::printf("}");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::freopen(argv[1], "w", stdout) == nullptr) {
    std::perror(argv[1]);
    return 1;
  }
  struct Named {
    const char* name;
    ParamSet set;
    std::vector<VectorStep> steps;
  };
  std::vector<Named> cases = {
      {"stabilize_ground_station", ParamSet::kExample1, stabilize_case()},
      {"reorient_example2", ParamSet::kExample2, reorient_case()},
      {"safe_and_faults", ParamSet::kSafeLimited, safe_case()},
  };

  // Expected outputs: replay the recorded steps through a fresh controller per case.
  std::vector<VectorStep> all;
  std::vector<VectorCase> table;
  for (Named& nc : cases) {
    table.push_back(VectorCase{nc.name, nc.set, static_cast<std::uint16_t>(all.size()),
                               static_cast<std::uint16_t>(nc.steps.size())});
    Controller c;
    if (c.configure(acs::target::case_params(nc.set)).status != acs::Status::kOk) {
      std::fprintf(stderr, "gen_vectors: parameters of %s rejected\n", nc.name);
      return 1;
    }
    for (VectorStep& s : nc.steps) {
      (void)acs::target::apply_command(c, s.command);
      ControllerOutputs out;
      (void)c.step(acs::target::to_inputs(s), out);
      for (int i = 0; i < 3; ++i) {
        s.torque_B_Nm[i] = out.torque_B_Nm[i];
        s.torque_unlimited_B_Nm[i] = out.torque_unlimited_B_Nm[i];
      }
      s.psi_rad = out.psi_rad;
      s.mode = out.mode;
      s.status = out.status;
      s.out_flags = acs::target::out_flags(out);
      all.push_back(s);
    }
  }

  std::printf(
      "// Generated by tests/target/gen_vectors.cpp (host core) — do not edit; regenerate with\n"
      "// cmake --build <host build> --target regen_target_vectors. Included by\n"
      "// tests/target/vectors.hpp inside namespace acs::target. %zu steps.\n",
      all.size());
  std::printf("// {t_ns, omega_BI_B, lambda_IB, q_B_meas, r_G_m, v_G_m_s, valid, command,\n"
              "//  torque_B_Nm, torque_unlimited_B_Nm, psi_rad, mode, status, out_flags}\n");
  std::printf("inline constexpr VectorStep kVectorSteps[] = {\n");
  for (const VectorStep& s : all) {
    std::printf("    {%" PRId64 "LL, ", s.t_ns);
    print_doubles(s.omega_BI_B, 3);
    std::printf(", ");
    print_doubles(s.lambda_IB, 4);
    std::printf(", ");
    print_doubles(s.q_B_meas, 3);
    std::printf(", ");
    print_doubles(s.r_G_m, 3);
    std::printf(", ");
    print_doubles(s.v_G_m_s, 3);
    std::printf(",\n     %u, Command(%u), ", s.valid, static_cast<unsigned>(s.command));
    print_doubles(s.torque_B_Nm, 3);
    std::printf(", ");
    print_doubles(s.torque_unlimited_B_Nm, 3);
    std::printf(", %a, Mode(%u), Status(%u), %u},  // %s %s\n", s.psi_rad,
                static_cast<unsigned>(s.mode), static_cast<unsigned>(s.status), s.out_flags,
                acs::to_string(s.mode), acs::to_string(s.status));
  }
  std::printf("};\n\ninline constexpr VectorCase kVectorCases[] = {\n");
  for (const VectorCase& vc : table) {
    std::printf("    {\"%s\", ParamSet(%u), %u, %u},\n", vc.name,
                static_cast<unsigned>(vc.params), vc.first, vc.count);
  }
  std::printf("};\n");
  return 0;
}
