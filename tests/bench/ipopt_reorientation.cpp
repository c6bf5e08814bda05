// SPDX-License-Identifier: Apache-2.0
#include "ipopt_reorientation.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace acs::bench {

namespace {

using Ipopt::Index;
using Ipopt::Number;

using Mat7 = Eigen::Matrix<double, 7, 7>;
using Mat73 = Eigen::Matrix<double, 7, 3>;
using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

Mat3 cross_matrix(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// G(ω) with Λ ∘ (0, ω) = G(ω) Λ for Λ = (w, v):  (−v·ω, w ω + v × ω).
Mat4 g_matrix(const Vec3& w) {
  Mat4 g = Mat4::Zero();
  g.block<1, 3>(0, 1) = -w.transpose();
  g.block<3, 1>(1, 0) = w;
  g.block<3, 3>(1, 1) = -cross_matrix(w);
  return g;
}

// p(Λ) = Λ̃ ∘ q ∘ Λ for any Λ (homogeneous quadratic; ‖Λ‖² C_BI q): the body components.
Vec3 body_of(const Eigen::Vector4d& L, const Vec3& q) {
  const double w = L[0];
  const Vec3 v = L.tail<3>();
  return (w * w - v.dot(v)) * q + 2.0 * v.dot(q) * v - 2.0 * w * v.cross(q);
}

// Scaled dynamics f(x, u) with x = (Λ, ω̄), u = M̄.
struct Dynamics {
  Mat3 J;      // J̄
  Mat3 Jinv;
  Vec7 f(const Vec7& x, const Vec3& u) const {
    const Eigen::Vector4d L = x.head<4>();
    const Vec3 w = x.tail<3>();
    Vec7 d;
    d.head<4>() = 0.5 * g_matrix(w) * L;
    d.tail<3>() = Jinv * (u - w.cross(J * w));
    return d;
  }
  // ∂f/∂x (7×7) and ∂f/∂u (7×3).
  void jac(const Vec7& x, Mat7& A, Mat73& B) const {
    const Eigen::Vector4d L = x.head<4>();
    const Vec3 w = x.tail<3>();
    A.setZero();
    A.block<4, 4>(0, 0) = 0.5 * g_matrix(w);
    // ∂(½ G(ω) Λ)/∂ω_j = ½ G(e_j) Λ
    for (int j = 0; j < 3; ++j) {
      A.block<4, 1>(0, 4 + j) = 0.5 * g_matrix(Vec3::Unit(j)) * L;
    }
    A.block<3, 3>(4, 4) = -Jinv * (cross_matrix(w) * J - cross_matrix(J * w));
    B.setZero();
    B.block<3, 3>(4, 0) = Jinv;
  }
  // Hessian of λᵀ f(x) with respect to x (symmetric 7×7).
  Mat7 hess(const Vec7& lambda) const {
    Mat7 H = Mat7::Zero();
    const Eigen::Vector4d lq = lambda.head<4>();
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector4d c = 0.5 * g_matrix(Vec3::Unit(j)).transpose() * lq;
      H.block<4, 1>(0, 4 + j) = c;
      H.block<1, 4>(4 + j, 0) = c.transpose();
    }
    const Vec3 mu = Jinv * lambda.tail<3>();
    const Mat3 m = cross_matrix(mu);
    H.block<3, 3>(4, 4) = m * J - J * m;
    return H;
  }
};

class Transcription : public Ipopt::TNLP {
 public:
  Transcription(const ReorientationProblem& p, const SolveOptions& o, const Trajectory* guess)
      : p_(p), o_(o), guess_(guess) {
    N_ = o.intervals;
    T_ = p.t1_s - p.t0_s;
    h_ = 1.0 / N_;
    jref_ = p.J_B.trace() / 3.0;
    dyn_.J = p.J_B / jref_;
    dyn_.Jinv = dyn_.J.inverse();
    const Vec3 q1 = p.q_B_t1.normalized();
    b_[0] = q1.unitOrthogonal();
    b_[1] = q1.cross(b_[0]);
    x0_.head<4>() << p.lambda_IB_t0.w(), p.lambda_IB_t0.x(), p.lambda_IB_t0.y(),
        p.lambda_IB_t0.z();
    x0_.tail<3>() = p.omega_BI_B_t0 * T_;
  }

