// SPDX-License-Identifier: Apache-2.0
#include "campaign.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <thread>

#include "acs/guidance.hpp"
#include "acs/version.hpp"
#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/simulation.hpp"

namespace acs::sim::app {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The pass kind draws its orbit, station and epoch from a stream of its own, so that the
// other dispersions of a case do not depend on how often its geometry was redrawn.
constexpr std::uint64_t kPassStream = 0x5041535345535F31ull;  // "PASSES_1"

Vec3 random_unit(std::mt19937_64& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v(n(g), n(g), n(g));
    const double len = v.norm();
    if (len > 1e-6) {
      return v / len;
    }
  }
}

// Uniform on SO(3) (Shoemake), scalar first in Eigen's (w, x, y, z).
Quat random_attitude(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(g), u2 = u(g), u3 = u(g);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Quat(b * std::cos(2 * kPi * u3), a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2),
              b * std::sin(2 * kPi * u3));
}

bool has_reorient(const ScenarioSpec& s) {
  return std::any_of(s.sim.commands.begin(), s.sim.commands.end(), [](const TimedCommand& c) {
    return c.kind == TimedCommand::Kind::kReorient;
  });
}

// One visible window of a pass case, from the step records (Summary::Pass has the rest).
struct PassTrack {
  double psi_at_aos_deg = 0.0;
  std::uint64_t visible_steps = 0;
  std::uint64_t saturated_steps = 0;   // the controller's command saturated (scaled down)
  double first_saturated_s = -1.0;     // the first of them; −1: none
};

struct CaseResult {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;
  bool ran = false;
  std::string error;
  Summary summary{};
  std::uint64_t plans_refused = 0;
  bool excluded = false;
  std::string excluded_why;
  bool success = false;
  double score = 0.0;  // worst-case ordering: larger is worse
  // Pass kind.
  CaseDraw draw{};
  double duration_s = 0.0;
  std::vector<PassTrack> tracks;       // one per Summary::passes entry, same order
  double on_target_s = -1.0;           // Ψ <= threshold from then until the first AOS; −1: not at AOS
  double acquired_s = -1.0;            // first step with Ψ <= threshold before the first AOS; −1: none
  double psi_min_before_aos_deg = std::numeric_limits<double>::infinity();
  int first_pass = -1;                 // index of the first complete pass (aos and los in the run)
  int failed_pass = -1;                // the first complete pass with worst Ψ above the threshold
  double worst_psi_deg = 0.0;          // over the complete passes
  std::string fail_class;
};

std::string fmt_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string fmt_exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string fmt_f(double v, int digits) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

double wrap_2pi(double a) {
  double w = std::fmod(a, 2.0 * kPi);
  if (w < 0.0) {
    w += 2.0 * kPi;
  }
  return w >= 2.0 * kPi ? 0.0 : w;
}

// Today's dispersions (perturb_case) from generator g, in today's order: attitude and rate,
// the target (when `draw_target`), the truth inertia, the sensor noise, the torque limit.
bool apply_dispersions(const ScenarioSpec& base, const CampaignRanges& r, std::mt19937_64& g,
                       bool draw_target, ScenarioSpec& out, std::string* error, CaseDraw& draw) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double lo, double hi) { return lo + (hi - lo) * u(g); };
  SimulationConfig& sim = out.sim;
  ControllerParams& ctl = out.task.controller;

  if (r.randomize_attitude) {
    sim.initial.lambda_IB = random_attitude(g);
    sim.initial.omega_BI_B = random_unit(g) * U(0.0, r.rate_max_rad_s);
  }
  draw.rate_rad_s = sim.initial.omega_BI_B.norm();
  if (draw_target && r.randomize_target) {
    if (sim.target.kind == TargetSpec::Kind::kGroundStation) {
      const double s = std::sin(r.station_lat_max_deg * kDeg);
      sim.target.lat_rad = std::asin(U(-s, s));
      sim.target.lon_rad = U(-kPi, kPi);
      ctl.guidance.station_lat_rad = sim.target.lat_rad;
      ctl.guidance.station_lon_rad = sim.target.lon_rad;
    } else {
      sim.target.q_I = random_unit(g);
      ctl.guidance.q_I = sim.target.q_I;
    }
  }
  // Truth inertia (the controller keeps its nominal model): moments and products, redrawn
  // until physical (positive definite, triangle inequality: the plant checks).
  const Mat3 J0 = base.sim.plant.J_B;
  const double mean = J0.trace() / 3.0;
  bool inertia_ok = false;
  for (int attempt = 0; attempt < 20 && !inertia_ok; ++attempt) {
    Mat3 J = J0;
    for (int i = 0; i < 3; ++i) {
      J(i, i) = J0(i, i) * U(1.0 - r.inertia_spread, 1.0 + r.inertia_spread);
    }
    for (int i = 0; i < 3; ++i) {
      for (int k = i + 1; k < 3; ++k) {
        J(i, k) = J(k, i) = J0(i, k) + U(-r.inertia_products, r.inertia_products) * mean;
      }
    }
    Plant probe;
    PlantConfig pc = sim.plant;
    pc.J_B = J;
    if (probe.configure(pc, sim.initial, nullptr)) {
      sim.plant.J_B = J;
      inertia_ok = true;
    }
  }
  if (!inertia_ok) {
    if (error != nullptr) *error = "no physical truth inertia found in 20 draws";
    return false;
  }
  const double ns = U(0.0, r.noise_scale_max);
  draw.noise_scale = ns;
  SensorConfig& sc = sim.sensors;
  sc.gyro.noise_sigma_rad_s *= ns;
  sc.gyro.bias_walk_sigma_rad_s_sqrt_s *= ns;
  sc.star_tracker.noise_sigma_rad *= ns;
  sc.direction.noise_sigma_rad *= ns;
  sc.navigation.position_sigma_m *= ns;
  sc.navigation.velocity_sigma_m_s *= ns;
  const double ts = U(r.torque_scale_min, r.torque_scale_max);
  draw.torque_scale = ts;
  ctl.torque_limit_B_Nm *= ts;
  if (!default_torque_limit(sim.actuator)) {  // a scenario's own actuator scales with it
    sim.actuator.torque_limit_Nm *= ts;
  }
  return true;
}

bool controller_valid(const ControllerParams& ctl, std::string* error) {
  const ValidationResult v = validate(ctl);
  if (v.status != Status::kOk) {
    if (error != nullptr) *error = std::string("perturbed controller parameters rejected: ") + v.field;
    return false;
  }
  return true;
}

// ------------------------------------------------------------------------------------------
// Pass pre-screen: the truth orbit model (the plant, J2 when the scenario has it) propagated
// with the attitude at rest (the orbit does not depend on it), the elevation of the spacecraft
// above the station's geodetic horizon sampled every kScreenStepS and its edges bisected.

struct Screen {
  bool found = false;
  double aos_s = 0.0;     // since the draw epoch
  double los_s = 0.0;
  double max_elevation_deg = -90.0;
  PlantState start{};     // the orbit at aos_s − pre_aos_s
  double start_theta_rad = 0.0;
};

class ElevationProbe {
 public:
  ElevationProbe(const TargetSpec& st)
      : s_G_(acs::geodetic_to_ecef(st.lat_rad, st.lon_rad, st.height_m)),
        up_G_(acs::geodetic_up(st.lat_rad, st.lon_rad)),
        mask_rad_(st.elevation_mask_rad) {}
  double elevation_rad(const Plant& p) const {
    const Vec3 d = p.r_G() - s_G_;
    return std::asin(std::clamp(up_G_.dot(d) / d.norm(), -1.0, 1.0));
  }
  bool visible(const Plant& p) const { return elevation_rad(p) >= mask_rad_; }

 private:
  Vec3 s_G_, up_G_;
  double mask_rad_;
};

// The time in (0, step] after `from` at which visibility becomes `becomes` (bisection):
// returns the first sampled time with the new state (AOS) or the last with the old one (LOS).
double refine_edge(const Plant& from, double step, bool becomes, const ElevationProbe& e,
                   bool want_new_side) {
  double lo = 0.0;   // old state
  double hi = step;  // new state
  const Vec3 zero = Vec3::Zero();
  while (hi - lo > kScreenTolS) {
    const double mid = 0.5 * (lo + hi);
    Plant q = from;
    q.propagate(mid, zero);
    if (e.visible(q) == becomes) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return want_new_side ? hi : lo;
}

// The first pass whose AOS is at least pre_aos_s after the draw epoch with no visibility in
// the pre_aos_s before it, within pre_aos_s + search_s. Throws nothing the plant does not.
bool screen_first_pass(const PlantConfig& pc, const PlantState& s0, const TargetSpec& st,
                       const PassRanges& pr, Screen& out, std::string* error) {
  out = Screen{};
  Plant p;
  std::string why;
  if (!p.configure(pc, s0, &why)) {
    if (error != nullptr) *error = "pre-screen plant: " + why;
    return false;
  }
  const ElevationProbe e(st);
  const Vec3 zero = Vec3::Zero();
  const double h = kScreenStepS;
  const std::size_t keep = static_cast<std::size_t>(std::ceil(pr.pre_aos_s / h)) + 2;
  std::deque<Plant> hist;  // grid states covering at least pre_aos_s before the current one
  double last_visible = -std::numeric_limits<double>::infinity();
  bool was_visible = e.visible(p);
  if (was_visible) {
    last_visible = 0.0;
  }
  const double end = pr.pre_aos_s + pr.search_s;
  while (p.state().t_s < end) {
    hist.push_back(p);
    if (hist.size() > keep) {
      hist.pop_front();
    }
    const Plant& prev = hist.back();
    p.propagate(h, zero);
    const bool vis = e.visible(p);
    if (vis && !was_visible) {
      const double aos = prev.state().t_s + refine_edge(prev, h, true, e, true);
      const double start = aos - pr.pre_aos_s;
      if (start >= 0.0 && last_visible + h < start) {
        // The run's initial orbit: the grid state at or before `start`, propagated to it.
        std::size_t j = hist.size();
        while (j > 0 && hist[j - 1].state().t_s > start) {
          --j;
        }
        Plant q = hist[j > 0 ? j - 1 : 0];
        q.propagate(std::max(0.0, start - q.state().t_s), zero);
        out.start = q.state();
        out.start_theta_rad = q.theta_rad();
        out.aos_s = aos;
        // LOS: on along the pass (a LEO pass lasts minutes; bounded at 6 h).
        Plant a = p;
        double max_el = e.elevation_rad(a);
        for (;;) {
          if (a.state().t_s > aos + 21600.0) {
            if (error != nullptr) *error = "pre-screen: a pass longer than 6 h (not a LEO pass)";
            return false;
          }
          Plant b = a;
          b.propagate(h, zero);
          const double el = e.elevation_rad(b);
          if (!e.visible(b)) {
            out.los_s = a.state().t_s + refine_edge(a, h, false, e, false);
            break;
          }
          max_el = std::max(max_el, el);
          a = b;
        }
        out.max_elevation_deg = max_el / kDeg;
        out.found = true;
        return true;
      }
    }
    if (vis) {
      last_visible = p.state().t_s;
    }
    was_visible = vis;
  }
  return true;  // no pass: out.found = false
}

}  // namespace

const char* to_string(CampaignKind k) {
  return k == CampaignKind::kPasses ? "passes" : "stabilize";
}

bool parse_campaign_kind(const std::string& s, CampaignKind& out) {
  if (s == "stabilize") {
    out = CampaignKind::kStabilize;
    return true;
  }
  if (s == "passes") {
    out = CampaignKind::kPasses;
    return true;
  }
  return false;
}

bool CampaignRanges::validate(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) {
      *error = m;
    }
    return false;
  };
  auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(rate_max_rad_s, 0.0, 1.0)) return fail("--campaign-rate-max: must be 0..1 rad/s");
  if (bad(inertia_spread, 0.0, 0.3)) return fail("--campaign-inertia-spread: must be 0..0.3");
  if (bad(inertia_products, 0.0, 0.1)) return fail("--campaign-inertia-products: must be 0..0.1");
  if (bad(noise_scale_max, 0.0, 10.0)) return fail("--campaign-noise-scale: must be 0..10");
  if (bad(torque_scale_min, 0.01, 100.0) || bad(torque_scale_max, torque_scale_min, 100.0))
    return fail("--campaign-torque-scale: needs 0.01 <= min <= max <= 100");
  if (bad(station_lat_max_deg, 0.0, 90.0)) return fail("--campaign-lat-max: must be 0..90 deg");
  if (bad(antipodal_cone_deg, 0.0, 90.0)) return fail("--campaign-antipodal-cone: must be 0..90 deg");
  return true;
}

