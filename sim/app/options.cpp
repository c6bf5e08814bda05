// SPDX-License-Identifier: Apache-2.0
#include "options.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "acs/version.hpp"
#include "faults_cli.hpp"

namespace acs::sim::app {

namespace {

std::string fmt_g(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

void add_campaign_options(CLI::App& app, Options& o) {
  const char* g = "Monte Carlo campaign (in process; see docs/campaigns.md)";
  CampaignOptions& c = o.campaign;
  CampaignRanges& r = c.ranges;
  app.add_option("--campaign", c.cases,
                 "Run N perturbed cases of the scenario and write campaign.json, campaign.csv "
                 "and a histogram (settle_hist.png, or pass_psi_hist.png) into --out")
      ->group(g)->type_name("N")->check(CLI::Range(1ull, 10000000ull));
  app.add_option("--jobs,-j", c.jobs, "Campaign threads (default: every core)")
      ->group(g)->type_name("J")->check(CLI::Range(1u, 256u));
  app.add_option("--campaign-seed", c.seed, "Campaign seed (default: the scenario's seed)")
      ->group(g)->type_name("S");
  app.add_option("--campaign-deadline", c.deadline_s,
                 "Psi must be below the threshold by this time (default: the run's end)")
      ->group(g)->type_name("S")->check(CLI::Range(1e-9, kMaxDurationS));
  app.add_option("--case-seed", o.case_seed,
                 "Rerun one campaign case alone (with full outputs) from the seed in its report; "
                 "with the kind and the same non-default campaign options (the report's rerun "
                 "command has them)")
      ->group(g)->type_name("SEED");
  app.add_option("--shard", o.shard,
                 "With --campaign N: run only the cases of shard K of M (case i, 0-based, is in "
                 "shard i mod M + 1; K from 1, e.g. SLURM_ARRAY_TASK_ID) and write "
                 "campaign-shard-K-of-M.jsonl into --out instead of the report (merge the shards "
                 "with --merge-campaign; docs/campaigns.md)")
      ->group(g)->type_name("K/M");
  app.add_option("--merge-campaign", o.merge_inputs,
                 "Merge the shard files in these directories (or these shard files) into "
                 "campaign.json, campaign.csv and the histogram, as the single run writes them; "
                 "into --out (default: the first directory). No --scenario: the shards name it")
      ->group(g)->type_name("DIR")->expected(1, -1);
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
  app.add_flag("--campaign-fixed-attitude", o.fixed_attitude,
               "Keep the scenario's initial attitude and rate")->group(g);
  app.add_flag("--campaign-fixed-target", o.fixed_target, "Keep the scenario's target")->group(g);

  // The pass kind (docs/campaigns.md).
  PassRanges& p = c.pass;
  app.add_option("--campaign-kind", o.campaign_kind,
                 "stabilize: perturb the scenario, success = psi settles by the deadline (or the "
                 "Theorem 2 terminal error for a scenario with a REORIENT); passes: also draw "
                 "orbit, station and epoch, run each case over its first ground-station pass, "
                 "success = worst psi <= the threshold while visible (needs a ground station)")
      ->group(g)->type_name("KIND")->check(CLI::IsMember({"stabilize", "passes"}))
      ->capture_default_str();
  app.add_option("--campaign-altitude-min-km", p.altitude_min_km,
                 "passes: altitude U[min, max] km above the plant's Earth radius")
      ->group(g)->capture_default_str();
  app.add_option("--campaign-altitude-max-km", p.altitude_max_km,
                 "passes: altitude U[min, max] km")->group(g)->capture_default_str();
  app.add_option("--campaign-eccentricity-max", p.eccentricity_max, "passes: e U[0, X]")
      ->group(g)->capture_default_str();
  app.add_option("--campaign-inclination-min-deg", p.inclination_min_deg,
                 "passes: inclination U[min, max] deg")->group(g)->capture_default_str();
  app.add_option("--campaign-inclination-max-deg", p.inclination_max_deg,
                 "passes: inclination U[min, max] deg")->group(g)->capture_default_str();
  app.add_option("--campaign-pre-aos-s", p.pre_aos_s,
                 "passes: each run starts this long before its AOS (time to acquire from the "
                 "initial attitude; docs/campaigns.md)")->group(g)->capture_default_str();
  app.add_option("--campaign-post-los-s", p.post_los_s,
                 "passes: each run ends this long after its LOS")->group(g)->capture_default_str();
  app.add_option("--campaign-pass-search-s", p.search_s,
                 "passes: a draw whose first AOS is not found within this is redrawn")
      ->group(g)->capture_default_str();
}

// Options only for one campaign kind.
const char* const kPassOnly[] = {"--campaign-altitude-min-km",     "--campaign-altitude-max-km",
                                 "--campaign-eccentricity-max",    "--campaign-inclination-min-deg",
                                 "--campaign-inclination-max-deg", "--campaign-pre-aos-s",
                                 "--campaign-post-los-s",          "--campaign-pass-search-s"};
const char* const kStabilizeOnly[] = {"--campaign-deadline", "--campaign-antipodal-cone"};
const char* const kCampaignOnly[] = {
    "--jobs",  "--campaign-seed", "--campaign-deadline", "--campaign-rate-max",
    "--campaign-inertia-spread", "--campaign-inertia-products", "--campaign-noise-scale",
    "--campaign-torque-scale-min", "--campaign-torque-scale-max", "--campaign-lat-max",
    "--campaign-antipodal-cone", "--campaign-fixed-attitude", "--campaign-fixed-target",
    "--campaign-kind", "--shard"};

std::string join_names(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& n : v) {
    s += (s.empty() ? "" : ", ") + n;
  }
  return s;
}

}  // namespace

int parse_options(int argc, char** argv, Options& o) {
  CLI::App app{
      "acs_sim: runs a scenario against the attitude controller (the flight code, in process) "
      "and the reference plant.\nWrites telemetry.csv, summary.json and the plots psi.png, "
      "rates.png, q_B.png, torque.png into the output directory.",
      "acs_sim"};
  // Before the required --scenario is checked (CLI11 runs the flag's callback first): prints
  // "acs_sim <version> (git <describe>)" on stdout and exits 0.
  app.set_version_flag("--version", std::string("acs_sim ") + acs::build_description(),
                       "Print the version (and the git description of the build) and exit");
  app.add_option("--scenario", o.scenario_path,
                 "Scenario file (TOML), e.g. config/scenarios/example1.toml (required, except "
                 "with --merge-campaign)")
      ->type_name("FILE");
  CLI::Option* duration_opt =
      app.add_option("--duration", o.duration_s,
                     "Simulated time in seconds; overrides [scenario] duration_s (at most 1e8 s, "
                     "the scenario's own bound)")
          ->type_name("S")
          ->check(CLI::PositiveNumber);
  app.add_option("--out", o.out_dir,
                 "Output directory (created if missing); default out/<scenario name>")
      ->type_name("DIR");
  CLI::Option* seed_opt =
      app.add_option("--seed", o.seed, "Seed of the sensor noise generator; overrides [scenario] seed")
          ->type_name("N");
  app.add_flag("--quiet,-q", o.quiet,
               "No progress bar and no summary on stdout (errors and warnings still go to stderr)");
  app.add_flag("--no-plots", o.no_plots, "Do not run gnuplot (no PNG files)");
  app.add_flag("--print-controller-config", o.print_controller_config,
               "Validate the scenario, print the path of the controller configuration it names "
               "(for starting acs_task with the same file) and exit");
  app.add_option("--controller", o.controller,
                 "Where the controller runs: in-process (linked in), dds-lockstep (acs_task "
                 "--lockstep over DDS: each sample waits for its torque; the simulator owns "
                 "time), dds-realtime (paced by the wall clock; acs_task on its own clock)")
      ->type_name("MODE")
      ->check(CLI::IsMember({"in-process", "dds-lockstep", "dds-realtime"}))
      ->capture_default_str();
  app.add_option("--domain", o.domain,
                 "DDS domain id 0..230 (the domains the security permissions grant) (default: [dds] domain_id of the controller config); "
                 "the task must use the same one and the same CYCLONEDDS_URI")
      ->type_name("N")
      ->check(CLI::Range(0, 230));
  app.add_flag("--shared-memory", o.shared_memory,
               "dds-*: as [dds] shared_memory = true in the controller config (Cyclone's "
               "shared-memory transport with config/cyclonedds-shm.xml and iox-roudi; the task "
               "needs the same: sim/loopback.sh --shm)");
  app.add_option("--time-scale", o.time_scale, "dds-realtime: simulated seconds per wall second")
      ->type_name("X")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  app.add_option("--reply-timeout", o.reply_timeout_s,
                 "dds-lockstep: wall seconds to wait for each torque before counting it missing "
                 "(and, DDS modes, for each command's acknowledgement)")
      ->type_name("S")
      ->check(CLI::Range(0.001, 60.0))
      ->capture_default_str();
  app.add_option("--connect-timeout", o.connect_timeout_s,
                 "DDS modes: wall seconds to wait for acs_task to appear")
      ->type_name("S")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--no-answer-timeout-s", o.no_answer_timeout_s,
                 "DDS modes: stop the run (exit 1) after this many wall seconds without any "
                 "answer from acs_task (lockstep: reply timeouts in a row; realtime: since the "
                 "last torque)")
      ->type_name("S")
      ->check(CLI::Range(0.01, 86400.0))
      ->capture_default_str();
  app.add_option("--max-wall-s", o.max_wall_s,
                 "Stop the run (or the campaign) with exit 1 once it has taken this many wall "
                 "seconds")
      ->type_name("S")
      ->check(CLI::Range(0.001, 1.0e7))
      ->capture_default_str();
  app.add_option("--security", o.security_dir,
                 "DDS modes: the DDS Security profile from this PKI folder (config/security/"
                 "make-pki.sh): the plant participant is DIR/actuator and applies TorqueCommands "
                 "only from the participant of DIR/controller/cert.pem; ModeCommands go out from "
                 "a participant DIR/operator in a child process (README \"DDS Security\")")
      ->type_name("DIR");
  app.add_option("--psi-scale", o.psi_scale,
                 "Y axis of psi.png: both (linear and log panels), linear, log")
      ->type_name("SCALE")
      ->check(CLI::IsMember({"both", "linear", "log"}))
      ->capture_default_str();
  add_fault_options(app, o.faults);
  add_campaign_options(app, o);
  app.footer(
      "Outputs: telemetry.csv (one row per control step, %.17g numbers; byte-identical for the "
      "same scenario and seed), summary.json, psi.png, rates.png, q_B.png, torque.png, plots.gp "
      "(the gnuplot script) and gnuplot.log.\n"
      "Guards: --duration at most 1e8 s and 1e9 control steps; --max-wall-s (default 3600) "
      "stops a run that takes longer; in DDS modes one controller only (a second TorqueCommand "
      "writer fails the run) and --no-answer-timeout-s (default 30).\n"
      "Exit status: 0 ok; 2 bad input (scenario, controller configuration or command line: "
      "reported as FILE:LINE:COLUMN: key: reason, before anything runs); 1 runtime failure.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  if (!o.merge_inputs.empty()) {
    // A merge reads only the shards: every option but the outputs' is refused.
    std::vector<std::string> other;
    for (const CLI::Option* opt : app.get_options()) {
      const std::string n = opt->get_name();
      if (opt->count() > 0 && n != "--merge-campaign" && n != "--out" && n != "--quiet" &&
          n != "--no-plots") {
        other.push_back(n);
      }
    }
    if (!other.empty()) {
      std::fprintf(stderr, "acs_sim: --merge-campaign: %s: not with a merge (the shard files "
                           "hold the campaign; only --out, --quiet and --no-plots apply)\n",
                   join_names(other).c_str());
      return kExitBadInput;
    }
    return -1;
  }
  if (o.scenario_path.empty()) {
    std::fprintf(stderr, "--scenario is required\nRun with --help for more information.\n");
    return kExitBadInput;
  }
  o.duration_given = duration_opt->count() > 0;
  o.seed_given = seed_opt->count() > 0;
  o.campaign_seed_given = app.count("--campaign-seed") > 0;
  o.campaign.ranges.randomize_attitude = !o.fixed_attitude;
  o.campaign.ranges.randomize_target = !o.fixed_target;
  parse_campaign_kind(o.campaign_kind, o.campaign.kind);  // CLI11 checked the name
  for (const char* n : kCampaignOnly) {
    if (app.count(n) > 0) o.campaign_options_given.emplace_back(n);
  }
  for (const char* n : kPassOnly) {
    if (app.count(n) > 0) {
      o.pass_options_given.emplace_back(n);
      o.campaign_options_given.emplace_back(n);
    }
  }
  for (const char* n : kStabilizeOnly) {
    if (app.count(n) > 0) o.stabilize_options_given.emplace_back(n);
  }
  return -1;
}

