// acs_sim: runs a scenario (config/scenarios/*.toml) against the flight controller and writes
// telemetry.csv, summary.json and plots. Exit codes: 0 ok, 2 bad input (scenario,
// controller configuration, command line), 1 runtime failure.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#ifndef ACS_SIM_NO_DDS
#include "acs_sim/dds_port.hpp"
#endif
#include "acs_sim/fault_injector.hpp"
#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/scenario.hpp"
#include "acs_sim/simulation.hpp"
#include "campaign.hpp"
#include "faults_cli.hpp"
#include "outputs.hpp"
#include "plots.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitBadInput = 2;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Progress on stderr (only on a terminal): simulated time, %, speed × real time.
class Progress {
 public:
  Progress(bool enabled, std::string name, double total_s)
      : enabled_(enabled), name_(std::move(name)), total_s_(total_s) {}

  void update(double t_s, std::uint64_t step) {
    if (!enabled_ || (step & 63u) != 0) {
      return;
    }
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) {
      return;
    }
    last_ = now;
    draw(t_s);
  }
  void finish(double t_s) {
    if (!enabled_) {
      return;
    }
    draw(t_s);
    std::fputs("\n", stderr);
  }

 private:
  void draw(double t_s) {
    const double frac = total_s_ > 0.0 ? std::fmin(1.0, std::fmax(0.0, t_s / total_s_)) : 1.0;
    const int width = 30;
    const int filled = static_cast<int>(std::lround(frac * width));
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    const double wall = seconds_since(start_);
    const double speed = wall > 0.0 ? t_s / wall : 0.0;
    std::fprintf(stderr, "\r%s [%s] %5.1f %%  t = %.1f / %.1f s  x%.0f real time   ",
                 name_.c_str(), bar.c_str(), 100.0 * frac, t_s, total_s_, speed);
    std::fflush(stderr);
  }

  bool enabled_;
  std::string name_;
  double total_s_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_{};
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "acs_sim: runs a scenario against the attitude controller (the flight code, in process) "
      "and the reference plant.\nWrites telemetry.csv, summary.json and the plots psi.png, "
      "rates.png, q_B.png, torque.png into the output directory.",
      "acs_sim"};
  std::string scenario_path;
  double duration_s = 0.0;
  std::string out_dir;
  std::uint64_t seed = 0;
  bool quiet = false;
  bool no_plots = false;
  std::string controller = "in-process";
  std::string psi_scale = "both";
  int domain = -1;
  double time_scale = 1.0;
  double reply_timeout_s = 2.0;
  double connect_timeout_s = 30.0;
  std::string security_dir;

  app.add_option("--scenario", scenario_path, "Scenario file (TOML), e.g. config/scenarios/example1.toml")
      ->required()
      ->type_name("FILE");
  CLI::Option* duration_opt =
      app.add_option("--duration", duration_s,
                     "Simulated time in seconds; overrides [scenario] duration_s")
          ->type_name("S")
          ->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir,
                 "Output directory (created if missing); default out/<scenario name>")
      ->type_name("DIR");
  CLI::Option* seed_opt =
      app.add_option("--seed", seed, "Seed of the sensor noise generator; overrides [scenario] seed")
          ->type_name("N");
  app.add_flag("--quiet,-q", quiet,
               "No progress bar and no summary on stdout (errors and warnings still go to stderr)");
  app.add_flag("--no-plots", no_plots, "Do not run gnuplot (no PNG files)");
  bool print_controller_config = false;
  app.add_flag("--print-controller-config", print_controller_config,
               "Validate the scenario, print the path of the controller configuration it names "
               "(for starting acs_task with the same file) and exit");
  app.add_option("--controller", controller,
                 "Where the controller runs: in-process (linked in), dds-lockstep (acs_task "
                 "--lockstep over DDS: each sample waits for its torque; the simulator owns "
                 "time), dds-realtime (paced by the wall clock; acs_task on its own clock)")
      ->type_name("MODE")
      ->check(CLI::IsMember({"in-process", "dds-lockstep", "dds-realtime"}))
      ->capture_default_str();
  app.add_option("--domain", domain,
                 "DDS domain id 0..232 (default: [dds] domain_id of the controller config); "
                 "the task must use the same one and the same CYCLONEDDS_URI")
      ->type_name("N")
      ->check(CLI::Range(0, 232));
  app.add_option("--time-scale", time_scale,
                 "dds-realtime: simulated seconds per wall second")
      ->type_name("X")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  app.add_option("--reply-timeout", reply_timeout_s,
                 "dds-lockstep: wall seconds to wait for each torque before counting it missing")
      ->type_name("S")
      ->check(CLI::Range(0.001, 60.0))
      ->capture_default_str();
  app.add_option("--connect-timeout", connect_timeout_s,
                 "DDS modes: wall seconds to wait for acs_task to appear")
      ->type_name("S")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--security", security_dir,
                 "DDS modes: the DDS Security profile from this PKI folder (config/security/"
                 "make-pki.sh): the plant participant is DIR/actuator and applies TorqueCommands "
                 "only from the participant of DIR/controller/cert.pem; ModeCommands go out from "
                 "a participant DIR/operator in a child process (README \"DDS Security\")")
      ->type_name("DIR");
  app.add_option("--psi-scale", psi_scale, "Y axis of psi.png: both (linear and log panels), linear, log")
      ->type_name("SCALE")
      ->check(CLI::IsMember({"both", "linear", "log"}))
      ->capture_default_str();
  acs::sim::FaultConfig faults;
  acs::sim::app::add_fault_options(app, faults);

  // Monte Carlo campaign (in process).
  acs::sim::app::CampaignOptions campaign;
  std::uint64_t case_seed = 0;
  bool fixed_attitude = false;
  bool fixed_target = false;
  {
    const char* g = "Monte Carlo campaign (in process; see README)";
    acs::sim::app::CampaignRanges& r = campaign.ranges;
    app.add_option("--campaign", campaign.cases,
                   "Run N perturbed cases of the scenario and write campaign.json, campaign.csv "
                   "and settle_hist.png into --out")
        ->group(g)->type_name("N")->check(CLI::Range(1ull, 10000000ull));
    app.add_option("--jobs,-j", campaign.jobs, "Campaign threads (default: every core)")
        ->group(g)->type_name("J")->check(CLI::Range(1u, 256u));
    app.add_option("--campaign-seed", campaign.seed, "Campaign seed (default: the scenario's seed)")
        ->group(g)->type_name("S");
    app.add_option("--campaign-deadline", campaign.deadline_s,
                   "Psi must be below the threshold by this time (default: the run's end)")
        ->group(g)->type_name("S")->check(CLI::PositiveNumber);
    app.add_option("--case-seed", case_seed,
                   "Rerun one campaign case alone (with full outputs) from the seed in its report")
        ->group(g)->type_name("SEED");
    app.add_option("--campaign-rate-max", r.rate_max_rad_s, "Initial rate |w0| uniform in [0, X] rad/s")
        ->group(g)->capture_default_str();
    app.add_option("--campaign-inertia-spread", r.inertia_spread,
                   "Truth principal moments x U[1-X, 1+X] (the controller keeps its model)")
        ->group(g)->capture_default_str();
    app.add_option("--campaign-inertia-products", r.inertia_products,
                   "Truth products of inertia U[-X, X] x mean moment")->group(g)->capture_default_str();
    app.add_option("--campaign-noise-scale", r.noise_scale_max, "Every sensor noise sigma x U[0, X]")
        ->group(g)->capture_default_str();
    app.add_option("--campaign-torque-scale-min", r.torque_scale_min, "Torque limit x U[min, max]")
        ->group(g)->capture_default_str();
    app.add_option("--campaign-torque-scale-max", r.torque_scale_max, "Torque limit x U[min, max]")
        ->group(g)->capture_default_str();
    app.add_option("--campaign-lat-max", r.station_lat_max_deg,
                   "Ground station latitude within +-X deg (uniform on the sphere)")
        ->group(g)->capture_default_str();
    app.add_option("--campaign-antipodal-cone", r.antipodal_cone_deg,
                   "Stabilization cases with psi0 > 180 - X deg are reported apart")
        ->group(g)->capture_default_str();
    app.add_flag("--campaign-fixed-attitude", fixed_attitude,
                 "Keep the scenario's initial attitude and rate")->group(g);
    app.add_flag("--campaign-fixed-target", fixed_target, "Keep the scenario's target")->group(g);
  }
  app.footer(
      "Outputs: telemetry.csv (one row per control step, %.17g numbers; byte-identical for the "
      "same scenario and seed), summary.json, psi.png, rates.png, q_B.png, torque.png, plots.gp "
      "(the gnuplot script) and gnuplot.log.\n"
      "Exit status: 0 ok; 2 bad input (scenario, controller configuration or command line: "
      "reported as FILE:LINE:COLUMN: key: reason, before anything runs); 1 runtime failure.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }

  acs::sim::ScenarioSpec spec;
  std::string error;
  if (!acs::sim::load_scenario(scenario_path, spec, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitBadInput;
  }
  for (const std::string& w : spec.warnings) {
    std::fprintf(stderr, "acs_sim: warning: %s: %s\n", scenario_path.c_str(), w.c_str());
  }
  if (print_controller_config) {
    std::printf("%s\n", spec.controller_config_path.c_str());
    return kExitOk;
  }
  if (duration_opt->count() > 0) {
    spec.sim.duration_s = duration_s;
  }
  if (seed_opt->count() > 0) {
    spec.sim.seed = seed;
  }
  if (out_dir.empty()) {
    out_dir = "out/" + spec.name;
  }
  campaign.ranges.randomize_attitude = !fixed_attitude;
  campaign.ranges.randomize_target = !fixed_target;
  if (campaign.cases > 0 || case_seed != 0) {
    if (controller != "in-process" || faults.any()) {
      std::fprintf(stderr, "acs_sim: --campaign/--case-seed run in process, without --fault-*\n");
      return kExitBadInput;
    }
    if (!campaign.ranges.validate(&error)) {
      std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
      return kExitBadInput;
    }
  }
  if (campaign.cases > 0) {
    if (case_seed != 0) {
      std::fprintf(stderr, "acs_sim: --campaign and --case-seed exclude each other\n");
      return kExitBadInput;
    }
    if (seed_opt->count() == 0 && app.count("--campaign-seed") == 0) {
      campaign.seed = spec.sim.seed;
    }
    campaign.out_dir = out_dir;
    campaign.progress = !quiet;
    campaign.plots = !no_plots;
    const int crc = acs::sim::app::run_campaign(spec, campaign);
    return crc == 2 ? kExitBadInput : crc;
  }
  if (case_seed != 0) {
    acs::sim::ScenarioSpec one;
    if (!acs::sim::app::perturb_case(spec, campaign.ranges, case_seed, one, &error)) {
      std::fprintf(stderr, "acs_sim: --case-seed %llu: %s\n",
                   static_cast<unsigned long long>(case_seed), error.c_str());
      return kExitBadInput;
    }
    spec = one;
  }

  if (faults.any()) {
    std::string why;
    if (controller != "dds-lockstep") {
      std::fprintf(stderr, "acs_sim: --fault-*: fault injection needs --controller dds-lockstep "
                           "(got %s): its accounting is exact only when the simulator owns time\n",
                   controller.c_str());
      return kExitBadInput;
    }
    if (!faults.validate(&why)) {
      std::fprintf(stderr, "acs_sim: --fault-*: %s\n", why.c_str());
      return kExitBadInput;
    }
    // Up to delay_max held samples, the current one and its duplicate can go out in one step:
    // the reader must keep them all (KEEP_LAST), or DDS itself would drop some uncounted.
    const std::uint32_t need = faults.delay_steps_max + 3;
    if (spec.task.dds.history_depth < need) {
      std::fprintf(stderr, "acs_sim: --fault-*: %s: dds.history_depth = %u is too small for fault "
                           "injection with --fault-delay-max %u: needs >= %u\n",
                   spec.controller_config_path.c_str(), spec.task.dds.history_depth,
                   faults.delay_steps_max, need);
      return kExitBadInput;
    }
  }

  // The controller: linked in, or acs_task across DDS.
  acs::sim::InProcessPort local;
  acs::sim::ControllerPort* port = &local;
  const bool use_dds = controller != "in-process";
#ifdef ACS_SIM_NO_DDS
  if (use_dds) {
    std::fprintf(stderr, "acs_sim: --controller %s: this build has no DDS (ACS_WITH_DDS=OFF)\n",
                 controller.c_str());
    return kExitBadInput;
  }
#else
  acs::sim::DdsPort remote;
#endif
  acs::sim::app::RunInfo info;
  if (!use_dds) {
    if (!local.configure(spec.task.controller)) {
      std::fprintf(stderr, "%s: the controller rejects this configuration\n",
                   spec.controller_config_path.c_str());
      return kExitBadInput;
    }
  }
#ifndef ACS_SIM_NO_DDS
  else {
    acs::sim::DdsPortConfig pc;
    pc.lockstep = controller == "dds-lockstep";
    pc.domain_id = domain >= 0 ? static_cast<std::uint32_t>(domain) : spec.task.dds.domain_id;
    pc.qos = spec.task.dds;
    pc.reply_timeout_s = reply_timeout_s;
    pc.connect_timeout_s = connect_timeout_s;
    pc.time_scale = time_scale;
    pc.control_period_s = spec.sim.control_period_s;
    if (!security_dir.empty() && !acs::sim::DdsPort::prepare_security(security_dir, pc, &error)) {
      std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
      return kExitBadInput;
    }
    if (!quiet) {
      std::fprintf(stderr, "acs_sim: waiting for acs_task on DDS domain %u ...\n", pc.domain_id);
    }
    if (!remote.open(pc, &error)) {
      std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
      return kExitRuntime;
    }
    port = &remote;
    info.dds.present = true;
    info.dds.lockstep = pc.lockstep;
    info.dds.domain_id = pc.domain_id;
    info.dds.secure = pc.secure;
    if (pc.secure) {
      char prefix[13];
      acs::task::format_prefix(pc.plant_security.pin_prefix, prefix);
      info.dds.pinned_controller_prefix = prefix;
    }
  }
#endif
  if (!security_dir.empty() && !use_dds) {
    std::fprintf(stderr, "acs_sim: --security needs --controller dds-lockstep or dds-realtime\n");
    return kExitBadInput;
  }
  acs::sim::FaultInjectingPort injector;
  const bool inject = faults.any();
  if (inject) {
    if (!injector.configure(faults, *port, &error)) {
      std::fprintf(stderr, "acs_sim: --fault-*: %s\n", error.c_str());
      return kExitBadInput;
    }
    port = &injector;
  }
  auto sim = std::make_unique<acs::sim::Simulation>();
  if (!sim->configure(spec.sim, *port, &error)) {
    std::fprintf(stderr, "acs_sim: %s: %s\n", scenario_path.c_str(), error.c_str());
    return kExitBadInput;
  }

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "acs_sim: %s: cannot create the output directory: %s\n",
                 out_dir.c_str(), ec.message().c_str());
    return kExitRuntime;
  }
  acs::sim::app::TelemetryWriter csv;
  if (!csv.open(out_dir + "/telemetry.csv", spec.sim.actuator, error)) {
    std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
    return kExitRuntime;
  }

  // The run.
  info.controller = controller;
  info.out_dir = out_dir;
  Progress progress(!quiet && ::isatty(STDERR_FILENO) != 0, spec.name, spec.sim.duration_s);
  const Clock::time_point t0 = Clock::now();
  double t_last = 0.0;
  try {
    while (!sim->done()) {
      const acs::sim::StepRecord& r = sim->step();
      csv.write(r, inject ? injector.last_step_faults() : 0u);
      t_last = r.t_s;
      progress.update(r.t_s, r.step);
    }
  } catch (const std::exception& ex) {
    info.status = std::string("failed: ") + ex.what();
  }
  if (inject) {
    injector.flush();  // samples still held back go out, so the accounting is complete
  }
  info.wall_s = seconds_since(t0);
  progress.finish(t_last);