bool PassRanges::validate(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) {
      *error = m;
    }
    return false;
  };
  auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(altitude_min_km, 100.0, 40000.0) || bad(altitude_max_km, altitude_min_km, 40000.0))
    return fail("--campaign-altitude-min-km/--campaign-altitude-max-km: needs 100 <= min <= max "
                "<= 40000 km (got " + fmt_g(altitude_min_km) + ", " + fmt_g(altitude_max_km) + ")");
  if (bad(eccentricity_max, 0.0, 0.1))
    return fail("--campaign-eccentricity-max: must be 0..0.1 (near-circular orbits), got " +
                fmt_g(eccentricity_max));
  if (bad(inclination_min_deg, 0.0, 180.0) || bad(inclination_max_deg, inclination_min_deg, 180.0))
    return fail("--campaign-inclination-min-deg/--campaign-inclination-max-deg: needs 0 <= min <= "
                "max <= 180 deg (got " + fmt_g(inclination_min_deg) + ", " +
                fmt_g(inclination_max_deg) + ")");
  if (bad(pre_aos_s, 10.0, 10800.0))
    return fail("--campaign-pre-aos-s: must be 10..10800 s (the run starts this long before "
                "AOS), got " + fmt_g(pre_aos_s));
  if (bad(post_los_s, 1.0, 3600.0))
    return fail("--campaign-post-los-s: must be 1..3600 s (the run ends this long after LOS), got " +
                fmt_g(post_los_s));
  if (bad(search_s, 3600.0, 864000.0))
    return fail("--campaign-pass-search-s: must be 3600..864000 s (1 h to 10 days), got " +
                fmt_g(search_s));
  return true;
}

std::uint64_t case_seed(std::uint64_t campaign_seed, std::uint64_t k) {
  return splitmix64(splitmix64(campaign_seed) ^ (k + 1));
}

bool perturb_case(const ScenarioSpec& base, const CampaignRanges& r, std::uint64_t seed,
                  ScenarioSpec& out, std::string* error, CaseDraw* draw) {
  out = base;
  std::mt19937_64 g(seed);
  CaseDraw d;
  if (!apply_dispersions(base, r, g, true, out, error, d)) {
    return false;
  }
  out.sim.seed = seed;
  if (draw != nullptr) {
    *draw = d;
  }
  return controller_valid(out.task.controller, error);
}

bool check_pass_base(const ScenarioSpec& base, const PassRanges& p, std::string* error) {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) {
      *error = m;
    }
    return false;
  };
  const std::string who = "--campaign-kind passes: " + base.path + ": ";
  if (base.sim.target.kind != TargetSpec::Kind::kGroundStation) {
    return fail(who + "the target is an inertial direction; a pass campaign needs [target] kind "
                      "= \"ground_station\" (passes are seen from a station)");
  }
  const ControllerParams& ctl = base.task.controller;
  if (ctl.guidance.kind != acs::GuidanceKind::kGroundStation) {
    return fail(who + "the controller (" + base.controller_config_path +
                ") has guidance.kind = inertial_direction; a pass campaign needs it to point at "
                "the ground station");
  }
  if (!base.sim.commands.empty()) {
    return fail(who + "the scenario has " + std::to_string(base.sim.commands.size()) +
                " [[command]] entries; their times mean nothing once each case's start is moved "
                "to its pass (use a scenario without commands)");
  }
  const double re = base.sim.plant.earth_radius_m;
  const double rp = (re + p.altitude_min_km * 1e3) * (1.0 - p.eccentricity_max);
  const double ra = (re + p.altitude_max_km * 1e3) * (1.0 + p.eccentricity_max);
  if (!(rp > ctl.min_orbit_radius_m) || !(ra < ctl.max_orbit_radius_m)) {
    return fail(who + "orbit radii " + fmt_g(rp) + ".." + fmt_g(ra) +
                " m of the drawn altitudes are outside the controller's validation range " +
                fmt_g(ctl.min_orbit_radius_m) + ".." + fmt_g(ctl.max_orbit_radius_m) + " m (" +
                base.controller_config_path + ")");
  }
  return true;
}

bool perturb_pass_case(const ScenarioSpec& base, const CampaignRanges& r, const PassRanges& p,
                       std::uint64_t seed, ScenarioSpec& out, std::string* error,
                       CaseDraw* draw) {
  if (!check_pass_base(base, p, error)) {
    return false;
  }
  out = base;
  CaseDraw d;
  std::mt19937_64 g(seed);
  if (!apply_dispersions(base, r, g, false, out, error, d)) {
    return false;
  }
  SimulationConfig& sim = out.sim;
  ControllerParams& ctl = out.task.controller;
  std::mt19937_64 gg(splitmix64(seed ^ kPassStream));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double lo, double hi) { return lo + (hi - lo) * u(gg); };
  const double re = base.sim.plant.earth_radius_m;
  Screen sc;
  for (std::uint32_t attempt = 0;; ++attempt) {
    if (attempt > kMaxPassRedraws) {
      if (error != nullptr) {
        *error = "no pass above the mask within " + fmt_g(p.search_s) + " s in " +
                 std::to_string(kMaxPassRedraws + 1) +
                 " draws of orbit, station and epoch (can the drawn orbits see the station?)";
      }
      return false;
    }
    KeplerElements el;
    d.altitude_km = U(p.altitude_min_km, p.altitude_max_km);
    el.a_m = re + d.altitude_km * 1e3;
    el.e = U(0.0, p.eccentricity_max);
    el.i_rad = U(p.inclination_min_deg, p.inclination_max_deg) * kDeg;
    el.raan_rad = U(0.0, 2.0 * kPi);
    el.argp_rad = U(0.0, 2.0 * kPi);
    el.mean_anomaly_rad = U(0.0, 2.0 * kPi);
    TargetSpec st = base.sim.target;
    if (r.randomize_target) {
      const double s = std::sin(r.station_lat_max_deg * kDeg);
      st.lat_rad = std::asin(U(-s, s));
      st.lon_rad = U(-kPi, kPi);
    }
    const double theta0 = U(0.0, 2.0 * kPi);
    PlantConfig pc = base.sim.plant;
    pc.theta0_rad = theta0;
    PlantState s0;
    s0.t_s = 0.0;
    kepler_to_cartesian(el, pc.mu, s0.r_I_m, s0.v_I_m_s);
    if (!screen_first_pass(pc, s0, st, p, sc, error)) {
      return false;
    }
    if (sc.found) {
      d.redraws = attempt;
      d.orbit = el;
      d.theta0_draw_rad = theta0;
      d.station_lat_deg = st.lat_rad / kDeg;
      d.station_lon_deg = st.lon_rad / kDeg;
      sim.target = st;
      break;
    }
  }
  // The station, in the truth and in the controller's guidance.
  ctl.guidance.station_lat_rad = sim.target.lat_rad;
  ctl.guidance.station_lon_rad = sim.target.lon_rad;
  ctl.guidance.station_height_m = sim.target.height_m;
  // The epoch moved to pre_aos_s before AOS: the orbit starts at its state then, θ0 the Earth
  // angle then, identically in the truth and in the controller.
  d.start_offset_s = sc.start.t_s;
  d.theta0_rad = wrap_2pi(sc.start_theta_rad);
  sim.initial.t_s = 0.0;
  sim.initial.r_I_m = sc.start.r_I_m;
  sim.initial.v_I_m_s = sc.start.v_I_m_s;
  sim.plant.theta0_rad = d.theta0_rad;
  ctl.guidance.earth.theta0_rad = d.theta0_rad;
  d.predicted_aos_s = sc.aos_s - sc.start.t_s;
  d.predicted_los_s = sc.los_s - sc.start.t_s;
  d.predicted_max_elevation_deg = sc.max_elevation_deg;
  sim.duration_s = d.predicted_los_s + p.post_los_s;
  sim.seed = seed;
  if (draw != nullptr) {
    *draw = d;
  }
  return controller_valid(ctl, error);
}

std::string rerun_command(const ScenarioSpec& base, const CampaignOptions& opt, std::uint64_t seed) {
  std::string c = "acs_sim --scenario " + base.path;
  if (opt.kind != CampaignKind::kStabilize) {
    c += std::string(" --campaign-kind ") + to_string(opt.kind);
  }
  c += " --case-seed " + std::to_string(seed);
  auto num = [&c](const char* name, double v, double def) {
    if (v != def) {
      c += std::string(" ") + name + " " + fmt_exact(v);
    }
  };
  const CampaignRanges R0{};
  const CampaignRanges& R = opt.ranges;
  if (opt.kind == CampaignKind::kStabilize && opt.duration_override_s > 0.0) {
    c += " --duration " + fmt_exact(opt.duration_override_s);
  }
  num("--campaign-rate-max", R.rate_max_rad_s, R0.rate_max_rad_s);
  num("--campaign-inertia-spread", R.inertia_spread, R0.inertia_spread);
  num("--campaign-inertia-products", R.inertia_products, R0.inertia_products);
  num("--campaign-noise-scale", R.noise_scale_max, R0.noise_scale_max);
  num("--campaign-torque-scale-min", R.torque_scale_min, R0.torque_scale_min);
  num("--campaign-torque-scale-max", R.torque_scale_max, R0.torque_scale_max);
  num("--campaign-lat-max", R.station_lat_max_deg, R0.station_lat_max_deg);
  if (opt.kind == CampaignKind::kPasses) {
    const PassRanges P0{};
    const PassRanges& P = opt.pass;
    num("--campaign-altitude-min-km", P.altitude_min_km, P0.altitude_min_km);
    num("--campaign-altitude-max-km", P.altitude_max_km, P0.altitude_max_km);
    num("--campaign-eccentricity-max", P.eccentricity_max, P0.eccentricity_max);
    num("--campaign-inclination-min-deg", P.inclination_min_deg, P0.inclination_min_deg);
    num("--campaign-inclination-max-deg", P.inclination_max_deg, P0.inclination_max_deg);
    num("--campaign-pre-aos-s", P.pre_aos_s, P0.pre_aos_s);
    num("--campaign-post-los-s", P.post_los_s, P0.post_los_s);
    num("--campaign-pass-search-s", P.search_s, P0.search_s);
  }
  if (!R.randomize_attitude) {
    c += " --campaign-fixed-attitude";
  }
  if (!R.randomize_target) {
    c += " --campaign-fixed-target";
  }
  return c;
}

