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

}  // namespace