  int nodes() const { return N_ + 1; }
  Index xi(int k) const { return 7 * k; }
  Index ui(int k) const { return 7 * (N_ + 1) + 3 * k; }
  double weight(int k) const { return (k == 0 || k == N_) ? 0.5 * h_ : h_; }
  double energy_scale() const { return jref_ * jref_ / (T_ * T_ * T_); }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& style) override {
    n = 10 * (N_ + 1);
    m = 7 * N_ + 4;
    nnz_jac_g = 7 * 20 * N_ + 4 * 7;
    nnz_h_lag = 55 * (N_ + 1);
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -1e19;
      x_u[i] = 1e19;
    }
    for (int i = 0; i < 7; ++i) {  // the initial state is fixed
      x_l[i] = x_u[i] = x0_[i];
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = g_u[i] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) {
      return false;
    }
    const double us = T_ * T_ / jref_;
    for (int k = 0; k <= N_; ++k) {
      Vec7 xk = x0_;
      Vec3 uk = Vec3::Zero();
      if (guess_ != nullptr && !guess_->t_s.empty()) {
        const double t = p_.t0_s + k * h_ * T_;
        // The control step at or before t (the guess holds its torque over each step).
        const auto it = std::upper_bound(guess_->t_s.begin(), guess_->t_s.end(), t + 1e-9);
        const std::size_t j =
            static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - guess_->t_s.begin()) - 1));
        const Quat& l = guess_->lambda_IB[j];
        xk.head<4>() << l.w(), l.x(), l.y(), l.z();
        xk.tail<3>() = guess_->omega_BI_B[j] * T_;
        uk = guess_->torque_B_Nm[std::min(j, guess_->torque_B_Nm.size() - 1)] * us;
      }
      if (k == 0) {
        xk = x0_;
      }
      for (int i = 0; i < 7; ++i) x[xi(k) + i] = xk[i];
      for (int i = 0; i < 3; ++i) x[ui(k) + i] = uk[i];
    }
    return true;
  }

  Vec7 X(const Number* x, int k) const { return Eigen::Map<const Vec7>(x + xi(k)); }
  Vec3 U(const Number* x, int k) const { return Eigen::Map<const Vec3>(x + ui(k)); }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = 0.0;
    for (int k = 0; k <= N_; ++k) obj += weight(k) * U(x, k).squaredNorm();
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    std::fill(g, g + n, 0.0);
    for (int k = 0; k <= N_; ++k) {
      for (int i = 0; i < 3; ++i) g[ui(k) + i] = 2.0 * weight(k) * x[ui(k) + i];
    }
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    for (int k = 0; k < N_; ++k) {
      const Vec7 d = X(x, k + 1) - X(x, k) -
                     0.5 * h_ * (dyn_.f(X(x, k), U(x, k)) + dyn_.f(X(x, k + 1), U(x, k + 1)));
      for (int i = 0; i < 7; ++i) g[7 * k + i] = d[i];
    }
    const Vec7 xN = X(x, N_);
    const Vec3 qB = body_of(xN.head<4>(), p_.q_I);
    g[7 * N_ + 0] = b_[0].dot(qB);
    g[7 * N_ + 1] = b_[1].dot(qB);
    g[7 * N_ + 2] = b_[0].dot(xN.tail<3>());
    g[7 * N_ + 3] = b_[1].dot(xN.tail<3>());
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* iRow, Index* jCol,
                  Number* values) override {
    Index e = 0;
    if (values == nullptr) {
      for (int k = 0; k < N_; ++k) {
        const Index cols[4] = {xi(k), xi(k + 1), ui(k), ui(k + 1)};
        const int widths[4] = {7, 7, 3, 3};
        for (int r = 0; r < 7; ++r) {
          for (int b = 0; b < 4; ++b) {
            for (int c = 0; c < widths[b]; ++c) {
              iRow[e] = 7 * k + r;
              jCol[e] = cols[b] + c;
              ++e;
            }
          }
        }
      }
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 7; ++c) {
          iRow[e] = 7 * N_ + r;
          jCol[e] = xi(N_) + c;
          ++e;
        }
      }
      return e == nele;
    }
    Mat7 A0, A1;
    Mat73 B0, B1;
    for (int k = 0; k < N_; ++k) {
      dyn_.jac(X(x, k), A0, B0);
      dyn_.jac(X(x, k + 1), A1, B1);
      const Mat7 dx0 = -Mat7::Identity() - 0.5 * h_ * A0;
      const Mat7 dx1 = Mat7::Identity() - 0.5 * h_ * A1;
      const Mat73 du0 = -0.5 * h_ * B0;
      const Mat73 du1 = -0.5 * h_ * B1;
      for (int r = 0; r < 7; ++r) {
        for (int c = 0; c < 7; ++c) values[e++] = dx0(r, c);
        for (int c = 0; c < 7; ++c) values[e++] = dx1(r, c);
        for (int c = 0; c < 3; ++c) values[e++] = du0(r, c);
        for (int c = 0; c < 3; ++c) values[e++] = du1(r, c);
      }
    }
    const Vec7 xN = X(x, N_);
    for (int r = 0; r < 2; ++r) {
      const Eigen::Matrix<double, 1, 4> gl = terminal_grad(xN.head<4>(), b_[r]);
      for (int c = 0; c < 4; ++c) values[e++] = gl[c];
      for (int c = 0; c < 3; ++c) values[e++] = 0.0;
    }
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 4; ++c) values[e++] = 0.0;
      for (int c = 0; c < 3; ++c) values[e++] = b_[r][c];
    }
    return e == nele;
  }

  // ∂(b · p(Λ))/∂Λ.
  Eigen::Matrix<double, 1, 4> terminal_grad(const Eigen::Vector4d& L, const Vec3& b) const {
    const Vec3& q = p_.q_I;
    const double w = L[0];
    const Vec3 v = L.tail<3>();
    const Vec3 qxb = q.cross(b);
    Eigen::Matrix<double, 1, 4> g;
    g[0] = 2.0 * w * b.dot(q) - 2.0 * v.dot(qxb);
    g.tail<3>() = (-2.0 * b.dot(q) * v + 2.0 * v.dot(b) * q + 2.0 * v.dot(q) * b - 2.0 * w * qxb)
                      .transpose();
    return g;
  }
  // ∂²(b · p(Λ))/∂Λ² (constant).
  Mat4 terminal_hess(const Vec3& b) const {
    const Vec3& q = p_.q_I;
    Mat4 H;
    H(0, 0) = 2.0 * b.dot(q);
    H.block<3, 1>(1, 0) = -2.0 * q.cross(b);
    H.block<1, 3>(0, 1) = -2.0 * q.cross(b).transpose();
    H.block<3, 3>(1, 1) = -2.0 * b.dot(q) * Mat3::Identity() + 2.0 * (q * b.transpose() + b * q.transpose());
    return H;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* iRow, Index* jCol, Number* values) override {
    Index e = 0;
    if (values == nullptr) {
      for (int k = 0; k <= N_; ++k) {
        Index idx[10];
        for (int i = 0; i < 7; ++i) idx[i] = xi(k) + i;
        for (int i = 0; i < 3; ++i) idx[7 + i] = ui(k) + i;
        for (int a = 0; a < 10; ++a) {
          for (int b = 0; b <= a; ++b) {
            iRow[e] = idx[a];
            jCol[e] = idx[b];
            ++e;
          }
        }
      }
      return e == nele;
    }
    for (int k = 0; k <= N_; ++k) {
      Eigen::Matrix<double, 10, 10> H = Eigen::Matrix<double, 10, 10>::Zero();
      // Defects k−1 (x_k is its right end) and k (left end): −h/2 λᵀ ∇² f(x_k).
      Vec7 lam = Vec7::Zero();
      if (k > 0) lam += Eigen::Map<const Vec7>(lambda + 7 * (k - 1));
      if (k < N_) lam += Eigen::Map<const Vec7>(lambda + 7 * k);
      H.block<7, 7>(0, 0) = -0.5 * h_ * dyn_.hess(lam);
      (void)x;
      if (k == N_) {
        H.block<4, 4>(0, 0) += lambda[7 * N_ + 0] * terminal_hess(b_[0]) +
                               lambda[7 * N_ + 1] * terminal_hess(b_[1]);
      }
      for (int i = 0; i < 3; ++i) H(7 + i, 7 + i) = obj_factor * 2.0 * weight(k);
      for (int a = 0; a < 10; ++a) {
        for (int b = 0; b <= a; ++b) values[e++] = H(a, b);
      }
    }
    return e == nele;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*,
                         const Number*, Index m, const Number* g, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    sol_.traj = Trajectory{};
    const double us = jref_ / (T_ * T_);
    for (int k = 0; k <= N_; ++k) {
      const Vec7 xk = X(x, k);
      sol_.traj.t_s.push_back(p_.t0_s + k * h_ * T_);
      sol_.traj.lambda_IB.emplace_back(xk[0], xk[1], xk[2], xk[3]);
      sol_.traj.omega_BI_B.push_back(xk.tail<3>() / T_);
      sol_.traj.torque_B_Nm.push_back(U(x, k) * us);
    }
    sol_.energy = obj * energy_scale();
    sol_.max_defect = 0.0;
    for (Index i = 0; i < m; ++i) sol_.max_defect = std::max(sol_.max_defect, std::fabs(g[i]));
  }

  NumericalSolution sol_;

 private:
  ReorientationProblem p_;
  SolveOptions o_;
  const Trajectory* guess_;
  int N_ = 0;
  double T_ = 1.0, h_ = 1.0, jref_ = 1.0;
  Dynamics dyn_;
  Vec3 b_[2];
  Vec7 x0_;
};