namespace {

using json = nlohmann::ordered_json;

double percentile(const std::vector<double>& sorted, double p) {
  return sorted.empty()
             ? 0.0
             : sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
}

// The figures of a classified campaign.
struct Tally {
  bool reorient = false;
  double deadline_s = 0.0;
  unsigned jobs = 1;
  double wall_s = 0.0;
  std::uint64_t counted = 0, passed = 0, excluded = 0, errors = 0;
  std::vector<double> settle;                 // sorted
  std::vector<const CaseResult*> worst_first;
  double rate() const {
    return counted > 0 ? static_cast<double>(passed) / static_cast<double>(counted) : 0.0;
  }
  double pct(double p) const { return percentile(settle, p); }
  double settle_max() const { return settle.empty() ? 0.0 : settle.back(); }
};

// One case, in process, under the campaign's wall-clock deadline.
void run_case(const ScenarioSpec& base, const CampaignOptions& opt, std::uint64_t k,
              std::chrono::steady_clock::time_point wall_deadline, CaseResult& cr) {
  cr.index = k;
  cr.seed = case_seed(opt.seed, k);
  if (std::chrono::steady_clock::now() > wall_deadline) {
    cr.error = "not run: --max-wall-s reached";
    return;
  }
  const bool passes = opt.kind == CampaignKind::kPasses;
  ScenarioSpec spec;
  std::string err;
  if (passes ? !perturb_pass_case(base, opt.ranges, opt.pass, cr.seed, spec, &err, &cr.draw)
             : !perturb_case(base, opt.ranges, cr.seed, spec, &err, &cr.draw)) {
    cr.error = err;
    return;
  }
  cr.duration_s = spec.sim.duration_s;
  InProcessPort port;
  auto sim = std::make_unique<Simulation>();
  if (!port.configure(spec.task.controller) || !sim->configure(spec.sim, port, &err)) {
    cr.error = err.empty() ? "controller configuration rejected" : err;
    return;
  }
  const double thr = spec.sim.psi_threshold_deg;
  bool was_visible = false;
  bool seen_aos = false;
  double last_above_s = -1.0;  // before the first AOS
  try {
    while (!sim->done()) {
      const StepRecord& r = sim->step();
      if (passes) {
        if (r.visible && !was_visible) {
          cr.tracks.push_back(PassTrack{r.psi_deg, 0, 0});
          if (!seen_aos) {
            seen_aos = true;
            cr.on_target_s = r.psi_deg > thr ? -1.0
                             : last_above_s < 0.0 ? 0.0
                                                  : last_above_s + spec.sim.control_period_s;
          }
        }
        if (!seen_aos && r.psi_deg > thr) {
          last_above_s = r.t_s;
        }
        if (!seen_aos) {
          cr.psi_min_before_aos_deg = std::min(cr.psi_min_before_aos_deg, r.psi_deg);
          if (r.psi_deg <= thr && cr.acquired_s < 0.0) {
            cr.acquired_s = r.t_s;
          }
        }
        if (r.visible) {
          ++cr.tracks.back().visible_steps;
          PassTrack& tr = cr.tracks.back();
          if (r.saturated) {
            ++tr.saturated_steps;
            if (tr.first_saturated_s < 0.0) {
              tr.first_saturated_s = r.t_s;
            }
          }
        }
        was_visible = r.visible;
      }
      if ((r.step & 255u) == 0 && std::chrono::steady_clock::now() > wall_deadline) {
        throw std::runtime_error("stopped by --max-wall-s");
      }
    }
    cr.ran = true;
  } catch (const std::exception& ex) {
    cr.error = std::string("run failed: ") + ex.what();
  }
  cr.summary = sim->summary();
  cr.plans_refused = port.controller().counters().plans_refused;
}

// The cases `indices` (results[j] is case indices[j]) on `jobs` threads, with a progress bar
// on a terminal; returns the wall time.
double run_cases(const ScenarioSpec& base, const CampaignOptions& opt, unsigned jobs,
                 const std::vector<std::uint64_t>& indices, std::vector<CaseResult>& results) {
  const std::uint64_t total = indices.size();
  results.assign(indices.size(), CaseResult{});
  std::atomic<std::uint64_t> next{0}, done{0};
  const auto t0 = std::chrono::steady_clock::now();
  const auto wall_deadline =
      t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double>(opt.max_wall_s));
  auto worker = [&]() {
    for (;;) {
      const std::uint64_t j = next.fetch_add(1);
      if (j >= total) {
        return;
      }
      run_case(base, opt, indices[j], wall_deadline, results[j]);
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < jobs; ++j) {
    pool.emplace_back(worker);
  }
  const bool tty = opt.progress && ::isatty(STDERR_FILENO) != 0;
  while (done.load() < total) {
    if (tty) {
      const double frac = static_cast<double>(done.load()) / static_cast<double>(total);
      const int filled = static_cast<int>(frac * 30.0);
      std::fprintf(stderr, "\rcampaign %s [%s%s] %llu / %llu cases   ", base.name.c_str(),
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(30 - filled), '.').c_str(),
                   static_cast<unsigned long long>(done.load()),
                   static_cast<unsigned long long>(total));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : pool) {
    t.join();
  }
  if (tty) {
    std::fprintf(stderr, "\rcampaign %s [%s] %llu / %llu cases\n", base.name.c_str(),
                 std::string(30, '#').c_str(), static_cast<unsigned long long>(total),
                 static_cast<unsigned long long>(total));
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Success, exclusion and the worst-case order of every case.
void classify(std::vector<CaseResult>& results, const CampaignOptions& opt, double thr,
              Tally& t) {
  for (CaseResult& c : results) {
    const Summary& s = c.summary;
    if (!c.ran) {
      ++t.errors;
      c.success = false;
      c.score = 1e9;
      ++t.counted;
      continue;
    }
    if (t.reorient) {
      if (c.plans_refused > 0 || s.commands_refused > 0) {
        c.excluded = true;
        c.excluded_why = "plan refused by the planner";
      }
      c.success = s.has_terminal && s.terminal_error_deg < thr && s.psi_final_deg < thr;
      c.score = s.has_terminal ? std::max(s.terminal_error_deg, s.psi_final_deg) : 1e6;
    } else {
      if (s.psi0_deg > 180.0 - opt.ranges.antipodal_cone_deg) {
        c.excluded = true;
        c.excluded_why = "initial psi inside the antipodal cone";
      }
      c.success = s.settled && s.settle_time_s <= t.deadline_s;
      c.score = c.success ? s.settle_time_s : 1e6 + s.psi_final_deg;
    }
    if (s.settled) {
      t.settle.push_back(s.settle_time_s);
    }
    if (c.excluded) {
      ++t.excluded;
    } else {
      ++t.counted;
      t.passed += c.success ? 1 : 0;
    }
  }
  for (const CaseResult& c : results) {
    t.worst_first.push_back(&c);
  }
  std::sort(t.worst_first.begin(), t.worst_first.end(),
            [](const CaseResult* a, const CaseResult* b) { return a->score > b->score; });
  std::sort(t.settle.begin(), t.settle.end());
}

void write_case_table(const std::string& path, const std::vector<CaseResult>& results) {
  std::ofstream csv(path);
  csv << "case,seed,psi0_deg,psi_final_deg,settled,settle_time_s,max_torque_Nm,torque_energy,"
         "terminal_error_deg,plans_refused,excluded,success,error\n";
  for (const CaseResult& c : results) {
    const Summary& s = c.summary;
    csv << c.index << ',' << c.seed << ',' << fmt_g(s.psi0_deg) << ',' << fmt_g(s.psi_final_deg)
        << ',' << (s.settled ? 1 : 0) << ',' << fmt_g(s.settle_time_s) << ','
        << fmt_g(s.max_torque_Nm) << ',' << fmt_g(s.torque_energy) << ','
        << (s.has_terminal ? fmt_g(s.terminal_error_deg) : "") << ',' << c.plans_refused << ','
        << (c.excluded ? 1 : 0) << ',' << (c.success ? 1 : 0) << ',' << c.error << '\n';
  }
}

void write_report(const std::string& path, const ScenarioSpec& base, const CampaignOptions& opt,
                  const std::vector<CaseResult>& results, const Tally& t) {
  auto case_json = [&](const CaseResult& c) {
    const Summary& s = c.summary;
    return json{{"case", c.index},
                {"seed", c.seed},
                {"psi0_deg", s.psi0_deg},
                {"psi_final_deg", s.psi_final_deg},
                {"settled", s.settled},
                {"settle_time_s", s.settle_time_s},
                {"terminal_error_deg", s.has_terminal ? json(s.terminal_error_deg) : json(nullptr)},
                {"max_torque_Nm", s.max_torque_Nm},
                {"excluded", c.excluded ? json(c.excluded_why) : json(false)},
                {"success", c.success},
                {"error", c.error},
                {"rerun", rerun_command(base, opt, c.seed)}};
  };
  json worst = json::array();
  for (std::size_t i = 0; i < t.worst_first.size() && i < 5; ++i) {
    worst.push_back(case_json(*t.worst_first[i]));
  }
  json failures = json::array();
  for (const CaseResult& c : results) {
    if (!c.success && !c.excluded) {
      failures.push_back(case_json(c));
    }
  }
  const auto& R = opt.ranges;
  json rep = {
      {"scenario", base.name},
      {"scenario_file", base.path},
      {"campaign_kind", to_string(opt.kind)},
      {"kind", t.reorient ? "reorientation (Theorem 2)" : "stabilization (Theorem 1)"},
      {"cases", opt.cases},
      {"campaign_seed", opt.seed},
      {"success_criterion",
       t.reorient ? "terminal error at t1 and final psi below psi_threshold_deg; cases whose plan "
                    "the planner refuses are excluded"
                  : "psi enters and stays below psi_threshold_deg by the deadline; cases starting "
                    "inside the antipodal cone are excluded"},
      {"psi_threshold_deg", base.sim.psi_threshold_deg},
      {"deadline_s", t.deadline_s},
      {"ranges",
       {{"rate_max_rad_s", R.rate_max_rad_s},
        {"inertia_spread", R.inertia_spread},
        {"inertia_products", R.inertia_products},
        {"noise_scale_max", R.noise_scale_max},
        {"torque_scale", {R.torque_scale_min, R.torque_scale_max}},
        {"station_lat_max_deg", R.station_lat_max_deg},
        {"antipodal_cone_deg", R.antipodal_cone_deg},
        {"random_attitude", R.randomize_attitude},
        {"random_target", R.randomize_target}}},
      {"counted", t.counted},
      {"passed", t.passed},
      {"excluded", t.excluded},
      {"errors", t.errors},
      {"success_rate", t.rate()},
      {"settle_time_s", {{"n", t.settle.size()}, {"p50", t.pct(0.5)}, {"p95", t.pct(0.95)}, {"max", t.settle_max()}}},
      {"worst", worst},
      {"failures", failures},
  };
  std::ofstream(path) << rep.dump(2) << '\n';
}

bool run_gnuplot(const std::string& out_dir, const std::string& gp, const char* png) {
  const std::string cmd = "gnuplot '" + out_dir + "/" + gp + "' > '" + out_dir +
                          "/gnuplot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "acs_sim: warning: gnuplot failed (see %s/gnuplot.log): no %s\n",
                 out_dir.c_str(), png);
    return false;
  }
  return true;
}

// The rerun command with SEED in place of the seed.
std::string rerun_template(const ScenarioSpec& base, const CampaignOptions& opt) {
  std::string rr = rerun_command(base, opt, 0);
  const std::size_t at = rr.find("--case-seed 0");
  if (at != std::string::npos) {
    rr.replace(at, 13, "--case-seed SEED");
  }
  return rr;
}

// Histogram of settle times (gnuplot).
void plot_settle_times(const ScenarioSpec& base, const CampaignOptions& opt, const Tally& t) {
  const std::vector<double>& settle = t.settle;
  {
    std::ofstream d(opt.out_dir + "/settle_times.dat");
    for (double v : settle) d << fmt_g(v) << '\n';
  }
  const double span = std::max(1.0, settle.back() - settle.front());
  const double bin = std::max(1.0, std::ceil(span / 40.0));
  std::ofstream gp(opt.out_dir + "/settle_hist.gp");
  gp << "set terminal pngcairo size 900,540\nset output '" << opt.out_dir << "/settle_hist.png'\n"
     << "set title 'Monte Carlo " << base.name << ": settle time (psi < " << base.sim.psi_threshold_deg
     << " deg), " << settle.size() << " of " << opt.cases << " cases'\n"
     << "set xlabel 'settle time [s]'\nset ylabel 'cases'\nset style fill solid 0.6\nset grid\n"
     << "bin = " << bin << "\nbinc(x) = bin * floor(x / bin) + bin / 2.0\n"
     << "plot '" << opt.out_dir << "/settle_times.dat' using (binc($1)):(1.0) smooth freq with boxes title 'cases'\n";
  gp.close();
  run_gnuplot(opt.out_dir, "settle_hist.gp", "settle_hist.png");
}

void print_table(const ScenarioSpec& base, const CampaignOptions& opt, const Tally& t) {
  std::printf("campaign %s: %llu cases (%s), %u jobs, %.1f s wall\n", base.name.c_str(),
              static_cast<unsigned long long>(opt.cases), t.reorient ? "reorientation" : "stabilization",
              t.jobs, t.wall_s);
  std::printf("  success       %llu / %llu counted (%.2f %%), %llu excluded (%s), %llu errors\n",
              static_cast<unsigned long long>(t.passed), static_cast<unsigned long long>(t.counted),
              100.0 * t.rate(), static_cast<unsigned long long>(t.excluded),
              t.reorient ? "plan refused" : "antipodal cone", static_cast<unsigned long long>(t.errors));
  std::printf("  settle time   p50 %.1f s, p95 %.1f s, max %.1f s (%zu settled)\n", t.pct(0.5),
              t.pct(0.95), t.settle_max(), t.settle.size());
  std::printf("  worst cases   (rerun one: %s)\n", rerun_template(base, opt).c_str());
  for (std::size_t i = 0; i < t.worst_first.size() && i < 5; ++i) {
    const CaseResult& c = *t.worst_first[i];
    std::printf("    case %-6llu seed %-20llu psi0 %7.2f deg  final %.3e deg  %s%s%s\n",
                static_cast<unsigned long long>(c.index), static_cast<unsigned long long>(c.seed),
                c.summary.psi0_deg, c.summary.psi_final_deg,
                t.reorient ? ("terminal " + fmt_g(c.summary.terminal_error_deg) + " deg").c_str()
                           : (c.summary.settled ? ("settled " + fmt_g(c.summary.settle_time_s) + " s").c_str()
                                                : "not settled"),
                c.success ? "" : " FAIL", c.excluded ? (" (excluded: " + c.excluded_why + ")").c_str() : "");
  }
  std::printf("  outputs       %s/ (campaign.json, campaign.csv%s)\n", opt.out_dir.c_str(),
              opt.plots && !t.settle.empty() ? ", settle_hist.png" : "");
}

// ------------------------------------------------------------------------------------------
// The pass kind.

constexpr const char* kClassNotOnTarget = "not on target at AOS";
constexpr const char* kClassTorque = "torque-limited during the pass";
constexpr const char* kClassTracking = "tracking error";
constexpr const char* kClassError = "run error";

struct PassTally {
  unsigned jobs = 1;
  double wall_s = 0.0;
  double thr = 0.0;
  std::uint64_t counted = 0, passed = 0, excluded = 0, errors = 0;
  std::uint64_t redraws = 0, cases_redrawn = 0;
  std::vector<double> worst_psi;       // every complete pass, sorted
  std::vector<double> pass_duration;   // sorted
  std::vector<double> max_elevation;   // sorted
  std::vector<double> on_target;       // counted cases on target at AOS: time after the start
  std::vector<double> acquired;        // counted cases: first Ψ <= threshold before AOS
  std::uint64_t never_acquired = 0;    // counted cases with Ψ above the threshold until AOS
  std::vector<double> duration;        // run durations
  std::uint64_t not_on_target_at_aos = 0;
  std::map<std::string, std::vector<const CaseResult*>> classes;
  std::map<std::string, std::string> reasons;
  std::vector<const CaseResult*> worst_first;
  double rate() const {
    return counted > 0 ? static_cast<double>(passed) / static_cast<double>(counted) : 0.0;
  }
};

bool complete(const Summary::Pass& p) { return p.aos_in_run && p.los_in_run; }

// "lo–hi" of a figure over some cases.
template <class F>
std::string span(const std::vector<const CaseResult*>& cs, F f, int digits) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const CaseResult* c : cs) {
    const double v = f(*c);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return lo == hi ? fmt_f(lo, digits) : fmt_f(lo, digits) + ".." + fmt_f(hi, digits);
}

