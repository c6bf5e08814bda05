// SPDX-License-Identifier: Apache-2.0
// Monte Carlo campaigns through acs_sim's command line: the report is complete and
// consistent, the success rate meets its stated bound, and any case (the worst) reruns alone
// from its seed to the same result. ACS_CAMPAIGN_CASES and ACS_PASS_CAMPAIGN_CASES set the
// sizes: a few hundred in the default run, 10 000 under the ctest label "long".
// docs/campaigns.md states the figures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kExe = ACS_SIM_EXE;
const std::string kSource = ACS_SOURCE_DIR;
constexpr unsigned long long kCases = ACS_CAMPAIGN_CASES;
constexpr unsigned long long kPassCases = ACS_PASS_CAMPAIGN_CASES;

std::string slurp(const fs::path& p) { return acs::test::read_file(p.string()); }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("acs_campaign." + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {kExe};
  argv.insert(argv.end(), args.begin(), args.end());
  fs::remove(log);
  acs::test::ChildProcess p;
  EXPECT_TRUE(p.start(argv, {}, log.string()));
  int code = -1;
  EXPECT_TRUE(p.wait(3600.0, code)) << "acs_sim did not finish";
  return code;
}

struct Campaign {
  int rc = -1;
  json report;
  std::string log;
};

Campaign campaign(const std::string& scenario, const fs::path& d, unsigned long long cases,
                  const std::vector<std::string>& extra = {}) {
  Campaign c;
  std::vector<std::string> args = {"--scenario", kSource + "/config/scenarios/" + scenario,
                                   "--campaign", std::to_string(cases), "--jobs", "2", "--out",
                                   (d / "mc").string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  c.rc = run(args, d / "campaign.log");
  c.log = slurp(d / "campaign.log");
  const std::string j = slurp(d / "mc" / "campaign.json");
  if (!j.empty()) {
    c.report = json::parse(j);
  }
  return c;
}

// The report adds up, every case is in the CSV, failures are listed with their seeds.
void expect_consistent(const Campaign& c, unsigned long long cases) {
  ASSERT_FALSE(c.report.is_null()) << c.log;
  const json& r = c.report;
  EXPECT_EQ(r.at("cases").get<unsigned long long>(), cases);
  EXPECT_EQ(r.at("counted").get<unsigned long long>() + r.at("excluded").get<unsigned long long>(), cases);
  EXPECT_EQ(r.at("errors").get<unsigned long long>(), 0u);
  const auto failed = r.at("counted").get<unsigned long long>() - r.at("passed").get<unsigned long long>();
  EXPECT_EQ(r.at("failures").size(), failed);
  EXPECT_EQ(c.rc, failed == 0 ? 0 : 1) << c.log;
  EXPECT_GE(r.at("worst").size(), std::min<unsigned long long>(5, cases));
  EXPECT_NE(c.log.find("success"), std::string::npos);
}

// Rerunning a case from its seed alone gives the same run as inside the campaign.
void expect_rerun_matches(const json& one, const std::string& scenario, const fs::path& d) {
  const std::string seed = std::to_string(one.at("seed").get<std::uint64_t>());
  ASSERT_EQ(run({"--scenario", kSource + "/config/scenarios/" + scenario, "--case-seed", seed,
                 "--out", (d / "rerun").string(), "--quiet", "--no-plots"},
                d / "rerun.log"),
            0)
      << slurp(d / "rerun.log");
  const json s = json::parse(slurp(d / "rerun" / "summary.json"));
  EXPECT_EQ(s.at("psi0_deg").get<double>(), one.at("psi0_deg").get<double>());
  EXPECT_EQ(s.at("psi_final_deg").get<double>(), one.at("psi_final_deg").get<double>());
  EXPECT_EQ(s.at("settled").get<bool>(), one.at("settled").get<bool>());
}

TEST(Campaign, StabilizationExample1) {
  const fs::path d = temp_dir("example1");
  const Campaign c = campaign("example1.toml", d, kCases);
  ASSERT_NO_FATAL_FAILURE(expect_consistent(c, kCases));
  // Stated bound (docs/campaigns.md): at least 98.5 % of the cases outside the
  // antipodal cone settle by the deadline with the paper's law (no spin damping) under the
  // default ranges (measured: 99.67 % of 300, 98.92 % of 10 000). The misses come from a truth
  // inertia the controller does not know: the spin about q_B that Theorem 1 leaves free, and
  // the line-of-sight acceleration of close passes, both fed forward through the wrong J.
  EXPECT_GE(c.report.at("success_rate").get<double>(), 0.985) << c.log;
  EXPECT_TRUE(fs::exists(d / "mc" / "campaign.csv"));
  EXPECT_TRUE(fs::exists(d / "mc" / "settle_hist.png")) << slurp(d / "mc" / "gnuplot.log");
  ASSERT_NO_FATAL_FAILURE(expect_rerun_matches(c.report.at("worst").at(0), "example1.toml", d));
}

TEST(Campaign, ReorientationExample2AcceptedPlansAllSucceed) {
  const fs::path d = temp_dir("example2");
  const unsigned long long n = kCases / 2;
  const Campaign c = campaign("example2.toml", d, n);
  ASSERT_NO_FATAL_FAILURE(expect_consistent(c, n));
  EXPECT_EQ(c.report.at("success_rate").get<double>(), 1.0) << c.log;
  ASSERT_NO_FATAL_FAILURE(expect_rerun_matches(c.report.at("worst").at(0), "example2.toml", d));
}

TEST(Campaign, BadRangesAreRefused) {
  const fs::path d = temp_dir("bad");
  EXPECT_EQ(run({"--scenario", kSource + "/config/scenarios/example1.toml", "--campaign", "3",
                 "--campaign-inertia-spread", "0.9", "--out", (d / "x").string()},
                d / "a.log"),
            2);
  EXPECT_NE(slurp(d / "a.log").find("--campaign-inertia-spread"), std::string::npos);
  EXPECT_EQ(run({"--scenario", kSource + "/config/scenarios/example1.toml", "--campaign", "3",
                 "--controller", "dds-lockstep", "--out", (d / "y").string()},
                d / "b.log"),
            2);
}


// ---------------------------------------------------------------------------------------------
// Pass campaigns (--campaign-kind passes): orbits, stations and epochs drawn per case, each run
// over its first pass, success = worst psi <= psi_threshold_deg while the station is visible.

// The base scenario of the pass campaigns, and what it achieves with the default ranges and
// the scenario's seed as the campaign seed (measured: docs/campaigns.md): pass-medium.toml,
// the pass configuration (acs-pass.toml: policy "preposition", time-tagged sensors). The aim
// is 100 %.
const std::string kPassScenario = "pass-medium.toml";
// Measured (docs/campaigns.md): 300 / 300 (default run), 10 000 / 10 000 (label long; worst
// psi per pass 0.0971 deg, a near-overhead pass).
const double kPassSuccessFloor = 1.0;

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  for (std::string x; in >> x;) {
    w.push_back(x);
  }
  return w;
}