#ifndef ACS_SIM_NO_DDS
  if (use_dds) {
    remote.drain_health(0.3);
    const acs::sim::DdsPortStats& st = remote.stats();
    acs::sim::app::DdsInfo& d = info.dds;
    d.samples_sent = st.samples_sent;
    d.replies = st.replies;
    d.reply_timeouts = st.reply_timeouts;
    d.unmatched_replies = st.unmatched_replies;
    std::vector<double> rt = st.round_trip_s;
    if (!rt.empty()) {
      std::sort(rt.begin(), rt.end());
      auto q = [&rt](double p) {
        return rt[static_cast<std::size_t>(std::floor(p * static_cast<double>(rt.size() - 1)))];
      };
      d.round_trip_p50_s = q(0.50);
      d.round_trip_p99_s = q(0.99);
      d.round_trip_max_s = rt.back();
    }
    d.cycles_per_s = info.wall_s > 0.0 ? static_cast<double>(st.replies) / info.wall_s : 0.0;
    d.have_health = st.have_health;
    if (st.have_health) {
      const acs_msg_ControllerHealth& h = st.last_health;
      d.task_cycles = h.cycles;
      d.task_cycle_slips = h.cycle_slips;
      d.task_max_exec_s = static_cast<double>(h.max_exec_ns) * 1e-9;
      d.task_max_wake_late_s = static_cast<double>(h.max_wake_late_ns) * 1e-9;
      d.task_samples_received = h.samples_received;
      d.task_samples_stale = h.samples_stale;
      d.task_samples_rejected = h.samples_rejected;
      d.task_samples_out_of_order = h.samples_out_of_order;
      d.task_samples_missing = h.samples_missing;
      d.task_commands_accepted = h.commands_accepted;
      d.task_commands_rejected = h.commands_rejected;
      d.task_link_losses = h.link_losses;
      d.task_safe_entries = h.safe_entries;
      d.task_commands_refused_sender = h.commands_refused_sender;
    }
    d.torques_refused_sender = st.torques_refused;
    d.torque_writers_refused = st.torque_writers_refused;
  }