Quat qdot(const Quat& q, const Vec3& w) {
  const Quat p = q * Quat(0.0, w.x(), w.y(), w.z());
  return Quat(0.5 * p.w(), 0.5 * p.x(), 0.5 * p.y(), 0.5 * p.z());
}
Quat axpy(const Quat& q, double h, const Quat& d) {
  return Quat(q.w() + h * d.w(), q.x() + h * d.x(), q.y() + h * d.y(), q.z() + h * d.z());
}

// One RK4 step of Λ̇ = ½ Λ ∘ ω, J ω̇ = M(t) − ω × J ω.
template <class TorqueFn>
void rk4(Quat& l, Vec3& w, double t, double h, const Mat3& J, const Mat3& Jinv, TorqueFn M) {
  const auto wd = [&](double tt, const Vec3& ww) { return Vec3(Jinv * (M(tt) - ww.cross(J * ww))); };
  const Quat l1 = qdot(l, w);
  const Vec3 w1 = wd(t, w);
  const Quat l2 = qdot(axpy(l, 0.5 * h, l1), w + 0.5 * h * w1);
  const Vec3 w2 = wd(t + 0.5 * h, w + 0.5 * h * w1);
  const Quat l3 = qdot(axpy(l, 0.5 * h, l2), w + 0.5 * h * w2);
  const Vec3 w3 = wd(t + 0.5 * h, w + 0.5 * h * w2);
  const Quat l4 = qdot(axpy(l, h, l3), w + h * w3);
  const Vec3 w4 = wd(t + h, w + h * w3);
  l = Quat(l.w() + h / 6 * (l1.w() + 2 * l2.w() + 2 * l3.w() + l4.w()),
           l.x() + h / 6 * (l1.x() + 2 * l2.x() + 2 * l3.x() + l4.x()),
           l.y() + h / 6 * (l1.y() + 2 * l2.y() + 2 * l3.y() + l4.y()),
           l.z() + h / 6 * (l1.z() + 2 * l2.z() + 2 * l3.z() + l4.z()));
  w += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
}