// The rows of campaign.csv as maps from the header's names.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream in(slurp(p));
  std::string line;
  std::vector<std::string> head;
  auto cells = [](const std::string& l) {
    std::vector<std::string> v;
    std::string cur;
    for (char ch : l) {
      if (ch == ',') {
        v.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
    v.push_back(cur);
    return v;
  };
  if (std::getline(in, line)) {
    head = cells(line);
  }
  while (std::getline(in, line)) {
    const std::vector<std::string> v = cells(line);
    EXPECT_EQ(v.size(), head.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < head.size() && i < v.size(); ++i) {
      row[head[i]] = v[i];
    }
    rows.push_back(row);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& row, const std::string& key) {
  const auto it = row.find(key);
  if (it == row.end() || it->second.empty()) {
    ADD_FAILURE() << "campaign.csv: no value for " << key;
    return std::nan("");
  }
  return std::stod(it->second);
}

const std::set<std::string> kPassClasses = {"not on target at AOS",
                                            "torque-limited during the pass", "tracking error",
                                            "run error"};

// The pass report adds up: counts, classes, failures with seeds and rerun commands, and every
// case has its pass inside its run (AOS pre_aos after the start, LOS post_los before the end).
void expect_consistent_passes(const Campaign& c, const fs::path& d, unsigned long long cases,
                              double pre_aos_s, double post_los_s) {
  ASSERT_FALSE(c.report.is_null()) << c.log;
  const json& r = c.report;
  EXPECT_EQ(r.at("campaign_kind").get<std::string>(), "passes");
  EXPECT_EQ(r.at("cases").get<unsigned long long>(), cases);
  const auto counted = r.at("counted").get<unsigned long long>();
  const auto passed = r.at("passed").get<unsigned long long>();
  EXPECT_EQ(counted + r.at("excluded").get<unsigned long long>(), cases);
  EXPECT_EQ(r.at("excluded").get<unsigned long long>(), 0u) << "a case without its pass in the run";
  EXPECT_EQ(r.at("errors").get<unsigned long long>(), 0u);
  EXPECT_EQ(r.at("failed").get<unsigned long long>(), counted - passed);
  EXPECT_EQ(r.at("failures").size(), counted - passed);
  EXPECT_EQ(c.rc, counted == passed ? 0 : 1) << c.log;
  EXPECT_DOUBLE_EQ(r.at("success_rate").get<double>(),
                   static_cast<double>(passed) / static_cast<double>(counted));
  // Classes: every failure in exactly one, each with a reason and its seeds.
  std::uint64_t in_classes = 0;
  std::set<std::uint64_t> class_seeds;
  for (const json& k : r.at("failure_classes")) {
    EXPECT_EQ(kPassClasses.count(k.at("class").get<std::string>()), 1u) << k.dump();
    EXPECT_GT(k.at("reason").get<std::string>().size(), 20u) << k.dump();
    EXPECT_EQ(k.at("seeds").size(), k.at("count").get<std::uint64_t>());
    in_classes += k.at("count").get<std::uint64_t>();
    for (const json& s : k.at("seeds")) {
      class_seeds.insert(s.get<std::uint64_t>());
    }
    EXPECT_NE(c.log.find(k.at("class").get<std::string>()), std::string::npos) << c.log;
  }
  EXPECT_EQ(in_classes, counted - passed);
  const double thr = r.at("psi_threshold_deg").get<double>();
  for (const json& f : r.at("failures")) {
    const auto seed = f.at("seed").get<std::uint64_t>();
    EXPECT_FALSE(f.at("success").get<bool>());
    EXPECT_EQ(class_seeds.count(seed), 1u);
    EXPECT_GT(f.at("worst_psi_deg").get<double>(), thr);
    const std::string rerun = f.at("rerun").get<std::string>();
    EXPECT_NE(rerun.find("--campaign-kind passes"), std::string::npos) << rerun;
    EXPECT_NE(rerun.find("--case-seed " + std::to_string(seed)), std::string::npos) << rerun;
    // The class follows from the figures of the first failing pass: off target at AOS, else
    // saturated no later than its worst psi, else a tracking error.
    const std::string cls = f.at("class").get<std::string>();
    for (const json& p : f.at("passes")) {
      if (p.at("worst_psi_deg").get<double>() > thr) {
        if (p.at("psi_at_aos_deg").get<double>() > thr) {
          EXPECT_EQ(cls, "not on target at AOS");
        } else if (p.at("saturated_steps").get<std::uint64_t>() > 0 &&
                   p.at("first_saturated_after_aos_s").get<double>() <=
                       p.at("worst_psi_after_aos_s").get<double>()) {
          EXPECT_EQ(cls, "torque-limited during the pass");
        } else {
          EXPECT_EQ(cls, "tracking error");
        }
        break;
      }
    }
  }
  // The worst cases, worst first.
  const json& w = r.at("worst");
  ASSERT_GE(w.size(), std::min<unsigned long long>(5, cases));
  for (std::size_t i = 1; i < w.size(); ++i) {
    EXPECT_GE(w[i - 1].at("worst_psi_deg").get<double>(), w[i].at("worst_psi_deg").get<double>());
  }
  // Every case in the CSV, its pass inside its run, success as the criterion says.
  const auto rows = read_csv(d / "mc" / "campaign.csv");
  ASSERT_EQ(rows.size(), cases);
  std::uint64_t redraws = 0, ok = 0;
  double worst_max = 0.0;
  for (const auto& row : rows) {
    SCOPED_TRACE("case " + row.at("case") + " seed " + row.at("seed"));
    EXPECT_GE(num(row, "complete_passes"), 1.0);
    const double aos = num(row, "aos_s"), los = num(row, "los_s"), dur = num(row, "duration_s");
    // AOS where the pre-screen put it (one control step of sampling), LOS before the end.
    EXPECT_NEAR(aos, pre_aos_s, 0.2);
    EXPECT_GT(los, aos);
    EXPECT_NEAR(los + post_los_s, dur, 0.2);
    EXPECT_NEAR(num(row, "pass_duration_s"), los - aos, 1e-3);
    EXPECT_GE(num(row, "max_elevation_deg"), 5.0);
    const double worst = num(row, "worst_psi_deg");
    EXPECT_EQ(row.at("success") == "1", worst <= thr) << worst;
    EXPECT_GE(num(row, "worst_psi_after_aos_s"), 0.0);
    EXPECT_LE(num(row, "worst_psi_after_aos_s"), los - aos + 1e-6);
    EXPECT_GE(num(row, "altitude_km"), 400.0);
    EXPECT_LE(num(row, "altitude_km"), 800.0);
    EXPECT_LE(num(row, "i_deg"), 98.0);
    EXPECT_LE(std::fabs(num(row, "station_lat_deg")), 80.0);
    redraws += static_cast<std::uint64_t>(num(row, "redraws"));
    ok += row.at("success") == "1" ? 1 : 0;
    worst_max = std::max(worst_max, worst);
  }
  EXPECT_EQ(ok, passed);
  EXPECT_EQ(redraws, r.at("redraws").get<std::uint64_t>());
  EXPECT_EQ(r.at("worst_psi_deg").at("max").get<double>(), w[0].at("worst_psi_deg").get<double>());
  EXPECT_NEAR(worst_max, w[0].at("worst_psi_deg").get<double>(), 1e-5 * worst_max);
}

// The report's rerun command, run as written (plus an output folder), gives the case's run:
// the same pass, the same worst psi at the same time, the same saturation.
void expect_pass_rerun_matches(const json& one, const fs::path& d) {
  std::vector<std::string> words = split_words(one.at("rerun").get<std::string>());
  ASSERT_GE(words.size(), 3u);
  ASSERT_EQ(words[0], "acs_sim");
  words.erase(words.begin());
  words.insert(words.end(), {"--out", (d / "rerun").string(), "--quiet", "--no-plots"});
  ASSERT_EQ(run(words, d / "rerun.log"), 0) << slurp(d / "rerun.log");
  const json s = json::parse(slurp(d / "rerun" / "summary.json"));
  EXPECT_EQ(s.at("psi0_deg").get<double>(), one.at("psi0_deg").get<double>());
  EXPECT_EQ(s.at("saturated_steps").get<std::uint64_t>(), one.at("saturated_steps").get<std::uint64_t>());
  EXPECT_NEAR(s.at("simulated_s").get<double>(), one.at("duration_s").get<double>(), 0.05 + 1e-9);
  const json& ps = s.at("visibility").at("passes");
  const json& qs = one.at("passes");
  ASSERT_EQ(ps.size(), qs.size());
  ASSERT_GE(ps.size(), 1u);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_EQ(ps[i].at("first_visible_s").get<double>(), qs[i].at("aos_s").get<double>());
    EXPECT_EQ(ps[i].at("last_visible_s").get<double>(), qs[i].at("los_s").get<double>());
    EXPECT_EQ(ps[i].at("max_elevation_deg").get<double>(), qs[i].at("max_elevation_deg").get<double>());
    EXPECT_EQ(ps[i].at("worst_psi_deg").get<double>(), qs[i].at("worst_psi_deg").get<double>());
    EXPECT_EQ(ps[i].at("worst_psi_t_s").get<double>(), qs[i].at("worst_psi_t_s").get<double>());
  }
}

TEST(Campaign, PassesOverGroundStations) {
  const fs::path d = temp_dir("passes");
  const Campaign c = campaign(kPassScenario, d, kPassCases, {"--campaign-kind", "passes"});
  ASSERT_NO_FATAL_FAILURE(expect_consistent_passes(c, d, kPassCases, 1500.0, 60.0));
  // The aim, 100 %, met with these seeds (docs/campaigns.md); a failure would be classified
  // and listed in the report.
  EXPECT_GE(c.report.at("success_rate").get<double>(), kPassSuccessFloor) << c.log;
  EXPECT_TRUE(fs::exists(d / "mc" / "pass_psi_hist.png")) << slurp(d / "mc" / "gnuplot.log");
  ASSERT_NO_FATAL_FAILURE(expect_pass_rerun_matches(c.report.at("worst").at(0), d));
}

// Non-default ranges change what is drawn and go into the rerun command, which reproduces the
// case exactly.
TEST(Campaign, PassRerunCarriesEveryNonDefaultOption) {
  const fs::path d = temp_dir("passes_options");
  const std::vector<std::string> opts = {
      "--campaign-kind", "passes", "--campaign-pre-aos-s", "900", "--campaign-post-los-s", "30",
      "--campaign-altitude-min-km", "500", "--campaign-altitude-max-km", "600",
      "--campaign-inclination-min-deg", "40", "--campaign-inclination-max-deg", "60",
      "--campaign-lat-max", "30", "--campaign-torque-scale-max", "1.2", "--campaign-fixed-attitude"};
  const Campaign c = campaign(kPassScenario, d, 6, opts);
  ASSERT_FALSE(c.report.is_null()) << c.log;
  EXPECT_EQ(c.report.at("errors").get<unsigned long long>(), 0u) << c.log;
  for (const auto& row : read_csv(d / "mc" / "campaign.csv")) {
    EXPECT_GE(num(row, "altitude_km"), 500.0);
    EXPECT_LE(num(row, "altitude_km"), 600.0);
    EXPECT_GE(num(row, "i_deg"), 40.0);
    EXPECT_LE(num(row, "i_deg"), 60.0);
    EXPECT_LE(std::fabs(num(row, "station_lat_deg")), 30.0);
    EXPECT_LE(num(row, "torque_scale"), 1.2);
    EXPECT_NEAR(num(row, "aos_s"), 900.0, 0.2);
    EXPECT_NEAR(num(row, "los_s") + 30.0, num(row, "duration_s"), 0.2);
  }
  const json& worst = c.report.at("worst").at(0);
  const std::string rerun = worst.at("rerun").get<std::string>();
  for (const char* o : {"--campaign-kind passes", "--campaign-pre-aos-s 900", "--campaign-post-los-s 30",
                        "--campaign-altitude-min-km 500", "--campaign-altitude-max-km 600",
                        "--campaign-inclination-min-deg 40", "--campaign-inclination-max-deg 60",
                        "--campaign-lat-max 30", "--campaign-torque-scale-max 1.2",
                        "--campaign-fixed-attitude"}) {
    EXPECT_NE(rerun.find(o), std::string::npos) << o << " not in: " << rerun;
  }
  EXPECT_EQ(rerun.find("--campaign-rate-max"), std::string::npos) << rerun;  // default: left out
  ASSERT_NO_FATAL_FAILURE(expect_pass_rerun_matches(worst, d));
}

TEST(Campaign, PassKindBadOptionsAreRefused) {
  const fs::path d = temp_dir("passes_bad");
  const std::string realistic = kSource + "/config/scenarios/realistic.toml";
  struct Bad {
    std::vector<std::string> args;
    std::string message;  // must appear in the output
  };
  const std::vector<Bad> bad = {
      {{"--scenario", kSource + "/config/scenarios/example2.toml", "--campaign", "3",
        "--campaign-kind", "passes"}, "the target is an inertial direction"},
      {{"--scenario", kSource + "/config/scenarios/example2.toml", "--case-seed", "7",
        "--campaign-kind", "passes"}, "the target is an inertial direction"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "pass"}, "--campaign-kind"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-altitude-min-km", "900"}, "--campaign-altitude-min-km"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-altitude-max-km", "50000"}, "--campaign-altitude-max-km"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-inclination-max-deg", "200"}, "--campaign-inclination-max-deg"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-eccentricity-max", "0.5"}, "--campaign-eccentricity-max"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-pre-aos-s", "5"}, "--campaign-pre-aos-s"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-post-los-s", "0"}, "--campaign-post-los-s"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-pass-search-s", "60"}, "--campaign-pass-search-s"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes", "--duration",
        "100"}, "--duration"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-kind", "passes",
        "--campaign-deadline", "100"}, "--campaign-deadline: only for --campaign-kind stabilize"},
      {{"--scenario", realistic, "--campaign", "3", "--campaign-pre-aos-s", "900"},
       "--campaign-pre-aos-s: only for --campaign-kind passes"},
      {{"--scenario", realistic, "--campaign-kind", "passes"}, "need --campaign N"},
  };
  int i = 0;
  for (const Bad& b : bad) {
    std::vector<std::string> args = b.args;
    args.insert(args.end(), {"--out", (d / ("o" + std::to_string(i))).string()});
    const fs::path log = d / ("bad" + std::to_string(i++) + ".log");
    EXPECT_EQ(run(args, log), 2) << slurp(log);
    EXPECT_NE(slurp(log).find(b.message), std::string::npos) << b.message << " not in: " << slurp(log);
    EXPECT_FALSE(fs::exists(d / ("o" + std::to_string(i - 1)) / "campaign.json"));
  }
  // A ground station with timed commands: their times mean nothing once the start moves.
  std::string text = slurp(realistic);
  const std::string cfg = "controller_config = \"../acs-realistic.toml\"";
  const std::size_t at = text.find(cfg);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, cfg.size(), "controller_config = \"" + kSource + "/config/acs-realistic.toml\"");
  text += "\n[[command]]\nt_s = 10.0\nmode = \"STABILIZE\"\n";
  std::ofstream(d / "commands.toml") << text;
  EXPECT_EQ(run({"--scenario", (d / "commands.toml").string(), "--campaign", "3", "--campaign-kind",
                 "passes", "--out", (d / "cmd").string()}, d / "cmd.log"), 2) << slurp(d / "cmd.log");
  EXPECT_NE(slurp(d / "cmd.log").find("[[command]]"), std::string::npos) << slurp(d / "cmd.log");
}