// Pearson correlation of two figures over some cases (0 when undefined).
template <class F, class G>
double correlation(const std::vector<const CaseResult*>& cs, F f, G g) {
  if (cs.size() < 3) {
    return 0.0;
  }
  double mf = 0.0, mg = 0.0;
  for (const CaseResult* c : cs) {
    mf += f(*c);
    mg += g(*c);
  }
  mf /= static_cast<double>(cs.size());
  mg /= static_cast<double>(cs.size());
  double sfg = 0.0, sff = 0.0, sgg = 0.0;
  for (const CaseResult* c : cs) {
    const double a = f(*c) - mf, b = g(*c) - mg;
    sfg += a * b;
    sff += a * a;
    sgg += b * b;
  }
  return sff > 0.0 && sgg > 0.0 ? sfg / std::sqrt(sff * sgg) : 0.0;
}

const Summary::Pass& failed_pass(const CaseResult& c) {
  return c.summary.passes[static_cast<std::size_t>(c.failed_pass)];
}
const PassTrack& failed_track(const CaseResult& c) {
  return c.tracks[static_cast<std::size_t>(c.failed_pass)];
}

// The reason of a failure class, from its cases' figures.
std::string class_reason(const std::string& cls, const std::vector<const CaseResult*>& cs,
                         const CampaignOptions& opt, double thr) {
  const std::string n = std::to_string(cs.size()) + " case" + (cs.size() == 1 ? "" : "s");
  auto elev = [](const CaseResult& c) { return failed_pass(c).max_elevation_deg; };
  auto alt = [](const CaseResult& c) { return c.draw.altitude_km; };
  auto tsc = [](const CaseResult& c) { return c.draw.torque_scale; };
  auto worst = [](const CaseResult& c) { return failed_pass(c).worst_psi_deg; };
  if (cls == kClassError) {
    std::string first;
    for (const CaseResult* c : cs) {
      first = c->error;
      break;
    }
    return n + ": the case did not run to its end (first: " + first + ")";
  }
  if (cls == kClassNotOnTarget) {
    std::vector<const CaseResult*> never, lost;
    for (const CaseResult* c : cs) {
      (c->acquired_s < 0.0 ? never : lost).push_back(c);
    }
    std::string r = n + ": psi at AOS " +
                    span(cs, [](const CaseResult& c) { return failed_track(c).psi_at_aos_deg; }, 3) +
                    " deg, above the " + fmt_g(thr) + " deg threshold";
    if (!never.empty()) {
      r += "; " + std::to_string(never.size()) +
           " never at or below it in the pre-AOS time of " + fmt_g(opt.pass.pre_aos_s) +
           " s (smallest psi before AOS " +
           span(never, [](const CaseResult& c) { return c.psi_min_before_aos_deg; }, 3) +
           " deg; initial psi " +
           span(never, [](const CaseResult& c) { return c.summary.psi0_deg; }, 1) +
           " deg, torque limit x" + span(never, tsc, 2) +
           "): still slewing onto the station at AOS, the acquisition from the initial attitude "
           "(or a slew onto the pass) did not end on target in time";
    }
    if (!lost.empty()) {
      r += "; " + std::to_string(lost.size()) + " acquired (at " +
           span(lost, [](const CaseResult& c) { return c.acquired_s; }, 1) +
           " s) and above the threshold again by AOS: a tracking error while following the "
           "station below the horizon and at the horizon";
    }
    return r;
  }
  if (cls == kClassTorque) {
    return n + ": on target at AOS, then the command saturated, from " +
           span(cs, [](const CaseResult& c) {
             return failed_track(c).first_saturated_s - failed_pass(c).aos_s;
           }, 1) +
           " s after AOS (before the worst psi), on " +
           span(cs, [](const CaseResult& c) {
             return static_cast<double>(failed_track(c).saturated_steps);
           }, 0) +
           " visible steps (" +
           span(cs, [](const CaseResult& c) {
             const PassTrack& tr = failed_track(c);
             return 100.0 * static_cast<double>(tr.saturated_steps) /
                    static_cast<double>(std::max<std::uint64_t>(1, tr.visible_steps));
           }, 2) +
           " % of the pass); passes with max elevation " + span(cs, elev, 1) +
           " deg at " + span(cs, alt, 0) + " km, torque limit x" + span(cs, tsc, 2) +
           ": the line-of-sight rate and acceleration of the pass ask for more torque than the "
           "limit (worst psi " + span(cs, worst, 3) + " deg)";
  }
  auto noise = [](const CaseResult& c) { return c.draw.noise_scale; };
  std::size_t late = 0;
  for (const CaseResult* c : cs) {
    late += failed_track(*c).saturated_steps > 0 ? 1 : 0;
  }
  return n + ": on target at AOS and no saturation in the pass before its worst psi (" +
         std::to_string(late) + " saturated after it), worst psi " + span(cs, worst, 3) +
         " deg at " +
         span(cs, [](const CaseResult& c) {
           return failed_pass(c).worst_psi_t_s - failed_pass(c).aos_s;
         }, 1) +
         " s after AOS; max elevation " + span(cs, elev, 1) + " deg at " + span(cs, alt, 0) +
         " km; sensor noise x" + span(cs, noise, 2) + "; worst psi correlates with the max "
         "elevation r = " + fmt_f(correlation(cs, worst, elev), 2) + ", with the noise scale r = " +
         fmt_f(correlation(cs, worst, noise), 2) + ", with the torque scale r = " +
         fmt_f(correlation(cs, worst, tsc), 2) +
         ": the loop does not hold the threshold against the line-of-sight motion of the pass";
}

void classify_passes(std::vector<CaseResult>& results, const CampaignOptions& opt, double thr,
                     PassTally& t) {
  t.thr = thr;
  for (CaseResult& c : results) {
    t.redraws += c.draw.redraws;
    t.cases_redrawn += c.draw.redraws > 0 ? 1 : 0;
    if (!c.ran) {
      ++t.errors;
      ++t.counted;
      c.fail_class = kClassError;
      c.score = 1e9;
      t.classes[c.fail_class].push_back(&c);
      continue;
    }
    t.duration.push_back(c.duration_s);
    const std::vector<Summary::Pass>& ps = c.summary.passes;
    c.worst_psi_deg = 0.0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (!complete(ps[i])) {
        continue;
      }
      if (c.first_pass < 0) {
        c.first_pass = static_cast<int>(i);
      }
      c.worst_psi_deg = std::max(c.worst_psi_deg, ps[i].worst_psi_deg);
      if (c.failed_pass < 0 && ps[i].worst_psi_deg > thr) {
        c.failed_pass = static_cast<int>(i);
      }
      t.worst_psi.push_back(ps[i].worst_psi_deg);
      t.pass_duration.push_back(ps[i].los_s - ps[i].aos_s);
      t.max_elevation.push_back(ps[i].max_elevation_deg);
    }
    if (c.first_pass < 0) {
      c.excluded = true;
      c.excluded_why = "no complete pass in the run (pre-screen: AOS " +
                       fmt_g(c.draw.predicted_aos_s) + " s, LOS " + fmt_g(c.draw.predicted_los_s) +
                       " s, max elevation " + fmt_g(c.draw.predicted_max_elevation_deg) + " deg)";
      ++t.excluded;
      c.score = -1.0;
      continue;
    }
    ++t.counted;
    c.success = c.failed_pass < 0;
    c.score = c.worst_psi_deg;
    if (c.on_target_s >= 0.0) {
      t.on_target.push_back(c.on_target_s);
    } else {
      ++t.not_on_target_at_aos;
    }
    if (c.acquired_s >= 0.0) {
      t.acquired.push_back(c.acquired_s);
    } else {
      ++t.never_acquired;
    }
    if (c.success) {
      ++t.passed;
      continue;
    }
    // Torque-limited: the command saturated in the window no later than the worst psi.
    const PassTrack& tr = failed_track(c);
    const bool saturated_first =
        tr.saturated_steps > 0 && tr.first_saturated_s <= failed_pass(c).worst_psi_t_s;
    c.fail_class = tr.psi_at_aos_deg > thr ? kClassNotOnTarget
                   : saturated_first       ? kClassTorque
                                           : kClassTracking;
    t.classes[c.fail_class].push_back(&c);
  }
  for (const auto& [cls, cs] : t.classes) {
    t.reasons[cls] = class_reason(cls, cs, opt, thr);
  }
  for (const CaseResult& c : results) {
    t.worst_first.push_back(&c);
  }
  std::stable_sort(t.worst_first.begin(), t.worst_first.end(),
                   [](const CaseResult* a, const CaseResult* b) { return a->score > b->score; });
  for (std::vector<double>* v : {&t.worst_psi, &t.pass_duration, &t.max_elevation, &t.on_target,
                                 &t.acquired, &t.duration}) {
    std::sort(v->begin(), v->end());
  }
}

json stats(const std::vector<double>& v) {
  if (v.empty()) {
    return json{{"n", 0}};
  }
  return json{{"n", v.size()},       {"min", v.front()},           {"p50", percentile(v, 0.5)},
              {"p95", percentile(v, 0.95)}, {"p99", percentile(v, 0.99)}, {"max", v.back()}};
}