Vec3 body(const Quat& lambda_IB, const Vec3& v_I) {
  return lambda_IB.normalized().conjugate() * v_I;
}

}  // namespace

double angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

ReorientationProblem example2_problem() {
  ReorientationProblem p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.lambda_IB_t0 = Quat(0.670900566645541, -0.077273729904976, -0.1628015368791540,
                        -0.719316939833235);
  p.omega_BI_B_t0 = Vec3(1.108598978208606e-04, 3.469801969386847e-05, 5.376846887041923e-06);
  p.q_I = Vec3(0.724255717071777, -0.132451352304696, -0.676690694159084);
  p.q_B_t1 = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.t0_s = 0.0;
  p.t1_s = 1000.0;
  return p;
}

AnalyticRun fly_analytic(const ReorientationProblem& p, const ControllerParams& params,
                         double period_s) {
  Controller c;
  if (c.configure(params).status != Status::kOk) {
    throw std::runtime_error("fly_analytic: controller refused the parameters");
  }
  if (c.request_reorient(p.t1_s, p.q_B_t1, Vec3::Zero()) != Status::kOk) {
    throw std::runtime_error("fly_analytic: REORIENT refused");
  }
  const Mat3 Jinv = p.J_B.inverse();
  AnalyticRun r;
  Quat l = p.lambda_IB_t0.normalized();
  Vec3 w = p.omega_BI_B_t0;
  const long steps = std::lround((p.t1_s - p.t0_s) / period_s);
  for (long k = 0; k < steps; ++k) {
    const double t = p.t0_s + static_cast<double>(k) * period_s;
    ControllerInputs in;
    in.t_ns = std::llround(t * 1e9);
    in.lambda_IB = l;
    in.omega_BI_B = w;
    in.omega_valid = in.attitude_valid = true;
    ControllerOutputs out;
    const Status st = c.step(in, out);
    if (!is_ok(st) || out.mode != Mode::kReorient) {
      throw std::runtime_error(std::string("fly_analytic: step status ") + to_string(st));
    }
    const Vec3 M = out.torque_B_Nm;
    r.traj.t_s.push_back(t);
    r.traj.lambda_IB.push_back(l);
    r.traj.omega_BI_B.push_back(w);
    r.traj.torque_B_Nm.push_back(M);
    r.plan_energy += M.squaredNorm() * period_s;
    r.max_torque_Nm = std::max(r.max_torque_Nm, M.cwiseAbs().maxCoeff());
    for (int s = 0; s < 2; ++s) {
      rk4(l, w, t + 0.5 * s * period_s, 0.5 * period_s, p.J_B, Jinv, [&](double) { return M; });
    }
    l.normalize();
  }
  r.traj.t_s.push_back(p.t1_s);
  r.traj.lambda_IB.push_back(l);
  r.traj.omega_BI_B.push_back(w);
  r.traj.torque_B_Nm.push_back(r.traj.torque_B_Nm.back());
  const Vec3 qB = body(l, p.q_I);
  r.terminal_error_rad = angle(qB, p.q_B_t1.normalized());
  r.terminal_rate = w.cross(qB).norm();
  return r;
}