// A station no drawn orbit can see: every case is redrawn to the limit and reported as an
// error with the reason (exit 1), not run on a case without a pass.
TEST(Campaign, PassKindWithoutAnyPassIsAnErrorPerCase) {
  const fs::path d = temp_dir("passes_none");
  // pass-medium.toml's station is at 45 deg N; below 10 deg inclination and 800 km it never rises
  // above 5 deg.
  const Campaign c = campaign(kPassScenario, d, 2,
                              {"--campaign-kind", "passes", "--campaign-fixed-target",
                               "--campaign-inclination-max-deg", "10"});
  ASSERT_FALSE(c.report.is_null()) << c.log;
  EXPECT_EQ(c.rc, 1) << c.log;
  EXPECT_EQ(c.report.at("errors").get<unsigned long long>(), 2u);
  EXPECT_EQ(c.report.at("passed").get<unsigned long long>(), 0u);
  ASSERT_EQ(c.report.at("failures").size(), 2u);
  for (const json& f : c.report.at("failures")) {
    EXPECT_EQ(f.at("class").get<std::string>(), "run error");
    EXPECT_NE(f.at("error").get<std::string>().find("no pass above the mask"), std::string::npos)
        << f.dump();
  }
}


// ------------------------------------------------------------------------------------------
// Shards and their merge (--shard K/M, --merge-campaign; docs/campaigns.md "Campaigns on a
// cluster"): the merged campaign.json and campaign.csv equal the single-process run's, byte
// for byte; shards of another campaign, missing, duplicated or damaged are refused by name.