bool apply_options(Options& o, ScenarioSpec& spec, std::string* error) {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) {
      *error = why;
    }
    return false;
  };
  if (o.duration_given) {
    if (!(o.duration_s <= kMaxDurationS)) {
      return fail("--duration " + fmt_g(o.duration_s) + ": past the limit of " +
                  fmt_g(kMaxDurationS) + " s (the bound of [scenario] duration_s)");
    }
    if (o.duration_s / spec.sim.control_period_s > static_cast<double>(kMaxSteps)) {
      return fail("--duration " + fmt_g(o.duration_s) + " s is more than " +
                  std::to_string(kMaxSteps) + " control steps of " +
                  fmt_g(spec.sim.control_period_s) + " s");
    }
    spec.sim.duration_s = o.duration_s;
  }
  if (o.seed_given) {
    spec.sim.seed = o.seed;
  }
  if (o.out_dir.empty()) {
    o.out_dir = "out/" + spec.name;
  }
  CampaignOptions& c = o.campaign;
  const bool passes = c.kind == CampaignKind::kPasses;
  if (c.cases == 0 && o.case_seed == 0 && !o.campaign_options_given.empty()) {
    return fail(join_names(o.campaign_options_given) +
                ": campaign options need --campaign N (or --case-seed SEED to rerun one case)");
  }
  if (c.cases > 0 || o.case_seed != 0) {
    if (o.dds() || o.faults.any()) {
      return fail("--campaign/--case-seed run in process, without --fault-*");
    }
    std::string why;
    if (!c.ranges.validate(&why)) {
      return fail(why);
    }
    if (passes) {
      if (!o.stabilize_options_given.empty()) {
        return fail(join_names(o.stabilize_options_given) +
                    ": only for --campaign-kind stabilize (a pass campaign's criterion is the "
                    "worst psi over each visible window)");
      }
      if (o.duration_given) {
        return fail("--duration: --campaign-kind passes sets each case's run from its pass "
                    "(--campaign-pre-aos-s before AOS to --campaign-post-los-s after LOS)");
      }
      if (!c.pass.validate(&why) || !check_pass_base(spec, c.pass, &why)) {
        return fail(why);
      }
    } else if (!o.pass_options_given.empty()) {
      return fail(join_names(o.pass_options_given) + ": only for --campaign-kind passes");
    }
    c.duration_override_s = o.duration_given ? o.duration_s : 0.0;
  }
  if (c.cases > 0) {
    if (o.case_seed != 0) {
      return fail("--campaign and --case-seed exclude each other");
    }
    if (!o.seed_given && !o.campaign_seed_given) {
      c.seed = spec.sim.seed;
    }
    c.out_dir = o.out_dir;
    c.progress = !o.quiet;
    c.plots = !o.no_plots;
    c.max_wall_s = o.max_wall_s;
    std::string why;
    if (!o.shard.empty() && !parse_shard(o.shard, c.shard, c.shards, &why)) {
      return fail(why);
    }
  }
  if (o.case_seed != 0 && !o.shard.empty()) {
    return fail("--shard: only with --campaign N (a --case-seed rerun is one case)");
  }
  if (o.case_seed != 0) {
    ScenarioSpec one;
    std::string why;
    if (passes ? !perturb_pass_case(spec, c.ranges, c.pass, o.case_seed, one, &why)
               : !perturb_case(spec, c.ranges, o.case_seed, one, &why)) {
      return fail("--case-seed " + std::to_string(o.case_seed) + ": " + why);
    }
    spec = one;
  }
  if (o.faults.any()) {
    if (o.controller != "dds-lockstep") {
      return fail("--fault-*: fault injection needs --controller dds-lockstep (got " +
                  o.controller + "): its accounting is exact only when the simulator owns time");
    }
    std::string why;
    if (!o.faults.validate(&why)) {
      return fail("--fault-*: " + why);
    }
    // Up to delay_max held samples, a glitch copy, a second writer's copy, the current one and
    // its duplicate can go out in one step: the reader must keep them all (KEEP_LAST), or DDS
    // itself would drop some uncounted.
    const std::uint32_t need = o.faults.delay_steps_max + 3 + (o.faults.glitch_rate > 0.0 ? 1 : 0) +
                               (o.faults.second_writer_rate > 0.0 ? 1 : 0);
    if (spec.task.dds.history_depth < need) {
      return fail("--fault-*: " + spec.controller_config_path + ": dds.history_depth = " +
                  std::to_string(spec.task.dds.history_depth) +
                  " is too small for fault injection with --fault-delay-max " +
                  std::to_string(o.faults.delay_steps_max) + ": needs >= " + std::to_string(need));
    }
  }
  if (!o.security_dir.empty() && o.faults.second_controller_rate > 0.0) {
    return fail("--fault-second-controller is for the plain bus (on the secure profile the "
                "simulator's pin refuses another controller before it is counted)");
  }
  if (o.shared_memory && !o.dds()) {
    return fail("--shared-memory needs --controller dds-lockstep or dds-realtime");
  }
  if (!o.security_dir.empty() && !o.dds()) {
    return fail("--security needs --controller dds-lockstep or dds-realtime");
  }
  return true;
}

}  // namespace acs::sim::app