NumericalSolution solve_numerical(const ReorientationProblem& p, const SolveOptions& o) {
  Trajectory guess;
  if (o.warm_start) {
    ControllerParams cp;
    cp.J_B = p.J_B;
    cp.e_B = p.q_B_t1.normalized();
    cp.guidance.kind = GuidanceKind::kInertialDirection;
    cp.guidance.q_I = p.q_I.normalized();
    cp.tracking.k1 = Vec3::Constant(3.6e-3);
    cp.tracking.k2 = Vec3::Constant(1.2e-1);
    cp.torque_limit_B_Nm = Vec3::Constant(2.0);
    guess = fly_analytic(p, cp, 0.1).traj;
  }
  Ipopt::SmartPtr<Transcription> nlp = new Transcription(p, o, o.warm_start ? &guess : nullptr);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", o.tol);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-12);
  app->Options()->SetIntegerValue("max_iter", o.max_iter);
  app->Options()->SetStringValue("hessian_approximation",
                                 o.exact_hessian ? "exact" : "limited-memory");
  if (o.warm_start) {
    app->Options()->SetStringValue("mu_strategy", "adaptive");
  }
  if (o.derivative_test) {
    app->Options()->SetStringValue("derivative_test", "second-order");
    app->Options()->SetNumericValue("derivative_test_tol", 1e-5);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("IPOPT initialization failed");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  const auto t1 = std::chrono::steady_clock::now();
  NumericalSolution s = nlp->sol_;
  s.solve_s = std::chrono::duration<double>(t1 - t0).count();
  s.status = static_cast<int>(status);
  s.ok = status == Ipopt::Solve_Succeeded;
  s.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : -1;
  return s;
}

Replay replay_rk4(const ReorientationProblem& p, const Trajectory& tr, int substeps) {
  const Mat3 Jinv = p.J_B.inverse();
  Replay r;
  Quat l = p.lambda_IB_t0.normalized();
  Vec3 w = p.omega_BI_B_t0;
  const std::size_t n = tr.t_s.size();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double ta = tr.t_s[k], tb = tr.t_s[k + 1];
    const Vec3 Ma = tr.torque_B_Nm[k], Mb = tr.torque_B_Nm[k + 1];
    const auto M = [&](double t) { return Vec3(Ma + (Mb - Ma) * ((t - ta) / (tb - ta))); };
    const double h = (tb - ta) / substeps;
    for (int s = 0; s < substeps; ++s) {
      rk4(l, w, ta + s * h, h, p.J_B, Jinv, M);
    }
    r.energy += (tb - ta) * (Ma.squaredNorm() + Ma.dot(Mb) + Mb.squaredNorm()) / 3.0;
    const Quat sol = tr.lambda_IB[k + 1].normalized();
    const Quat d = sol.conjugate() * l.normalized();
    r.max_attitude_err_rad = std::max(r.max_attitude_err_rad, 2.0 * std::asin(std::min(1.0, d.vec().norm())));
    r.max_rate_err = std::max(r.max_rate_err, (w - tr.omega_BI_B[k + 1]).norm());
  }
  const Vec3 qB = body(l, p.q_I);
  r.terminal_error_rad = angle(qB, p.q_B_t1.normalized());
  r.terminal_rate = w.cross(qB).norm();
  return r;
}

}  // namespace acs::bench