std::vector<std::string> scenario_args(const std::string& scenario, unsigned long long cases,
                                       const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {"--scenario", kSource + "/config/scenarios/" + scenario,
                                "--campaign", std::to_string(cases), "--quiet", "--no-plots"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Runs shard k of m of the campaign `args` into dir (exit code).
int run_shard(const std::vector<std::string>& args, unsigned k, unsigned m, const fs::path& dir,
              const fs::path& log, const std::string& jobs = "1") {
  std::vector<std::string> a = args;
  a.insert(a.end(), {"--shard", std::to_string(k) + "/" + std::to_string(m), "--jobs", jobs,
                     "--out", dir.string()});
  return run(a, log);
}

int merge(const std::vector<std::string>& inputs, const fs::path& out, const fs::path& log,
          bool plots = false) {
  std::vector<std::string> a = {"--merge-campaign"};
  a.insert(a.end(), inputs.begin(), inputs.end());
  a.insert(a.end(), {"--out", out.string(), "--quiet"});
  if (!plots) a.push_back("--no-plots");
  return run(a, log);
}

std::string shard_name(unsigned k, unsigned m) {
  return "campaign-shard-" + std::to_string(k) + "-of-" + std::to_string(m) + ".jsonl";
}

struct Sharded {
  fs::path single, shards;
  int single_rc = -1, merge_rc = -1;
  std::string merge_log;
};

// The campaign in one process (2 threads) and in m shards (1 thread each, shard 1 with 2),
// merged into the shards' directory.
Sharded sharded(const fs::path& d, const std::vector<std::string>& args, unsigned m,
                bool plots = false) {
  Sharded s;
  s.single = d / "single";
  s.shards = d / "shards";
  std::vector<std::string> a = args;
  a.insert(a.end(), {"--jobs", "2", "--out", s.single.string()});
  s.single_rc = run(a, d / "single.log");
  for (unsigned k = 1; k <= m; ++k) {
    const fs::path log = d / ("shard" + std::to_string(k) + ".log");
    EXPECT_EQ(run_shard(args, k, m, s.shards, log, k == 1 ? "2" : "1"), 0) << slurp(log);
  }
  s.merge_rc = merge({s.shards.string()}, s.shards, d / "merge.log", plots);
  s.merge_log = slurp(d / "merge.log");
  return s;
}

void expect_same_report(const Sharded& s) {
  for (const char* f : {"campaign.json", "campaign.csv"}) {
    const std::string a = slurp(s.single / f), b = slurp(s.shards / f);
    ASSERT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " of the merge differs from the single run's (" << a.size()
                        << " and " << b.size() << " bytes)\n" << s.merge_log;
  }
  EXPECT_EQ(s.merge_rc, s.single_rc) << s.merge_log;
  // The run's wall time, threads and host are in campaign_run.json, not in campaign.json.
  EXPECT_EQ(slurp(s.single / "campaign.json").find("wall_s"), std::string::npos);
  const json run_single = json::parse(slurp(s.single / "campaign_run.json"));
  EXPECT_TRUE(run_single.contains("wall_s"));
  const json run_merged = json::parse(slurp(s.shards / "campaign_run.json"));
  EXPECT_TRUE(run_merged.contains("merged_shards"));
}

TEST(CampaignShards, MergeEqualsTheSingleRunByteForByte) {
  {  // stabilize (the paper's law), with the histogram drawn by the merge
    const fs::path d = temp_dir("shards_example1");
    const Sharded s = sharded(d, scenario_args("example1.toml", 41), 4, true);
    ASSERT_NO_FATAL_FAILURE(expect_same_report(s));
    EXPECT_TRUE(fs::exists(s.shards / "settle_hist.png")) << slurp(s.shards / "gnuplot.log");
    // Membership: case i in shard i mod M + 1 (41 cases: 11, 10, 10, 10).
    const std::string s1 = slurp(s.shards / shard_name(1, 4));
    EXPECT_NE(s1.find("\"case\":40,"), std::string::npos);
    EXPECT_NE(s1.find("\"case\":4,"), std::string::npos);
    EXPECT_EQ(s1.find("\"case\":1,"), std::string::npos);
  }
  {  // reorientation (Theorem 2)
    const fs::path d = temp_dir("shards_example2");
    ASSERT_NO_FATAL_FAILURE(expect_same_report(sharded(d, scenario_args("example2.toml", 15), 3)));
  }
  {  // ground-station passes
    const fs::path d = temp_dir("shards_passes");
    ASSERT_NO_FATAL_FAILURE(expect_same_report(
        sharded(d, scenario_args(kPassScenario, 24, {"--campaign-kind", "passes"}), 4)));
  }
  {  // cases that fail to run (exit 1 from both)
    const fs::path d = temp_dir("shards_errors");
    const Sharded s = sharded(d, scenario_args(kPassScenario, 3, {"--campaign-kind", "passes",
                                                  "--campaign-fixed-target",
                                                  "--campaign-inclination-max-deg", "10"}), 2);
    EXPECT_EQ(s.single_rc, 1);
    ASSERT_NO_FATAL_FAILURE(expect_same_report(s));
  }
  {  // more shards than cases: the empty shards are files without a case record
    const fs::path d = temp_dir("shards_empty");
    const Sharded s = sharded(d, scenario_args("example1.toml", 3, {"--campaign-seed", "77"}), 5);
    ASSERT_NO_FATAL_FAILURE(expect_same_report(s));
    const std::string empty = slurp(s.shards / shard_name(5, 5));
    EXPECT_EQ(std::count(empty.begin(), empty.end(), '\n'), 2) << empty;  // header, end record
  }
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> v;
  std::istringstream in(slurp(p));
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

void write_lines(const fs::path& p, const std::vector<std::string>& v) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  for (const std::string& l : v) f << l << '\n';
}

// The comparison can fail: a shard whose one number was changed merges (it is a valid shard)
// into a campaign.csv that differs from the single run's.
TEST(CampaignShards, DoctoredShardMakesTheComparisonFail) {
  const fs::path d = temp_dir("shards_doctored");
  const std::vector<std::string> args = scenario_args("example1.toml", 8);
  Sharded s = sharded(d, args, 2);
  ASSERT_NO_FATAL_FAILURE(expect_same_report(s));
  std::vector<std::string> v = lines_of(s.shards / shard_name(2, 2));
  ASSERT_GE(v.size(), 3u);
  json c = json::parse(v[1]);
  c["summary"]["psi_final_deg"] = c["summary"]["psi_final_deg"].get<double>() * 1.001;
  v[1] = c.dump();
  write_lines(s.shards / shard_name(2, 2), v);
  ASSERT_EQ(merge({s.shards.string()}, s.shards, d / "merge2.log"), 0) << slurp(d / "merge2.log");
  EXPECT_NE(slurp(s.single / "campaign.csv"), slurp(s.shards / "campaign.csv"));
  EXPECT_NE(slurp(s.single / "campaign.json"), slurp(s.shards / "campaign.json"));
}

TEST(CampaignShards, MergeRefusesBadShards) {
  const fs::path d = temp_dir("shards_bad");
  const std::vector<std::string> args = scenario_args("example1.toml", 9, {"--campaign-seed", "5"});
  const fs::path good = d / "good";
  for (unsigned k = 1; k <= 3; ++k) {
    ASSERT_EQ(run_shard(args, k, 3, good, d / "good.log"), 0) << slurp(d / "good.log");
  }
  // (exit 1: one of these 9 cases does not settle; the merge is the campaign's verdict)
  ASSERT_EQ(merge({good.string()}, d / "merged", d / "merged.log"), 1) << slurp(d / "merged.log");
  int n = 0;
  // A copy of the good shards with shard `k` replaced by what `change` leaves in `dir`.
  auto variant = [&](const std::string& name) {
    const fs::path v = d / name;
    fs::create_directories(v);
    for (unsigned k = 1; k <= 3; ++k) {
      fs::copy_file(good / shard_name(k, 3), v / shard_name(k, 3));
    }
    return v;
  };
  auto expect_refused = [&](const std::vector<std::string>& inputs, const std::string& what,
                            const std::vector<std::string>& messages) {
    const fs::path log = d / ("refused" + std::to_string(n++) + ".log");
    EXPECT_EQ(merge(inputs, d / ("out" + std::to_string(n)), log), 2) << what << ": " << slurp(log);
    for (const std::string& m : messages) {
      EXPECT_NE(slurp(log).find(m), std::string::npos) << what << ": '" << m << "' not in: " << slurp(log);
    }
    EXPECT_FALSE(fs::exists(d / ("out" + std::to_string(n)) / "campaign.json")) << what;
  };
  // Shards of other campaigns: a different seed, N, scenario, kind or M, named by field.
  struct Other {
    std::string name;
    std::vector<std::string> args;
    unsigned m;
    std::string field;
  };
  const std::vector<Other> others = {
      {"seed", scenario_args("example1.toml", 9, {"--campaign-seed", "6"}), 3, "campaign_seed = 6"},
      {"cases", scenario_args("example1.toml", 10, {"--campaign-seed", "5"}), 3, "cases = 10"},
      {"scenario", scenario_args("example1-lyapunov.toml", 9, {"--campaign-seed", "5"}), 3,
       "scenario = \"example1-lyapunov\""},
      {"range", scenario_args("example1.toml", 9, {"--campaign-seed", "5", "--campaign-noise-scale", "1"}),
       3, "ranges.noise_scale_max = 1.0"},
      {"kind", scenario_args(kPassScenario, 9, {"--campaign-seed", "5", "--campaign-kind", "passes"}),
       3, "campaign_kind = \"passes\""},
      {"shards", args, 4, "shards = 4"},
  };
  for (const Other& o : others) {
    const fs::path v = variant("other_" + o.name);
    fs::remove(v / shard_name(2, 3));
    ASSERT_EQ(run_shard(o.args, 2, o.m, v, d / "other.log"), 0) << slurp(d / "other.log");
    expect_refused({v.string()}, "another campaign: " + o.name,
                   {shard_name(2, o.m), "a shard of another campaign", o.field});
  }
  {  // missing
    const fs::path v = variant("missing");
    fs::remove(v / shard_name(2, 3));
    expect_refused({v.string()}, "missing", {"1 of 3 shards missing: 2"});
  }
  {  // duplicated: the same shard in two directories
    const fs::path v = variant("dup");
    const fs::path w = d / "dup2";
    fs::create_directories(w);
    fs::copy_file(good / shard_name(3, 3), w / shard_name(3, 3));
    expect_refused({v.string(), w.string()}, "duplicated", {"shard 3/3 twice", shard_name(3, 3)});
    expect_refused({v.string(), v.string()}, "directory twice", {"given twice"});
  }
  {  // truncated inside a record, and at a line end before the end record
    const fs::path v = variant("cut");
    const std::string whole = slurp(v / shard_name(1, 3));
    std::ofstream(v / shard_name(1, 3), std::ios::binary | std::ios::trunc)
        << whole.substr(0, whole.size() * 2 / 3);
    expect_refused({v.string()}, "truncated in a record", {shard_name(1, 3), "truncated"});
    std::vector<std::string> lines = lines_of(good / shard_name(1, 3));
    lines.pop_back();
    write_lines(v / shard_name(1, 3), lines);
    expect_refused({v.string()}, "truncated at a line", {shard_name(1, 3), "truncated: no end record"});
  }
  {  // a case record with another seed, a case outside its shard, a case twice
    const fs::path v = variant("seed");
    std::vector<std::string> lines = lines_of(good / shard_name(1, 3));
    json c = json::parse(lines[1]);
    c["seed"] = c["seed"].get<std::uint64_t>() + 1;
    lines[1] = c.dump();
    write_lines(v / shard_name(1, 3), lines);
    expect_refused({v.string()}, "seed", {shard_name(1, 3) + ":2:", "has seed"});
    lines = lines_of(good / shard_name(1, 3));
    c = json::parse(lines[1]);
    c["case"] = 1;
    lines[1] = c.dump();
    write_lines(v / shard_name(1, 3), lines);
    expect_refused({v.string()}, "outside its shard", {"does not belong to shard 1/3"});
    lines = lines_of(good / shard_name(1, 3));
    lines.insert(lines.begin() + 2, lines[1]);
    write_lines(v / shard_name(1, 3), lines);
    expect_refused({v.string()}, "case twice", {"case 0 twice"});
  }
  {  // not shard files
    const fs::path v = d / "none";
    fs::create_directories(v);
    std::ofstream(v / "notes.txt") << "x\n";
    expect_refused({v.string()}, "no shard files", {"no shard files"});
    std::ofstream(v / shard_name(1, 1)) << "{\"format\": \"something else\"}\n";
    expect_refused({v.string()}, "another format", {"not an acs_sim campaign shard file"});
    expect_refused({(d / "nowhere").string()}, "no such directory", {"no such shard file or directory"});
  }
}

TEST(CampaignShards, ShardAndMergeOptionsAreChecked) {
  const fs::path d = temp_dir("shards_options");
  const std::string sc = kSource + "/config/scenarios/example1.toml";
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> bad = {
      {{"--scenario", sc, "--campaign", "4", "--shard", "0/4"}, "--shard 0/4: K must be 1..4"},
      {{"--scenario", sc, "--campaign", "4", "--shard", "5/4"}, "--shard 5/4: K must be 1..4"},
      {{"--scenario", sc, "--campaign", "4", "--shard", "1/0"}, "--shard 1/0: M must be"},
      {{"--scenario", sc, "--campaign", "4", "--shard", "3"}, "--shard 3: expected K/M"},
      {{"--scenario", sc, "--campaign", "4", "--shard", "a/4"}, "--shard a/4: expected K/M"},
      {{"--scenario", sc, "--campaign", "4", "--shard", "-1/4"}, "expected K/M"},
      {{"--scenario", sc, "--shard", "1/4"}, "need --campaign N"},
      {{"--scenario", sc, "--case-seed", "7", "--shard", "1/4"}, "--shard: only with --campaign N"},
      {{"--merge-campaign", d.string(), "--scenario", sc}, "--scenario: not with a merge"},
      {{"--merge-campaign", d.string(), "--campaign", "4"}, "--campaign: not with a merge"},
      {{"--out", d.string()}, "--scenario is required"},
  };
  int i = 0;
  for (const Bad& b : bad) {
    std::vector<std::string> args = b.args;
    if (std::find(args.begin(), args.end(), "--out") == args.end() &&
        std::find(args.begin(), args.end(), "--merge-campaign") == args.end()) {
      args.insert(args.end(), {"--out", (d / ("o" + std::to_string(i))).string()});
    }
    const fs::path log = d / ("bad" + std::to_string(i++) + ".log");
    EXPECT_EQ(run(args, log), 2) << slurp(log);
    EXPECT_NE(slurp(log).find(b.message), std::string::npos) << b.message << " not in: " << slurp(log);
    EXPECT_FALSE(fs::exists(d / ("o" + std::to_string(i - 1))));
  }
}

}  // namespace