json pass_case_json(const ScenarioSpec& base, const CampaignOptions& opt, const CaseResult& c) {
  const CaseDraw& d = c.draw;
  json passes = json::array();
  for (std::size_t i = 0; i < c.summary.passes.size() && i < c.tracks.size(); ++i) {
    const Summary::Pass& p = c.summary.passes[i];
    const PassTrack& tr = c.tracks[i];
    passes.push_back({{"aos_s", p.aos_s},
                      {"los_s", p.los_s},
                      {"aos_in_run", p.aos_in_run},
                      {"los_in_run", p.los_in_run},
                      {"duration_s", p.los_s - p.aos_s},
                      {"max_elevation_deg", p.max_elevation_deg},
                      {"psi_at_aos_deg", tr.psi_at_aos_deg},
                      {"worst_psi_deg", p.worst_psi_deg},
                      {"worst_psi_t_s", p.worst_psi_t_s},
                      {"worst_psi_after_aos_s", p.worst_psi_t_s - p.aos_s},
                      {"visible_steps", tr.visible_steps},
                      {"saturated_steps", tr.saturated_steps},
                      {"first_saturated_after_aos_s",
                       tr.first_saturated_s >= 0.0 ? json(tr.first_saturated_s - p.aos_s)
                                                   : json(nullptr)}});
  }
  return json{
      {"case", c.index},
      {"seed", c.seed},
      {"redraws", d.redraws},
      {"orbit",
       {{"altitude_km", d.altitude_km},
        {"e", d.orbit.e},
        {"i_deg", d.orbit.i_rad / kDeg},
        {"raan_deg", d.orbit.raan_rad / kDeg},
        {"argp_deg", d.orbit.argp_rad / kDeg},
        {"mean_anomaly_deg", d.orbit.mean_anomaly_rad / kDeg}}},
      {"station", {{"lat_deg", d.station_lat_deg}, {"lon_deg", d.station_lon_deg}}},
      {"theta0_draw_deg", d.theta0_draw_rad / kDeg},
      {"start_offset_s", d.start_offset_s},
      {"theta0_deg", d.theta0_rad / kDeg},
      {"duration_s", c.duration_s},
      {"predicted", {{"aos_s", d.predicted_aos_s}, {"los_s", d.predicted_los_s},
                     {"max_elevation_deg", d.predicted_max_elevation_deg}}},
      {"rate_rad_s", d.rate_rad_s},
      {"noise_scale", d.noise_scale},
      {"torque_scale", d.torque_scale},
      {"psi0_deg", c.summary.psi0_deg},
      {"psi_min_before_aos_deg",
       std::isfinite(c.psi_min_before_aos_deg) ? json(c.psi_min_before_aos_deg) : json(nullptr)},
      {"acquired_s", c.acquired_s >= 0.0 ? json(c.acquired_s) : json(nullptr)},
      {"on_target_s", c.on_target_s >= 0.0 ? json(c.on_target_s) : json(nullptr)},
      {"passes", passes},
      {"worst_psi_deg", c.worst_psi_deg},
      {"saturated_steps", c.summary.saturated_steps},
      {"excluded", c.excluded ? json(c.excluded_why) : json(false)},
      {"success", c.success},
      {"class", c.fail_class.empty() ? json(nullptr) : json(c.fail_class)},
      {"error", c.error},
      {"rerun", rerun_command(base, opt, c.seed)}};
}

std::string csv_safe(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

void write_pass_table(const std::string& path, const std::vector<CaseResult>& results) {
  std::ofstream csv(path);
  csv << "case,seed,redraws,altitude_km,e,i_deg,station_lat_deg,station_lon_deg,theta0_deg,"
         "start_offset_s,duration_s,psi0_deg,acquired_s,on_target_s,passes,complete_passes,aos_s,los_s,"
         "pass_duration_s,max_elevation_deg,psi_at_aos_deg,worst_psi_deg,worst_psi_after_aos_s,"
         "visible_steps,saturated_steps_in_pass,noise_scale,torque_scale,excluded,success,class,"
         "error\n";
  for (const CaseResult& c : results) {
    const CaseDraw& d = c.draw;
    std::size_t n_complete = 0;
    for (const Summary::Pass& p : c.summary.passes) {
      n_complete += complete(p) ? 1 : 0;
    }
    // The failed pass if any, else the first complete one.
    const int shown = c.failed_pass >= 0 ? c.failed_pass : c.first_pass;
    csv << c.index << ',' << c.seed << ',' << d.redraws << ',' << fmt_g(d.altitude_km) << ','
        << fmt_g(d.orbit.e) << ',' << fmt_g(d.orbit.i_rad / kDeg) << ','
        << fmt_g(d.station_lat_deg) << ',' << fmt_g(d.station_lon_deg) << ','
        << fmt_g(d.theta0_rad / kDeg) << ',' << fmt_g(d.start_offset_s) << ','
        << fmt_g(c.duration_s) << ',' << fmt_g(c.summary.psi0_deg) << ','
        << (c.acquired_s >= 0.0 ? fmt_g(c.acquired_s) : "") << ','
        << (c.on_target_s >= 0.0 ? fmt_g(c.on_target_s) : "") << ',' << c.summary.passes.size()
        << ',' << n_complete << ',';
    if (shown >= 0) {
      const Summary::Pass& p = c.summary.passes[static_cast<std::size_t>(shown)];
      const PassTrack& tr = c.tracks[static_cast<std::size_t>(shown)];
      csv << fmt_g(p.aos_s) << ',' << fmt_g(p.los_s) << ',' << fmt_g(p.los_s - p.aos_s) << ','
          << fmt_g(p.max_elevation_deg) << ',' << fmt_exact(tr.psi_at_aos_deg) << ','
          << fmt_exact(p.worst_psi_deg) << ',' << fmt_g(p.worst_psi_t_s - p.aos_s) << ','
          << tr.visible_steps << ',' << tr.saturated_steps << ',';
    } else {
      csv << ",,,,,,,,,";
    }
    csv << fmt_g(d.noise_scale) << ',' << fmt_g(d.torque_scale) << ',' << (c.excluded ? 1 : 0)
        << ',' << (c.success ? 1 : 0) << ',' << csv_safe(c.fail_class) << ','
        << csv_safe(c.error) << '\n';
  }
}

void write_pass_report(const std::string& path, const ScenarioSpec& base,
                       const CampaignOptions& opt, const std::vector<CaseResult>& results,
                       const PassTally& t) {
  json worst = json::array();
  for (std::size_t i = 0; i < t.worst_first.size() && i < 5; ++i) {
    worst.push_back(pass_case_json(base, opt, *t.worst_first[i]));
  }
  json failures = json::array();
  for (const CaseResult& c : results) {
    if (!c.success && !c.excluded) {
      failures.push_back(pass_case_json(base, opt, c));
    }
  }
  json classes = json::array();
  for (const auto& [cls, cs] : t.classes) {
    json seeds = json::array();
    for (const CaseResult* c : cs) {
      seeds.push_back(c->seed);
    }
    classes.push_back({{"class", cls}, {"count", cs.size()}, {"reason", t.reasons.at(cls)},
                       {"seeds", seeds}});
  }
  json excluded = json::array();
  for (const CaseResult& c : results) {
    if (c.excluded) {
      excluded.push_back({{"case", c.index}, {"seed", c.seed}, {"why", c.excluded_why}});
    }
  }
  const auto& R = opt.ranges;
  const auto& P = opt.pass;
  json rep = {
      {"scenario", base.name},
      {"scenario_file", base.path},
      {"campaign_kind", "passes"},
      {"kind", "ground-station passes"},
      {"cases", opt.cases},
      {"campaign_seed", opt.seed},
      {"success_criterion",
       "worst psi <= psi_threshold_deg over every visible window of the run (passes with AOS and "
       "LOS inside the run); a case without such a pass is excluded"},
      {"psi_threshold_deg", t.thr},
      {"elevation_mask_deg", base.sim.target.elevation_mask_rad / kDeg},
      {"ranges",
       {{"altitude_km", {P.altitude_min_km, P.altitude_max_km}},
        {"eccentricity_max", P.eccentricity_max},
        {"inclination_deg", {P.inclination_min_deg, P.inclination_max_deg}},
        {"station_lat_max_deg", R.station_lat_max_deg},
        {"pre_aos_s", P.pre_aos_s},
        {"post_los_s", P.post_los_s},
        {"pass_search_s", P.search_s},
        {"rate_max_rad_s", R.rate_max_rad_s},
        {"inertia_spread", R.inertia_spread},
        {"inertia_products", R.inertia_products},
        {"noise_scale_max", R.noise_scale_max},
        {"torque_scale", {R.torque_scale_min, R.torque_scale_max}},
        {"random_attitude", R.randomize_attitude},
        {"random_target", R.randomize_target}}},
      {"counted", t.counted},
      {"passed", t.passed},
      {"failed", t.counted - t.passed},
      {"excluded", t.excluded},
      {"errors", t.errors},
      {"success_rate", t.rate()},
      {"redraws", t.redraws},
      {"cases_redrawn", t.cases_redrawn},
      {"worst_psi_deg", stats(t.worst_psi)},
      {"pass_duration_s", stats(t.pass_duration)},
      {"max_elevation_deg", stats(t.max_elevation)},
      {"acquired_after_start_s", stats(t.acquired)},
      {"never_acquired_before_aos", t.never_acquired},
      {"on_target_after_start_s", stats(t.on_target)},
      {"not_on_target_at_aos", t.not_on_target_at_aos},
      {"run_duration_s", stats(t.duration)},
      {"failure_classes", classes},
      {"worst", worst},
      {"failures", failures},
      {"excluded_cases", excluded},
  };
  std::ofstream(path) << rep.dump(2) << '\n';
}

// Histogram of the worst Ψ of every complete pass (gnuplot), in decades.
void plot_pass_psi(const ScenarioSpec& base, const CampaignOptions& opt, const PassTally& t) {
  {
    std::ofstream d(opt.out_dir + "/pass_worst_psi.dat");
    for (double v : t.worst_psi) d << fmt_exact(std::log10(std::max(v, 1e-12))) << '\n';
  }
  std::ofstream gp(opt.out_dir + "/pass_psi_hist.gp");
  gp << "set terminal pngcairo size 900,540\nset output '" << opt.out_dir << "/pass_psi_hist.png'\n"
     << "set title \"Monte Carlo " << base.name << ": worst psi over each pass (" << t.worst_psi.size()
     << " passes of " << opt.cases << " cases)\\n" << t.passed << " of " << t.counted
     << " cases within " << t.thr << " deg over every pass\"\n"
     << "set xlabel 'log10(worst psi over the pass / deg)'\nset ylabel 'passes'\n"
     << "set style fill solid 0.6\nset grid\n"
     << "set arrow from " << fmt_exact(std::log10(t.thr)) << ", graph 0 to "
     << fmt_exact(std::log10(t.thr)) << ", graph 1 nohead lw 2 lc rgb 'red'\n"
     << "set label 'threshold " << t.thr << " deg' at " << fmt_exact(std::log10(t.thr))
     << ", graph 0.95 offset 1,0 tc rgb 'red'\n"
     << "bin = 0.05\nbinc(x) = bin * floor(x / bin) + bin / 2.0\n"
     << "plot '" << opt.out_dir << "/pass_worst_psi.dat' using (binc($1)):(1.0) smooth freq with boxes title 'passes'\n";
  gp.close();
  run_gnuplot(opt.out_dir, "pass_psi_hist.gp", "pass_psi_hist.png");
}

void print_pass_table(const ScenarioSpec& base, const CampaignOptions& opt, const PassTally& t) {
  auto pct = [](const std::vector<double>& v, double p) { return percentile(v, p); };
  auto last = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v.back(); };
  auto first = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v.front(); };
  std::printf("campaign %s: %llu cases (ground-station passes), %u jobs, %.1f s wall\n",
              base.name.c_str(), static_cast<unsigned long long>(opt.cases), t.jobs, t.wall_s);
  std::printf("  draws         %llu redraws (no pass within %.0f s) in %llu cases\n",
              static_cast<unsigned long long>(t.redraws), opt.pass.search_s,
              static_cast<unsigned long long>(t.cases_redrawn));
  std::printf("  passes        %zu complete; max elevation %.1f..%.1f deg (p50 %.1f); duration "
              "%.0f..%.0f s (p50 %.0f)\n",
              t.worst_psi.size(), first(t.max_elevation), last(t.max_elevation),
              pct(t.max_elevation, 0.5), first(t.pass_duration), last(t.pass_duration),
              pct(t.pass_duration, 0.5));
  std::printf("  acquisition   psi first <= %g deg before AOS in %zu of %llu counted cases, after "
              "p50 %.0f s, p99 %.0f s, max %.0f s of the %.0f s pre-AOS time\n",
              t.thr, t.acquired.size(), static_cast<unsigned long long>(t.counted),
              pct(t.acquired, 0.5), pct(t.acquired, 0.99), last(t.acquired), opt.pass.pre_aos_s);
  std::printf("  on target     from then to AOS in %zu cases, from p50 %.0f s, p99 %.0f s, max %.0f s\n",
              t.on_target.size(), pct(t.on_target, 0.5), pct(t.on_target, 0.99), last(t.on_target));
  std::printf("  success       %llu / %llu counted (%.2f %%), %llu excluded (no complete pass), "
              "%llu errors\n",
              static_cast<unsigned long long>(t.passed), static_cast<unsigned long long>(t.counted),
              100.0 * t.rate(), static_cast<unsigned long long>(t.excluded),
              static_cast<unsigned long long>(t.errors));
  std::printf("  worst psi     per pass p50 %.3e, p95 %.3e, max %.3e deg (threshold %g deg)\n",
              pct(t.worst_psi, 0.5), pct(t.worst_psi, 0.95), last(t.worst_psi), t.thr);
  for (const auto& [cls, cs] : t.classes) {
    std::printf("  FAIL %-26s %s\n", cls.c_str(), t.reasons.at(cls).c_str());
  }
  std::printf("  worst cases   (rerun one: %s)\n", rerun_template(base, opt).c_str());
  for (std::size_t i = 0; i < t.worst_first.size() && i < 5; ++i) {
    const CaseResult& c = *t.worst_first[i];
    if (c.first_pass < 0) {
      std::printf("    case %-6llu seed %-20llu %s\n", static_cast<unsigned long long>(c.index),
                  static_cast<unsigned long long>(c.seed),
                  c.ran ? ("excluded: " + c.excluded_why).c_str() : ("error: " + c.error).c_str());
      continue;
    }
    const int shown = c.failed_pass >= 0 ? c.failed_pass : c.first_pass;
    const Summary::Pass& p = c.summary.passes[static_cast<std::size_t>(shown)];
    std::printf("    case %-6llu seed %-20llu elev %5.1f deg  %4.0f s  worst psi %.3e deg at AOS+%.0f s"
                "  %s%s\n",
                static_cast<unsigned long long>(c.index), static_cast<unsigned long long>(c.seed),
                p.max_elevation_deg, p.los_s - p.aos_s, p.worst_psi_deg, p.worst_psi_t_s - p.aos_s,
                c.success ? "ok" : "FAIL: ", c.fail_class.c_str());
  }
  const std::size_t failures = static_cast<std::size_t>(t.counted - t.passed);
  if (failures > 0) {
    std::printf("  failures      %zu, each with its seed and rerun command in %s/campaign.json "
                "(\"failures\")\n", failures, opt.out_dir.c_str());
  }
  std::printf("  outputs       %s/ (campaign.json, campaign.csv%s)\n", opt.out_dir.c_str(),
              opt.plots && !t.worst_psi.empty() ? ", pass_psi_hist.png" : "");
}

