// Monte Carlo campaigns through acs_sim's command line: the report is complete and
// consistent, the success rate meets its stated bound, and any case (the worst) reruns alone
// from its seed to the same result. ACS_CAMPAIGN_CASES sets the size: a few hundred in the
// default run, 10 000 under the ctest label "long".
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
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

Campaign campaign(const std::string& scenario, const fs::path& d, unsigned long long cases) {
  Campaign c;
  c.rc = run({"--scenario", kSource + "/config/scenarios/" + scenario, "--campaign",
              std::to_string(cases), "--jobs", "2", "--out", (d / "mc").string(), "--quiet"},
             d / "campaign.log");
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
  // Stated bound (README, "Monte Carlo campaigns"): at least 98.5 % of the cases outside the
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

}  // namespace
