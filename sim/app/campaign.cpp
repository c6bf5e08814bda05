#include "campaign.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <thread>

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
};

std::string fmt_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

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

std::uint64_t case_seed(std::uint64_t campaign_seed, std::uint64_t k) {
  return splitmix64(splitmix64(campaign_seed) ^ (k + 1));
}

bool perturb_case(const ScenarioSpec& base, const CampaignRanges& r, std::uint64_t seed,
                  ScenarioSpec& out, std::string* error) {
  out = base;
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double lo, double hi) { return lo + (hi - lo) * u(g); };
  SimulationConfig& sim = out.sim;
  ControllerParams& ctl = out.task.controller;

  if (r.randomize_attitude) {
    sim.initial.lambda_IB = random_attitude(g);
    sim.initial.omega_BI_B = random_unit(g) * U(0.0, r.rate_max_rad_s);
  }
  if (r.randomize_target) {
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
  SensorConfig& sc = sim.sensors;
  sc.gyro.noise_sigma_rad_s *= ns;
  sc.gyro.bias_walk_sigma_rad_s_sqrt_s *= ns;
  sc.star_tracker.noise_sigma_rad *= ns;
  sc.direction.noise_sigma_rad *= ns;
  sc.navigation.position_sigma_m *= ns;
  sc.navigation.velocity_sigma_m_s *= ns;
  const double ts = U(r.torque_scale_min, r.torque_scale_max);
  ctl.torque_limit_B_Nm *= ts;
  if (!default_torque_limit(sim.actuator)) {  // a scenario's own actuator scales with it
    sim.actuator.torque_limit_Nm *= ts;
  }
  sim.seed = seed;
  const ValidationResult v = validate(ctl);
  if (v.status != Status::kOk) {
    if (error != nullptr) *error = std::string("perturbed controller parameters rejected: ") + v.field;
    return false;
  }
  return true;
}

namespace {

using json = nlohmann::ordered_json;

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
  double pct(double p) const {
    return settle.empty()
               ? 0.0
               : settle[static_cast<std::size_t>(p * static_cast<double>(settle.size() - 1))];
  }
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
  ScenarioSpec spec;
  std::string err;
  if (!perturb_case(base, opt.ranges, cr.seed, spec, &err)) {
    cr.error = err;
    return;
  }
  InProcessPort port;
  auto sim = std::make_unique<Simulation>();
  if (!port.configure(spec.task.controller) || !sim->configure(spec.sim, port, &err)) {
    cr.error = err.empty() ? "controller configuration rejected" : err;
    return;
  }
  try {
    while (!sim->done()) {
      const StepRecord& r = sim->step();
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

// Every case on `jobs` threads, with a progress bar on a terminal; returns the wall time.
double run_cases(const ScenarioSpec& base, const CampaignOptions& opt, unsigned jobs,
                 std::vector<CaseResult>& results) {
  std::atomic<std::uint64_t> next{0}, done{0};
  const auto t0 = std::chrono::steady_clock::now();
  const auto wall_deadline =
      t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double>(opt.max_wall_s));
  auto worker = [&]() {
    for (;;) {
      const std::uint64_t k = next.fetch_add(1);
      if (k >= opt.cases) {
        return;
      }
      run_case(base, opt, k, wall_deadline, results[k]);
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < jobs; ++j) {
    pool.emplace_back(worker);
  }
  const bool tty = opt.progress && ::isatty(STDERR_FILENO) != 0;
  while (done.load() < opt.cases) {
    if (tty) {
      const double frac = static_cast<double>(done.load()) / static_cast<double>(opt.cases);
      const int filled = static_cast<int>(frac * 30.0);
      std::fprintf(stderr, "\rcampaign %s [%s%s] %llu / %llu cases   ", base.name.c_str(),
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(30 - filled), '.').c_str(),
                   static_cast<unsigned long long>(done.load()),
                   static_cast<unsigned long long>(opt.cases));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : pool) {
    t.join();
  }
  if (tty) {
    std::fprintf(stderr, "\rcampaign %s [%s] %llu / %llu cases\n", base.name.c_str(),
                 std::string(30, '#').c_str(), static_cast<unsigned long long>(opt.cases),
                 static_cast<unsigned long long>(opt.cases));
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
                {"rerun", "acs_sim --scenario " + base.path + " --case-seed " + std::to_string(c.seed) +
                              " " + (opt.ranges.randomize_attitude ? "" : "--campaign-fixed-attitude ") +
                              "(same --campaign-* ranges)"}};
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
      {"kind", t.reorient ? "reorientation (Theorem 2)" : "stabilization (Theorem 1)"},
      {"cases", opt.cases},
      {"campaign_seed", opt.seed},
      {"jobs", t.jobs},
      {"wall_s", t.wall_s},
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
  const std::string cmd = "gnuplot '" + opt.out_dir + "/settle_hist.gp' > '" + opt.out_dir +
                          "/gnuplot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "acs_sim: warning: gnuplot failed (see %s/gnuplot.log): no settle_hist.png\n",
                 opt.out_dir.c_str());
  }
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
  std::printf("  worst cases   (rerun one: acs_sim --scenario %s --case-seed SEED, same --campaign-* ranges)\n",
              base.path.c_str());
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

}  // namespace

int run_campaign(const ScenarioSpec& base, const CampaignOptions& opt) {
  std::string why;
  if (!opt.ranges.validate(&why)) {
    std::fprintf(stderr, "acs_sim: %s\n", why.c_str());
    return 2;
  }
  Tally t;
  t.reorient = has_reorient(base);
  t.deadline_s = opt.deadline_s > 0.0 ? opt.deadline_s : base.sim.duration_s;
  if (t.deadline_s > base.sim.duration_s) {
    std::fprintf(stderr, "acs_sim: --campaign-deadline %g s is after the end of the run (%g s)\n",
                 t.deadline_s, base.sim.duration_s);
    return 2;
  }
  t.jobs = opt.jobs > 0 ? opt.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::vector<CaseResult> results(opt.cases);
  t.wall_s = run_cases(base, opt, t.jobs, results);
  classify(results, opt, base.sim.psi_threshold_deg, t);

  std::error_code ec;
  std::filesystem::create_directories(opt.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "acs_sim: %s: cannot create the output directory: %s\n",
                 opt.out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  write_case_table(opt.out_dir + "/campaign.csv", results);
  write_report(opt.out_dir + "/campaign.json", base, opt, results, t);
  if (opt.plots && !t.settle.empty()) {
    plot_settle_times(base, opt, t);
  }
  print_table(base, opt, t);
  if (t.wall_s > opt.max_wall_s) {
    std::fprintf(stderr, "acs_sim: campaign %s stopped by --max-wall-s %g: cases not finished are "
                         "errors\n", base.name.c_str(), opt.max_wall_s);
  }
  return t.passed == t.counted && t.errors == 0 ? 0 : 1;
}

}  // namespace acs::sim::app