bool create_out_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "acs_sim: %s: cannot create the output directory: %s\n", dir.c_str(),
                 ec.message().c_str());
    return false;
  }
  return true;
}

// 0 if every counted case succeeded and none failed to run, else 1; says when --max-wall-s
// stopped the campaign (or, merged, one of its shards).
int exit_code(const ScenarioSpec& base, const CampaignOptions& opt, bool wall_stopped, bool all_ok) {
  if (wall_stopped) {
    std::fprintf(stderr, "acs_sim: campaign %s stopped by --max-wall-s %g: cases not finished are "
                         "errors\n", base.name.c_str(), opt.max_wall_s);
  }
  return all_ok ? 0 : 1;
}

std::string host_name() {
  char h[256] = {};
  if (::gethostname(h, sizeof h - 1) != 0) {
    return "";
  }
  return h;
}

// How the campaign ran (the wall time, threads, hosts, shards): campaign_run.json, apart from
// campaign.json so that campaign.json depends on the campaign only (a merge of shards writes
// the same bytes as the single-process run).
struct RunInfo {
  unsigned jobs = 1;
  double wall_s = 0.0;
  bool wall_stopped = false;  // --max-wall-s stopped the run (or a shard)
  json shards = nullptr;      // merged: one entry per shard
};

void write_run_info(const std::string& path, const RunInfo& ri) {
  json j = {{"host", host_name()}, {"jobs", ri.jobs}, {"wall_s", ri.wall_s}};
  if (!ri.shards.is_null()) {
    j["merged_shards"] = ri.shards;
  }
  std::ofstream(path) << j.dump(2) << '\n';
}

// ------------------------------------------------------------------------------------------
// The reports, from the per-case results (a single run's, or those of merged shards).

int finish_stabilize(const ScenarioSpec& base, const CampaignOptions& opt,
                     std::vector<CaseResult>& results, Tally& t, const RunInfo& ri) {
  t.jobs = ri.jobs;
  t.wall_s = ri.wall_s;
  classify(results, opt, base.sim.psi_threshold_deg, t);
  if (!create_out_dir(opt.out_dir)) {
    return 1;
  }
  write_case_table(opt.out_dir + "/campaign.csv", results);
  write_report(opt.out_dir + "/campaign.json", base, opt, results, t);
  write_run_info(opt.out_dir + "/campaign_run.json", ri);
  if (opt.plots && !t.settle.empty()) {
    plot_settle_times(base, opt, t);
  }
  print_table(base, opt, t);
  return exit_code(base, opt, ri.wall_stopped, t.passed == t.counted && t.errors == 0);
}

int finish_passes(const ScenarioSpec& base, const CampaignOptions& opt,
                  std::vector<CaseResult>& results, const RunInfo& ri) {
  PassTally t;
  t.jobs = ri.jobs;
  t.wall_s = ri.wall_s;
  classify_passes(results, opt, base.sim.psi_threshold_deg, t);
  if (!create_out_dir(opt.out_dir)) {
    return 1;
  }
  write_pass_table(opt.out_dir + "/campaign.csv", results);
  write_pass_report(opt.out_dir + "/campaign.json", base, opt, results, t);
  write_run_info(opt.out_dir + "/campaign_run.json", ri);
  if (opt.plots && !t.worst_psi.empty()) {
    plot_pass_psi(base, opt, t);
  }
  print_pass_table(base, opt, t);
  return exit_code(base, opt, ri.wall_stopped, t.passed == t.counted && t.errors == 0);
}

// ------------------------------------------------------------------------------------------
// Shard files (JSON lines): a header record (format, version, the campaign's parameters, the
// shard, how it ran), one record per case (everything the reports read, numbers exact), an
// end record with the case count. Doubles are JSON numbers (nlohmann writes the shortest
// text that reads back to the same double); a non-finite one is a string "bits:<hex>" of its
// IEEE bits, so that NaN's sign (printed "-nan") survives too.

constexpr const char* kShardFormat = "acs_sim campaign shard";
constexpr int kShardVersion = 1;

json jd(double v) {
  if (std::isfinite(v)) {
    return v;
  }
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  char t[32];
  std::snprintf(t, sizeof t, "bits:%016llx", static_cast<unsigned long long>(b));
  return t;
}

double gd(const json& j) {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s.size() != 21 || s.compare(0, 5, "bits:") != 0) {
      throw std::runtime_error("a number is the string \"" + s + "\"");
    }
    const std::uint64_t b = std::stoull(s.substr(5), nullptr, 16);
    double v = 0.0;
    std::memcpy(&v, &b, sizeof v);
    return v;
  }
  if (!j.is_number()) {
    throw std::runtime_error("a number is " + j.dump());
  }
  return j.get<double>();
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char ch : bytes) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ull;
  }
  return h;
}

// FNV-1a 64 of a file's bytes, as hex ("" if it cannot be read).
std::string file_hash(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    return "";
  }
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  char t[24];
  std::snprintf(t, sizeof t, "%016llx", static_cast<unsigned long long>(fnv1a(bytes)));
  return t;
}

// The campaign's parameters: the shards of one campaign have them equal, field by field. The
// merge rebuilds the reports' inputs (scenario name, file, threshold, mask, kind, ranges) from
// them: it does not need the scenario file.
json campaign_identity(const ScenarioSpec& base, const CampaignOptions& opt, const Tally& t) {
  const CampaignRanges& R = opt.ranges;
  const PassRanges& P = opt.pass;
  return json{
      {"acs_sim", acs::build_description()},
      {"campaign_kind", to_string(opt.kind)},
      {"cases", opt.cases},
      {"campaign_seed", opt.seed},
      {"shards", opt.shards},
      {"scenario", base.name},
      {"scenario_file", base.path},
      {"scenario_fnv1a", file_hash(base.path)},
      {"controller_config_file", base.controller_config_path},
      {"controller_config_fnv1a", file_hash(base.controller_config_path)},
      {"duration_s", jd(base.sim.duration_s)},
      {"duration_override_s", jd(opt.duration_override_s)},
      {"psi_threshold_deg", jd(base.sim.psi_threshold_deg)},
      {"elevation_mask_rad", jd(base.sim.target.elevation_mask_rad)},
      {"reorient", t.reorient},
      {"deadline_s", jd(t.deadline_s)},
      {"ranges",
       {{"rate_max_rad_s", jd(R.rate_max_rad_s)},
        {"inertia_spread", jd(R.inertia_spread)},
        {"inertia_products", jd(R.inertia_products)},
        {"noise_scale_max", jd(R.noise_scale_max)},
        {"torque_scale_min", jd(R.torque_scale_min)},
        {"torque_scale_max", jd(R.torque_scale_max)},
        {"station_lat_max_deg", jd(R.station_lat_max_deg)},
        {"antipodal_cone_deg", jd(R.antipodal_cone_deg)},
        {"random_attitude", R.randomize_attitude},
        {"random_target", R.randomize_target}}},
      {"pass",
       {{"altitude_min_km", jd(P.altitude_min_km)},
        {"altitude_max_km", jd(P.altitude_max_km)},
        {"eccentricity_max", jd(P.eccentricity_max)},
        {"inclination_min_deg", jd(P.inclination_min_deg)},
        {"inclination_max_deg", jd(P.inclination_max_deg)},
        {"pre_aos_s", jd(P.pre_aos_s)},
        {"post_los_s", jd(P.post_los_s)},
        {"search_s", jd(P.search_s)}}},
  };
}

json summary_json(const Summary& s) {
  json passes = json::array();
  for (const Summary::Pass& p : s.passes) {
    passes.push_back({{"aos_s", jd(p.aos_s)},
                      {"los_s", jd(p.los_s)},
                      {"max_elevation_deg", jd(p.max_elevation_deg)},
                      {"worst_psi_deg", jd(p.worst_psi_deg)},
                      {"worst_psi_t_s", jd(p.worst_psi_t_s)},
                      {"psi_aos_deg", jd(p.psi_aos_deg)},
                      {"max_torque_Nm", jd(p.max_torque_Nm)},
                      {"saturated_steps", p.saturated_steps},
                      {"aos_in_run", p.aos_in_run},
                      {"los_in_run", p.los_in_run}});
  }
  return json{{"scenario", s.scenario},
              {"psi0_deg", jd(s.psi0_deg)},
              {"psi_final_deg", jd(s.psi_final_deg)},
              {"settled", s.settled},
              {"settle_time_s", jd(s.settle_time_s)},
              {"max_torque_Nm", jd(s.max_torque_Nm)},
              {"torque_energy", jd(s.torque_energy)},
              {"has_terminal", s.has_terminal},
              {"terminal_error_deg", jd(s.terminal_error_deg)},
              {"steps", s.steps},
              {"replies_missing", s.replies_missing},
              {"saturated_steps", s.saturated_steps},
              {"commands_refused", s.commands_refused},
              {"actuator_timeouts", s.actuator_timeouts},
              {"simulated_s", jd(s.simulated_s)},
              {"station", s.station},
              {"max_elevation_deg", jd(s.max_elevation_deg)},
              {"max_elevation_t_s", jd(s.max_elevation_t_s)},
              {"visible_s", jd(s.visible_s)},
              {"passes", passes}};
}

Summary summary_from(const json& j) {
  Summary s;
  s.scenario = j.at("scenario").get<std::string>();
  s.psi0_deg = gd(j.at("psi0_deg"));
  s.psi_final_deg = gd(j.at("psi_final_deg"));
  s.settled = j.at("settled").get<bool>();
  s.settle_time_s = gd(j.at("settle_time_s"));
  s.max_torque_Nm = gd(j.at("max_torque_Nm"));
  s.torque_energy = gd(j.at("torque_energy"));
  s.has_terminal = j.at("has_terminal").get<bool>();
  s.terminal_error_deg = gd(j.at("terminal_error_deg"));
  s.steps = j.at("steps").get<std::uint64_t>();
  s.replies_missing = j.at("replies_missing").get<std::uint64_t>();
  s.saturated_steps = j.at("saturated_steps").get<std::uint64_t>();
  s.commands_refused = j.at("commands_refused").get<std::uint64_t>();
  s.actuator_timeouts = j.at("actuator_timeouts").get<std::uint64_t>();
  s.simulated_s = gd(j.at("simulated_s"));
  s.station = j.at("station").get<bool>();
  s.max_elevation_deg = gd(j.at("max_elevation_deg"));
  s.max_elevation_t_s = gd(j.at("max_elevation_t_s"));
  s.visible_s = gd(j.at("visible_s"));
  for (const json& pj : j.at("passes")) {
    Summary::Pass p;
    p.aos_s = gd(pj.at("aos_s"));
    p.los_s = gd(pj.at("los_s"));
    p.max_elevation_deg = gd(pj.at("max_elevation_deg"));
    p.worst_psi_deg = gd(pj.at("worst_psi_deg"));
    p.worst_psi_t_s = gd(pj.at("worst_psi_t_s"));
    p.psi_aos_deg = gd(pj.at("psi_aos_deg"));
    p.max_torque_Nm = gd(pj.at("max_torque_Nm"));
    p.saturated_steps = pj.at("saturated_steps").get<std::uint64_t>();
    p.aos_in_run = pj.at("aos_in_run").get<bool>();
    p.los_in_run = pj.at("los_in_run").get<bool>();
    s.passes.push_back(p);
  }
  return s;
}