#endif
  bool faults_match = true;
  acs::sim::app::TaskCounts task_counts;
  bool have_task_counts = false;
#ifndef ACS_SIM_NO_DDS
  if (inject && info.dds.have_health) {
    have_task_counts = true;
    task_counts.samples_received = info.dds.task_samples_received;
    task_counts.samples_rejected = info.dds.task_samples_rejected;
    task_counts.samples_out_of_order = info.dds.task_samples_out_of_order;
    task_counts.samples_missing = info.dds.task_samples_missing;
    task_counts.link_losses = info.dds.task_link_losses;
  }
#endif
  if (inject) {
    const acs::sim::app::TaskCounts* tc = have_task_counts ? &task_counts : nullptr;
    info.extra["faults"] = acs::sim::app::fault_report(injector.counts(), tc);
    faults_match = info.extra["faults"]["counts_match"].get<bool>();
  }
  info.rows = csv.rows();
  if (inject && !faults_match && info.status == "ok") {
    info.status = "failed: the task's counts do not match the injected faults (summary.json faults)";
  }
  int rc = info.status == "ok" ? kExitOk : kExitRuntime;
  if (!csv.close(error)) {
    std::fprintf(stderr, "acs_sim: %s/%s\n", out_dir.c_str(), error.c_str());
    rc = kExitRuntime;
  }
  const acs::sim::Summary s = sim->summary();
  if (!acs::sim::app::write_summary(out_dir + "/summary.json", spec, s, sim->sensors().counters(),
                                    info, error)) {
    std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
    rc = kExitRuntime;
  }
  if (rc != kExitOk && info.status != "ok") {
    std::fprintf(stderr, "acs_sim: %s: run %s at t = %.3f s\n", spec.name.c_str(),
                 info.status.c_str(), t_last);
  }

  // Plots.
  std::vector<std::string> pngs;
  if (!no_plots) {
    acs::sim::app::PlotRequest pr;
    pr.out_dir = out_dir;
    pr.scenario = spec.name;
    pr.psi_threshold_deg = spec.sim.psi_threshold_deg;
    for (const acs::sim::TimedCommand& c : spec.sim.commands) {
      if (c.kind == acs::sim::TimedCommand::Kind::kReorient && c.t_s <= spec.sim.duration_s) {
        pr.has_plan = true;
        if (c.t1_s <= spec.sim.duration_s) {
          pr.t1_s.push_back(c.t1_s);
        }
      }
    }
    const double lim = spec.sim.actuator.torque_limit_Nm.maxCoeff();
    pr.torque_limit_Nm = lim < 1e6 ? lim : 0.0;
    pr.psi_scale = psi_scale == "linear" ? acs::sim::app::PsiScale::kLinear
                   : psi_scale == "log"  ? acs::sim::app::PsiScale::kLog
                                         : acs::sim::app::PsiScale::kBoth;
    std::string msg;
    switch (acs::sim::app::make_plots(pr, pngs, msg)) {
      case acs::sim::app::PlotResult::kOk: break;
      case acs::sim::app::PlotResult::kSkipped:
        std::fprintf(stderr, "acs_sim: warning: %s\n", msg.c_str());
        break;
      case acs::sim::app::PlotResult::kFailed:
        std::fprintf(stderr, "acs_sim: plots: %s\n", msg.c_str());
        rc = kExitRuntime;
        break;
    }
  }

  if (!quiet) {
    const double speed = info.wall_s > 0.0 ? s.simulated_s / info.wall_s : 0.0;
    std::printf("%s: %llu steps, %.1f s simulated in %.3f s wall (%.0f simulated s per wall s)%s\n",
                spec.name.c_str(), static_cast<unsigned long long>(s.steps), s.simulated_s,
                info.wall_s, speed, info.status == "ok" ? "" : (" -- " + info.status).c_str());
    std::printf("  psi0          %.6f deg\n", s.psi0_deg);
    std::printf("  final psi     %.3e deg\n", s.psi_final_deg);
    std::printf("  settle time   %s (psi stays below %g deg)\n",
                s.settled ? fmt("%.1f s", s.settle_time_s).c_str() : "not settled",
                spec.sim.psi_threshold_deg);
    std::printf("  peak torque   %.6g N m (saturated steps %llu, energy %.6g N^2 m^2 s)\n",
                s.max_torque_Nm, static_cast<unsigned long long>(s.saturated_steps),
                s.torque_energy);
    std::printf("  terminal err  %s\n",
                s.has_terminal ? fmt("%.3e deg at t1", s.terminal_error_deg).c_str()
                               : "none (no REORIENT ending in the run)");
    if (info.dds.present) {
      const acs::sim::app::DdsInfo& d = info.dds;
      if (d.lockstep) {
        std::printf("  round trips   %llu (timeouts %llu), sample->torque p50 %.1f us, p99 %.1f us, "
                    "max %.1f us; %.0f cycles/s\n",
                    static_cast<unsigned long long>(d.replies),
                    static_cast<unsigned long long>(d.reply_timeouts), d.round_trip_p50_s * 1e6,
                    d.round_trip_p99_s * 1e6, d.round_trip_max_s * 1e6, d.cycles_per_s);
      } else {
        std::printf("  torques       %llu received for %llu samples (realtime)\n",
                    static_cast<unsigned long long>(d.replies),
                    static_cast<unsigned long long>(d.samples_sent));
      }
      if (d.have_health) {
        std::printf("  task health   cycles %llu, cycle slips %llu, max exec %.1f us, samples "
                    "rejected %llu / stale %llu / out of order %llu / missing %llu, link losses "
                    "%llu\n",
                    static_cast<unsigned long long>(d.task_cycles),
                    static_cast<unsigned long long>(d.task_cycle_slips), d.task_max_exec_s * 1e6,
                    static_cast<unsigned long long>(d.task_samples_rejected),
                    static_cast<unsigned long long>(d.task_samples_stale),
                    static_cast<unsigned long long>(d.task_samples_out_of_order),
                    static_cast<unsigned long long>(d.task_samples_missing),
                    static_cast<unsigned long long>(d.task_link_losses));
      }
      if (d.secure) {
        std::printf("  security      DDS Security profile; refused: %llu TorqueCommands from %u "
                    "writers not the controller (%s...), task: %llu ModeCommands not from the "
                    "operator\n",
                    static_cast<unsigned long long>(d.torques_refused_sender),
                    d.torque_writers_refused, d.pinned_controller_prefix.c_str(),
                    static_cast<unsigned long long>(d.task_commands_refused_sender));
      }
    }
    if (inject) {
      (void)acs::sim::app::print_fault_table(injector.counts(),
                                             have_task_counts ? &task_counts : nullptr);
    }
    std::printf("  outputs       %s/ (telemetry.csv, summary.json%s)\n", out_dir.c_str(),
                pngs.empty() ? "" : ", psi.png, rates.png, q_B.png, torque.png");
  }
  return rc;
}
