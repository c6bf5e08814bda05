// SPDX-License-Identifier: Apache-2.0
#include "runner.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "plots.hpp"
#include "summary.hpp"

namespace acs::sim::app {

namespace {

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

// The plots of a finished run: the exit code contribution (kExitRuntime if gnuplot failed).
int plot_run(const Options& o, const ScenarioSpec& spec, const Summary& s,
             std::vector<std::string>& pngs) {
  PlotRequest pr;
  pr.station = s.station;
  pr.elevation_mask_deg = spec.sim.target.elevation_mask_rad * 180.0 / 3.14159265358979323846;
  for (const Summary::Pass& p : s.passes) {
    pr.passes.push_back({p.aos_in_run ? p.aos_s : -1.0, p.los_in_run ? p.los_s : -1.0});
  }
  pr.out_dir = o.out_dir;
  pr.scenario = spec.name;
  pr.psi_threshold_deg = spec.sim.psi_threshold_deg;
  for (const TimedCommand& c : spec.sim.commands) {
    if (c.kind == TimedCommand::Kind::kReorient && c.t_s <= spec.sim.duration_s) {
      pr.has_plan = true;
      if (c.t1_s <= spec.sim.duration_s) {
        pr.t1_s.push_back(c.t1_s);
      }
    }
  }
  // The default limit (10 N m) is no part of the scenario: no line for it.
  pr.torque_limit_Nm = default_torque_limit(spec.sim.actuator)
                           ? 0.0
                           : spec.sim.actuator.torque_limit_Nm.maxCoeff();
  pr.psi_scale = o.psi_scale == "linear" ? PsiScale::kLinear
                 : o.psi_scale == "log"  ? PsiScale::kLog
                                         : PsiScale::kBoth;
  std::string msg;
  switch (make_plots(pr, pngs, msg)) {
    case PlotResult::kOk: break;
    case PlotResult::kSkipped:
      std::fprintf(stderr, "acs_sim: warning: %s\n", msg.c_str());
      break;
    case PlotResult::kFailed:
      std::fprintf(stderr, "acs_sim: plots: %s\n", msg.c_str());
      return kExitRuntime;
  }
  return kExitOk;
}

}  // namespace

int prepare_run(const Options& o, const ScenarioSpec& spec, ControllerPort& port, RunState& st) {
  std::string error;
  st.sim = std::make_unique<Simulation>();
  if (!st.sim->configure(spec.sim, port, &error)) {
    std::fprintf(stderr, "acs_sim: %s: %s\n", o.scenario_path.c_str(), error.c_str());
    return kExitBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "acs_sim: %s: cannot create the output directory: %s\n",
                 o.out_dir.c_str(), ec.message().c_str());
    return kExitRuntime;
  }
  if (!st.csv.open(o.out_dir + "/telemetry.csv", spec.sim.actuator,
                   spec.sim.target.kind == TargetSpec::Kind::kGroundStation, error)) {
    std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
    return kExitRuntime;
  }
  st.info.controller = o.controller;
  st.info.out_dir = o.out_dir;
  return -1;
}

void run_steps(const Options& o, const ScenarioSpec& spec, RunState& st) {
  Progress progress(!o.quiet && ::isatty(STDERR_FILENO) != 0, spec.name, spec.sim.duration_s);
  const Clock::time_point t0 = Clock::now();
  const auto wall_limit = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(o.max_wall_s));
  Simulation& sim = *st.sim;
  try {
    while (!sim.done()) {
      const StepRecord& r = sim.step();
      st.csv.write(r, st.injector != nullptr ? st.injector->last_step_faults() : 0u);
      st.t_last_s = r.t_s;
      progress.update(r.t_s, r.step);
      if (Clock::now() - t0 > wall_limit) {
        char why[200];
        std::snprintf(why, sizeof why,
                      "failed: stopped by --max-wall-s %g after %llu of %llu steps (the run had "
                      "taken %.1f s of wall time)",
                      o.max_wall_s, static_cast<unsigned long long>(r.step + 1),
                      static_cast<unsigned long long>(sim.total_steps()), seconds_since(t0));
        st.info.status = why;
        break;
      }
    }
  } catch (const std::exception& ex) {
    st.info.status = std::string("failed: ") + ex.what();
  }
  if (st.injector != nullptr) {
    st.injector->flush();  // samples still held back go out, so the accounting is complete
  }
  st.info.wall_s = seconds_since(t0);
  progress.finish(st.t_last_s);
}

int finish_run(const Options& o, const ScenarioSpec& spec, RunState& st,
               const std::function<void()>& print_extra) {
  std::string error;
  RunInfo& info = st.info;
  info.rows = st.csv.rows();
  int rc = info.status == "ok" ? kExitOk : kExitRuntime;
  if (!st.csv.close(error)) {
    std::fprintf(stderr, "acs_sim: %s/%s\n", o.out_dir.c_str(), error.c_str());
    rc = kExitRuntime;
  }
  const Summary s = st.sim->summary();
  if (!write_summary(o.out_dir + "/summary.json", spec, s, st.sim->sensors().counters(), info,
                     error)) {
    std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
    rc = kExitRuntime;
  }
  if (info.status != "ok") {
    std::fprintf(stderr, "acs_sim: %s: run %s at t = %.3f s\n", spec.name.c_str(),
                 info.status.c_str(), st.t_last_s);
  }
  std::vector<std::string> pngs;
  if (!o.no_plots && plot_run(o, spec, s, pngs) != kExitOk) {
    rc = kExitRuntime;
  }
  if (!o.quiet) {
    print_summary(spec, s, info);
    if (print_extra) {
      print_extra();
    }
    print_outputs_line(o.out_dir, pngs);
  }
  return rc;
}

}  // namespace acs::sim::app