// What a case's run left (classify and classify_passes derive the rest).
json case_record(const CaseResult& c) {
  const CaseDraw& d = c.draw;
  json tracks = json::array();
  for (const PassTrack& tr : c.tracks) {
    tracks.push_back({{"psi_at_aos_deg", jd(tr.psi_at_aos_deg)},
                      {"visible_steps", tr.visible_steps},
                      {"saturated_steps", tr.saturated_steps},
                      {"first_saturated_s", jd(tr.first_saturated_s)}});
  }
  return json{
      {"case", c.index},
      {"seed", c.seed},
      {"ran", c.ran},
      {"error", c.error},
      {"plans_refused", c.plans_refused},
      {"summary", summary_json(c.summary)},
      {"draw",
       {{"rate_rad_s", jd(d.rate_rad_s)},
        {"noise_scale", jd(d.noise_scale)},
        {"torque_scale", jd(d.torque_scale)},
        {"redraws", d.redraws},
        {"a_m", jd(d.orbit.a_m)},
        {"e", jd(d.orbit.e)},
        {"i_rad", jd(d.orbit.i_rad)},
        {"raan_rad", jd(d.orbit.raan_rad)},
        {"argp_rad", jd(d.orbit.argp_rad)},
        {"mean_anomaly_rad", jd(d.orbit.mean_anomaly_rad)},
        {"altitude_km", jd(d.altitude_km)},
        {"station_lat_deg", jd(d.station_lat_deg)},
        {"station_lon_deg", jd(d.station_lon_deg)},
        {"theta0_draw_rad", jd(d.theta0_draw_rad)},
        {"start_offset_s", jd(d.start_offset_s)},
        {"theta0_rad", jd(d.theta0_rad)},
        {"predicted_aos_s", jd(d.predicted_aos_s)},
        {"predicted_los_s", jd(d.predicted_los_s)},
        {"predicted_max_elevation_deg", jd(d.predicted_max_elevation_deg)}}},
      {"duration_s", jd(c.duration_s)},
      {"tracks", tracks},
      {"on_target_s", jd(c.on_target_s)},
      {"acquired_s", jd(c.acquired_s)},
      {"psi_min_before_aos_deg", jd(c.psi_min_before_aos_deg)},
  };
}

CaseResult case_from(const json& j) {
  CaseResult c;
  c.index = j.at("case").get<std::uint64_t>();
  c.seed = j.at("seed").get<std::uint64_t>();
  c.ran = j.at("ran").get<bool>();
  c.error = j.at("error").get<std::string>();
  c.plans_refused = j.at("plans_refused").get<std::uint64_t>();
  c.summary = summary_from(j.at("summary"));
  const json& dj = j.at("draw");
  CaseDraw& d = c.draw;
  d.rate_rad_s = gd(dj.at("rate_rad_s"));
  d.noise_scale = gd(dj.at("noise_scale"));
  d.torque_scale = gd(dj.at("torque_scale"));
  d.redraws = dj.at("redraws").get<std::uint32_t>();
  d.orbit.a_m = gd(dj.at("a_m"));
  d.orbit.e = gd(dj.at("e"));
  d.orbit.i_rad = gd(dj.at("i_rad"));
  d.orbit.raan_rad = gd(dj.at("raan_rad"));
  d.orbit.argp_rad = gd(dj.at("argp_rad"));
  d.orbit.mean_anomaly_rad = gd(dj.at("mean_anomaly_rad"));
  d.altitude_km = gd(dj.at("altitude_km"));
  d.station_lat_deg = gd(dj.at("station_lat_deg"));
  d.station_lon_deg = gd(dj.at("station_lon_deg"));
  d.theta0_draw_rad = gd(dj.at("theta0_draw_rad"));
  d.start_offset_s = gd(dj.at("start_offset_s"));
  d.theta0_rad = gd(dj.at("theta0_rad"));
  d.predicted_aos_s = gd(dj.at("predicted_aos_s"));
  d.predicted_los_s = gd(dj.at("predicted_los_s"));
  d.predicted_max_elevation_deg = gd(dj.at("predicted_max_elevation_deg"));
  c.duration_s = gd(j.at("duration_s"));
  for (const json& tj : j.at("tracks")) {
    PassTrack tr;
    tr.psi_at_aos_deg = gd(tj.at("psi_at_aos_deg"));
    tr.visible_steps = tj.at("visible_steps").get<std::uint64_t>();
    tr.saturated_steps = tj.at("saturated_steps").get<std::uint64_t>();
    tr.first_saturated_s = gd(tj.at("first_saturated_s"));
    c.tracks.push_back(tr);
  }
  c.on_target_s = gd(j.at("on_target_s"));
  c.acquired_s = gd(j.at("acquired_s"));
  c.psi_min_before_aos_deg = gd(j.at("psi_min_before_aos_deg"));
  return c;
}

// Writes the shard file (to a temporary name, renamed when complete: a shard that died
// leaves no file under the final name).
int write_shard(const ScenarioSpec& base, const CampaignOptions& opt, const Tally& t,
                const std::vector<CaseResult>& results, const RunInfo& ri) {
  if (!create_out_dir(opt.out_dir)) {
    return 1;
  }
  const std::string path = opt.out_dir + "/" + shard_file_name(opt.shard, opt.shards);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    const json header = {{"format", kShardFormat},
                         {"version", kShardVersion},
                         {"shard", opt.shard},
                         {"shards", opt.shards},
                         {"case_count", results.size()},
                         {"host", host_name()},
                         {"jobs", ri.jobs},
                         {"wall_s", ri.wall_s},
                         {"wall_stopped", ri.wall_stopped},
                         {"max_wall_s", opt.max_wall_s},
                         {"campaign", campaign_identity(base, opt, t)}};
    f << header.dump() << '\n';
    for (const CaseResult& c : results) {
      f << case_record(c).dump() << '\n';
    }
    f << json{{"end", kShardFormat}, {"shard", opt.shard}, {"cases", results.size()}}.dump()
      << '\n';
    f.flush();
    if (!f) {
      std::fprintf(stderr, "acs_sim: %s: cannot write the shard file\n", tmp.c_str());
      std::filesystem::remove(tmp);
      return 1;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::fprintf(stderr, "acs_sim: %s: cannot rename to %s: %s\n", tmp.c_str(), path.c_str(),
                 ec.message().c_str());
    return 1;
  }
  std::uint64_t errors = 0;
  for (const CaseResult& c : results) {
    errors += c.ran ? 0 : 1;
  }
  if (opt.progress) {
    std::printf("campaign %s: shard %u/%u: %zu of %llu cases (%s), %u jobs, %.1f s wall, %llu "
                "errors -> %s (merge: acs_sim --merge-campaign %s)\n",
                base.name.c_str(), opt.shard, opt.shards, results.size(),
                static_cast<unsigned long long>(opt.cases), to_string(opt.kind), ri.jobs, ri.wall_s,
                static_cast<unsigned long long>(errors), path.c_str(), opt.out_dir.c_str());
  }
  if (ri.wall_stopped) {
    std::fprintf(stderr, "acs_sim: shard %u/%u stopped by --max-wall-s %g: cases not finished "
                         "are errors in the merged report\n", opt.shard, opt.shards, opt.max_wall_s);
  }
  return 0;
}

// The first field where two identities differ ("ranges.rate_max_rad_s"), "" if none.
std::string first_difference(const json& a, const json& b, const std::string& prefix,
                             std::string* va, std::string* vb) {
  for (auto it = a.begin(); it != a.end(); ++it) {
    const std::string name = prefix + it.key();
    if (!b.contains(it.key())) {
      *va = it.value().dump();
      *vb = "(missing)";
      return name;
    }
    const json& bv = b.at(it.key());
    if (it.value().is_object() && bv.is_object()) {
      const std::string d = first_difference(it.value(), bv, name + ".", va, vb);
      if (!d.empty()) return d;
    } else if (it.value() != bv) {
      *va = it.value().dump();
      *vb = bv.dump();
      return name;
    }
  }
  for (auto it = b.begin(); it != b.end(); ++it) {
    if (!a.contains(it.key())) {
      *va = "(missing)";
      *vb = it.value().dump();
      return prefix + it.key();
    }
  }
  return "";
}

struct ShardFile {
  std::string path;
  json header;
  std::uint32_t k = 0, m = 0;
};

bool is_shard_name(const std::string& n) {
  unsigned k = 0, m = 0;
  char tail[8] = {};
  return std::sscanf(n.c_str(), "campaign-shard-%u-of-%u.jsonl%7s", &k, &m, tail) == 2 &&
         n == shard_file_name(k, m);
}

[[noreturn]] void refuse(const std::string& why) { throw std::runtime_error(why); }

// Reads one header line (the first of the file).
ShardFile read_header(const std::string& path) {
  ShardFile s;
  s.path = path;
  std::ifstream f(path, std::ios::binary);
  if (!f) refuse(path + ": cannot read the shard file");
  std::string line;
  if (!std::getline(f, line) || line.empty()) refuse(path + ": empty: not a shard file");
  try {
    s.header = json::parse(line);
  } catch (const std::exception& ex) {
    refuse(path + ":1: not a shard header (not valid JSON: " + ex.what() + ")");
  }
  if (!s.header.is_object() || s.header.value("format", std::string()) != kShardFormat) {
    refuse(path + ":1: not an acs_sim campaign shard file (no \"format\": \"" + kShardFormat + "\")");
  }
  if (s.header.value("version", 0) != kShardVersion) {
    refuse(path + ":1: shard format version " + s.header.value("version", json()).dump() +
           ", this acs_sim reads version " + std::to_string(kShardVersion));
  }
  try {
    s.k = s.header.at("shard").get<std::uint32_t>();
    s.m = s.header.at("shards").get<std::uint32_t>();
    (void)s.header.at("campaign").at("cases").get<std::uint64_t>();
  } catch (const std::exception& ex) {
    refuse(path + ":1: bad shard header: " + ex.what());
  }
  if (s.m < 1 || s.m > kMaxShards || s.k < 1 || s.k > s.m) {
    refuse(path + ":1: shard " + std::to_string(s.k) + "/" + std::to_string(s.m) +
           " out of range (1 <= K <= M <= " + std::to_string(kMaxShards) + ")");
  }
  return s;
}

// The shard files among the inputs: directories (their campaign-shard-K-of-M.jsonl files, in
// name order) and files.
std::vector<std::string> shard_paths(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> here;
      for (const fs::directory_entry& e : fs::directory_iterator(in, ec)) {
        if (e.is_regular_file() && is_shard_name(e.path().filename().string())) {
          here.push_back(e.path().string());
        }
      }
      if (here.empty()) {
        refuse(in + ": no shard files (campaign-shard-K-of-M.jsonl) in this directory");
      }
      std::sort(here.begin(), here.end());
      out.insert(out.end(), here.begin(), here.end());
    } else if (fs::is_regular_file(in, ec)) {
      out.push_back(in);
    } else {
      refuse(in + ": no such shard file or directory");
    }
  }
  // The same file twice (a directory and a file in it, or a directory given twice).
  std::map<std::string, std::string> seen;
  for (const std::string& p : out) {
    std::error_code ec;
    const std::string canon = fs::weakly_canonical(p, ec).string();
    if (!seen.emplace(canon, p).second) {
      refuse(p + ": given twice (also as " + seen[canon] + ")");
    }
  }
  return out;
}

// Reads the case records of a shard into `results` (indexed by case), checking each case
// belongs to the shard, has its seed, appears once, and that the end record closes the file.
void read_cases(const ShardFile& s, std::uint64_t cases, std::uint64_t campaign_seed,
                bool pass_kind, std::vector<CaseResult>& results,
                std::vector<std::uint32_t>& owner) {
  std::ifstream f(s.path, std::ios::binary);
  std::string line;
  std::getline(f, line);  // the header, read before
  std::uint64_t lineno = 1, n = 0;
  bool ended = false;
  const std::string where = s.path + ":";
  while (std::getline(f, line)) {
    ++lineno;
    const std::string at = where + std::to_string(lineno) + ": ";
    if (ended) refuse(at + "data after the end record");
    if (f.eof()) {
      refuse(at + "truncated: the last line has no newline (the file was cut while written?)");
    }
    json j;
    try {
      j = json::parse(line);
    } catch (const std::exception& ex) {
      refuse(at + "not valid JSON (truncated or damaged shard file): " + ex.what());
    }
    if (j.contains("end")) {
      const std::uint64_t declared = j.value("cases", static_cast<std::uint64_t>(-1));
      if (declared != n) {
        refuse(at + "the end record counts " + std::to_string(declared) + " cases, the file has " +
               std::to_string(n));
      }
      ended = true;
      continue;
    }
    CaseResult c;
    try {
      c = case_from(j);
    } catch (const std::exception& ex) {
      refuse(at + "bad case record: " + ex.what());
    }
    if (c.index >= cases) {
      refuse(at + "case " + std::to_string(c.index) + " is outside the campaign's " +
             std::to_string(cases) + " cases");
    }
    if (!in_shard(c.index, s.k, s.m)) {
      refuse(at + "case " + std::to_string(c.index) + " does not belong to shard " +
             std::to_string(s.k) + "/" + std::to_string(s.m) + " (case i is in shard i mod M + 1)");
    }
    if (c.seed != case_seed(campaign_seed, c.index)) {
      refuse(at + "case " + std::to_string(c.index) + " has seed " + std::to_string(c.seed) +
             ", the campaign's case seed is " + std::to_string(case_seed(campaign_seed, c.index)));
    }
    if (pass_kind && c.ran && c.tracks.size() < c.summary.passes.size()) {
      refuse(at + "case " + std::to_string(c.index) + ": " + std::to_string(c.tracks.size()) +
             " pass tracks for " + std::to_string(c.summary.passes.size()) + " passes");
    }
    if (owner[c.index] != 0) {
      refuse(at + "case " + std::to_string(c.index) + " twice in the file");
    }
    owner[c.index] = s.k;
    results[c.index] = std::move(c);
    ++n;
  }
  if (!ended) {
    refuse(s.path + ": truncated: no end record after " + std::to_string(n) +
           " case records (the shard did not finish writing?)");
  }
  const std::uint64_t want = shard_size(cases, s.k, s.m);
  if (n != want) {
    refuse(s.path + ": " + std::to_string(n) + " case records, shard " + std::to_string(s.k) +
           "/" + std::to_string(s.m) + " of " + std::to_string(cases) + " cases has " +
           std::to_string(want));
  }
}

int merge_impl(const MergeOptions& mo) {
  const std::vector<std::string> paths = shard_paths(mo.inputs);
  std::vector<ShardFile> shards;
  for (const std::string& p : paths) {
    shards.push_back(read_header(p));
  }
  const ShardFile& ref = shards.front();
  const json& id = ref.header.at("campaign");
  for (const ShardFile& s : shards) {
    std::string va, vb;
    const std::string field = first_difference(s.header.at("campaign"), id, "", &va, &vb);
    if (!field.empty()) {
      refuse(s.path + ": a shard of another campaign: " + field + " = " + va + ", but " + vb +
             " in " + ref.path);
    }
    if (s.m != ref.m) {
      refuse(s.path + ": shard " + std::to_string(s.k) + "/" + std::to_string(s.m) + ", but " +
             ref.path + " is of " + std::to_string(ref.m) + " shards");
    }
  }
  std::vector<const ShardFile*> by_k(ref.m + 1, nullptr);
  for (const ShardFile& s : shards) {
    if (by_k[s.k] != nullptr) {
      refuse("shard " + std::to_string(s.k) + "/" + std::to_string(s.m) + " twice: " +
             by_k[s.k]->path + " and " + s.path);
    }
    by_k[s.k] = &s;
  }
  std::string missing;
  std::size_t n_missing = 0;
  for (std::uint32_t k = 1; k <= ref.m; ++k) {
    if (by_k[k] == nullptr) {
      if (n_missing < 10) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      ++n_missing;
    }
  }
  if (n_missing > 0) {
    refuse(std::to_string(n_missing) + " of " + std::to_string(ref.m) + " shards missing: " +
           missing + (n_missing > 10 ? ", ..." : "") + " (no campaign-shard-K-of-" +
           std::to_string(ref.m) + ".jsonl for them among the inputs; first shard read: " +
           ref.path + ")");
  }
  // The reports' inputs, from the campaign's parameters.
  ScenarioSpec base;
  CampaignOptions opt;
  Tally t;
  try {
    base.name = id.at("scenario").get<std::string>();
    base.path = id.at("scenario_file").get<std::string>();
    base.controller_config_path = id.at("controller_config_file").get<std::string>();
    base.sim.duration_s = gd(id.at("duration_s"));
    base.sim.psi_threshold_deg = gd(id.at("psi_threshold_deg"));
    base.sim.target.elevation_mask_rad = gd(id.at("elevation_mask_rad"));
    if (!parse_campaign_kind(id.at("campaign_kind").get<std::string>(), opt.kind)) {
      refuse(ref.path + ":1: unknown campaign_kind " + id.at("campaign_kind").dump());
    }
    opt.cases = id.at("cases").get<std::uint64_t>();
    opt.seed = id.at("campaign_seed").get<std::uint64_t>();
    opt.duration_override_s = gd(id.at("duration_override_s"));
    t.reorient = id.at("reorient").get<bool>();
    t.deadline_s = gd(id.at("deadline_s"));
    opt.deadline_s = t.deadline_s;
    const json& R = id.at("ranges");
    opt.ranges.rate_max_rad_s = gd(R.at("rate_max_rad_s"));
    opt.ranges.inertia_spread = gd(R.at("inertia_spread"));
    opt.ranges.inertia_products = gd(R.at("inertia_products"));
    opt.ranges.noise_scale_max = gd(R.at("noise_scale_max"));
    opt.ranges.torque_scale_min = gd(R.at("torque_scale_min"));
    opt.ranges.torque_scale_max = gd(R.at("torque_scale_max"));
    opt.ranges.station_lat_max_deg = gd(R.at("station_lat_max_deg"));
    opt.ranges.antipodal_cone_deg = gd(R.at("antipodal_cone_deg"));
    opt.ranges.randomize_attitude = R.at("random_attitude").get<bool>();
    opt.ranges.randomize_target = R.at("random_target").get<bool>();
    const json& P = id.at("pass");
    opt.pass.altitude_min_km = gd(P.at("altitude_min_km"));
    opt.pass.altitude_max_km = gd(P.at("altitude_max_km"));
    opt.pass.eccentricity_max = gd(P.at("eccentricity_max"));
    opt.pass.inclination_min_deg = gd(P.at("inclination_min_deg"));
    opt.pass.inclination_max_deg = gd(P.at("inclination_max_deg"));
    opt.pass.pre_aos_s = gd(P.at("pre_aos_s"));
    opt.pass.post_los_s = gd(P.at("post_los_s"));
    opt.pass.search_s = gd(P.at("search_s"));
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& ex) {
    refuse(ref.path + ":1: bad campaign parameters in the header: " + ex.what());
  }
  if (opt.cases == 0 || opt.cases > 10000000ull) {
    refuse(ref.path + ":1: campaign of " + std::to_string(opt.cases) + " cases (1..10000000)");
  }
  opt.out_dir = mo.out_dir;
  if (opt.out_dir.empty()) {
    std::error_code ec;
    opt.out_dir = std::filesystem::is_directory(mo.inputs.front(), ec)
                      ? mo.inputs.front()
                      : std::filesystem::path(mo.inputs.front()).parent_path().string();
    if (opt.out_dir.empty()) opt.out_dir = ".";
  }
  opt.plots = mo.plots;
  opt.progress = mo.progress;
  std::vector<CaseResult> results(opt.cases);
  std::vector<std::uint32_t> owner(opt.cases, 0);  // the shard a case was read from
  RunInfo ri;
  ri.jobs = 0;
  ri.shards = json::array();
  for (std::uint32_t k = 1; k <= ref.m; ++k) {
    const ShardFile& s = *by_k[k];
    read_cases(s, opt.cases, opt.seed, opt.kind == CampaignKind::kPasses, results, owner);
    opt.max_wall_s = std::max(k == 1 ? 0.0 : opt.max_wall_s, s.header.value("max_wall_s", 0.0));
    const unsigned jobs = s.header.value("jobs", 1u);
    const double wall = s.header.value("wall_s", 0.0);
    ri.jobs += jobs;
    ri.wall_s = std::max(ri.wall_s, wall);
    ri.wall_stopped = ri.wall_stopped || s.header.value("wall_stopped", false);
    ri.shards.push_back({{"shard", s.k},
                         {"file", s.path},
                         {"host", s.header.value("host", std::string())},
                         {"jobs", jobs},
                         {"cases", s.header.value("case_count", 0ull)},
                         {"wall_s", wall}});
  }
  if (opt.progress) {
    std::printf("merged %u shards of campaign %s (%llu cases); the shards' wall time is "
                "campaign_run.json's merged_shards, the longest shown below\n",
                ref.m, base.name.c_str(), static_cast<unsigned long long>(opt.cases));
  }
  return opt.kind == CampaignKind::kPasses ? finish_passes(base, opt, results, ri)
                                           : finish_stabilize(base, opt, results, t, ri);
}

}  // namespace

bool parse_shard(const std::string& s, std::uint32_t& k, std::uint32_t& m, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) {
      *error = "--shard " + s + ": " + why;
    }
    return false;
  };
  const std::size_t slash = s.find('/');
  auto number = [](const std::string& t, std::uint64_t& v) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    v = std::stoull(t);
    return true;
  };
  std::uint64_t kk = 0, mm = 0;
  if (slash == std::string::npos || !number(s.substr(0, slash), kk) ||
      !number(s.substr(slash + 1), mm)) {
    return fail("expected K/M, two whole numbers (shard K of M, K from 1), e.g. 3/8");
  }
  if (mm < 1 || mm > kMaxShards) {
    return fail("M must be 1.." + std::to_string(kMaxShards));
  }
  if (kk < 1 || kk > mm) {
    return fail("K must be 1.." + std::to_string(mm) +
                " (1-based: Slurm's SLURM_ARRAY_TASK_ID with --array=1-M)");
  }
  k = static_cast<std::uint32_t>(kk);
  m = static_cast<std::uint32_t>(mm);
  return true;
}

std::uint64_t shard_size(std::uint64_t n, std::uint32_t k, std::uint32_t m) {
  // Cases k − 1, k − 1 + m, ... below n.
  return n > k - 1 ? (n - k) / m + 1 : 0;
}

std::string shard_file_name(std::uint32_t k, std::uint32_t m) {
  return "campaign-shard-" + std::to_string(k) + "-of-" + std::to_string(m) + ".jsonl";
}

int run_campaign(const ScenarioSpec& base, const CampaignOptions& opt) {
  std::string why;
  if (!opt.ranges.validate(&why)) {
    std::fprintf(stderr, "acs_sim: %s\n", why.c_str());
    return 2;
  }
  const bool passes = opt.kind == CampaignKind::kPasses;
  if (passes && (!opt.pass.validate(&why) || !check_pass_base(base, opt.pass, &why))) {
    std::fprintf(stderr, "acs_sim: %s\n", why.c_str());
    return 2;
  }
  Tally t;
  if (!passes) {
    t.reorient = has_reorient(base);
    t.deadline_s = opt.deadline_s > 0.0 ? opt.deadline_s : base.sim.duration_s;
    if (t.deadline_s > base.sim.duration_s) {
      std::fprintf(stderr, "acs_sim: --campaign-deadline %g s is after the end of the run (%g s)\n",
                   t.deadline_s, base.sim.duration_s);
      return 2;
    }
  }
  if (opt.shards > 0 && (opt.shard < 1 || opt.shard > opt.shards)) {
    std::fprintf(stderr, "acs_sim: --shard %u/%u: K must be 1..M\n", opt.shard, opt.shards);
    return 2;
  }
  std::vector<std::uint64_t> indices;
  for (std::uint64_t k = 0; k < opt.cases; ++k) {
    if (opt.shards == 0 || in_shard(k, opt.shard, opt.shards)) {
      indices.push_back(k);
    }
  }
  RunInfo ri;
  ri.jobs = opt.jobs > 0 ? opt.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::vector<CaseResult> results;
  ri.wall_s = run_cases(base, opt, ri.jobs, indices, results);
  ri.wall_stopped = ri.wall_s > opt.max_wall_s;
  if (opt.shards > 0) {
    return write_shard(base, opt, t, results, ri);
  }
  return passes ? finish_passes(base, opt, results, ri) : finish_stabilize(base, opt, results, t, ri);
}

int merge_campaign(const MergeOptions& m) {
  try {
    return merge_impl(m);
  } catch (const std::runtime_error& ex) {
    std::fprintf(stderr, "acs_sim: --merge-campaign: %s\n", ex.what());
    return 2;
  }
}

}  // namespace acs::sim::app
