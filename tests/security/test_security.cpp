// SPDX-License-Identifier: Apache-2.0
// The DDS Security profile with real processes: acs_task, acs_sim and a rogue publisher over
// Cyclone DDS on 127.0.0.1. The test PKI (config/security/make-pki.sh and make-rogues.sh) is
// made fresh by the ctest fixture security_pki in BUILD/tests/security/pki.
//
// Isolation: every test has its own domain id (10..39) on a private port base (1400, domain
// gain 100: UDP ports 1400..5400), so none of its traffic meets a participant on the default
// port mapping (7400 and up), whatever domain it uses. Domain ids above 230 cannot be used:
// Cyclone 0.10.2 maps only 0..232 to ports by default and its access-control parser refuses
// domain ids above 230 in governance and permissions documents.
#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process.hpp"
#include "acs/task/security.hpp"

namespace {

namespace fs = std::filesystem;
using acs::test::ChildProcess;
using acs::test::read_file;
using nlohmann::json;

const std::string kSource = ACS_SOURCE_DIR;
const std::string kPki = ACS_PKI_DIR;
const std::string kPorts = "<Discovery><Ports><Base>1400</Base><DomainGain>100</DomainGain></Ports></Discovery>";
// Both with this test process's own discovery tag too (isolation: support/process.hpp).
const std::string kPlainUri =
    "CYCLONEDDS_URI=" + acs::test::dds_uri(kSource + "/config/cyclonedds-loopback.xml", kPorts);
const std::string kSecureUri =
    "CYCLONEDDS_URI=" +
    acs::test::dds_uri(kSource + "/config/security/cyclonedds-secure-loopback.xml", kPorts);
constexpr double kMarker = 0.012345678901;  // the rogue's torque, N m per axis

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ACS_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> env_for(bool secure) {
  std::vector<std::string> env = {secure ? kSecureUri : kPlainUri};
  if (secure) {
    env.push_back("ACS_SECURITY_DIR=" + kPki);
  }
  return env;
}

int run_to_end(const std::vector<std::string>& argv, const std::vector<std::string>& env,
               const fs::path& log, double timeout_s) {
  ChildProcess p;
  EXPECT_TRUE(p.start(argv, env, log.string()));
  int code = -1;
  EXPECT_TRUE(p.wait(timeout_s, code)) << argv[0] << " did not finish";
  return code;
}

std::vector<std::string> rogue_identity(const std::string& name, const std::string& id_ca,
                                        const std::string& perm_ca, const std::string& gov) {
  return {"--identity-ca", id_ca, "--cert", kPki + "/" + name + "/cert.pem", "--key",
          kPki + "/" + name + "/key.pem", "--permissions-ca", perm_ca, "--governance", gov,
          "--permissions", kPki + "/" + name + "/permissions.p7s"};
}
std::vector<std::string> real_trust(const std::string& name) {
  return rogue_identity(name, kPki + "/identity_ca.pem", kPki + "/permissions_ca.pem",
                        kPki + "/governance.p7s");
}

// Rows of telemetry.csv whose commanded torque is the rogue's marker.
int marker_rows(const fs::path& csv) {
  std::stringstream ss(read_file(csv.string()));
  std::string line;
  std::getline(ss, line);
  int col = -1;
  {
    std::stringstream hs(line);
    std::string cell;
    for (int i = 0; std::getline(hs, cell, ','); ++i) {
      if (cell == "torque_cmd_B_x") {
        col = i;
      }
    }
  }
  EXPECT_GE(col, 0) << "no torque_cmd_B_x column in " << csv;
  int rows = 0;
  int n = 0;
  while (std::getline(ss, line)) {
    ++n;
    std::stringstream ls(line);
    std::string cell;
    for (int i = 0; std::getline(ls, cell, ','); ++i) {
      if (i == col && !cell.empty() && std::fabs(std::strtod(cell.c_str(), nullptr) - kMarker) < 1e-12) {
        ++rows;
      }
    }
  }
  EXPECT_GT(n, 1000) << csv;
  return rows;
}

json summary(const fs::path& dir) {
  const std::string text = read_file((dir / "summary.json").string());
  if (text.empty()) {
    ADD_FAILURE() << "no summary.json in " << dir;
    return json::object();
  }
  return json::parse(text);
}

// "rogue: KEY VALUE" from the rogue's log.
std::string rogue_value(const std::string& log, const std::string& key) {
  const std::string tag = "rogue: " + key + " ";
  const std::size_t at = log.find(tag);
  if (at == std::string::npos) {
    return "";
  }
  const std::size_t end = log.find('\n', at);
  return log.substr(at + tag.size(), end - at - tag.size());
}

struct RogueRun {
  int sim_code = -1;
  int rogue_code = -1;
  int marker_rows = -1;
  json summary;
  std::string rogue_log;
  std::string sim_log;
  std::string task_log;
};

// The task and the simulator (Example 1, 900 s, lockstep: 2-3 s of wall time, against about
// 0.2 s for a secure match, which the impostor's test shows happening within the run) on
// `domain`, secure or plain, with a rogue publisher started first and running throughout.
RogueRun run_with_rogue(const std::string& name, int domain, bool secure, bool rogue_secure_env,
                        const std::vector<std::string>& rogue_args) {
  RogueRun r;
  const fs::path d = fresh_dir(name);
  const std::string dom = std::to_string(domain);
  std::vector<std::string> task_argv = {ACS_TASK_EXE, "--config", kSource + "/config/acs.toml",
                                        "--lockstep", "--domain", dom};
  std::vector<std::string> sim_argv = {ACS_SIM_EXE, "--scenario",
                                       kSource + "/config/scenarios/example1.toml", "--duration",
                                       "900", "--out", (d / "out").string(), "--no-plots",
                                       "--quiet", "--controller", "dds-lockstep", "--domain", dom};
  if (secure) {
    task_argv.insert(task_argv.end(), {"--security", kPki});
    sim_argv.insert(sim_argv.end(), {"--security", kPki});
  }
  std::vector<std::string> rogue_argv = {ROGUE_EXE, "--domain", dom, "--seconds", "90",
                                         "--marker", "0.012345678901", "--mode-commands"};
  rogue_argv.insert(rogue_argv.end(), rogue_args.begin(), rogue_args.end());
  ChildProcess rogue;
  EXPECT_TRUE(rogue.start(rogue_argv, env_for(rogue_secure_env), (d / "rogue.log").string()));
  ChildProcess task;
  EXPECT_TRUE(task.start(task_argv, env_for(secure), (d / "task.log").string()));
  r.sim_code = run_to_end(sim_argv, env_for(secure), d / "sim.log", 120.0);
  EXPECT_TRUE(task.signal(SIGTERM));
  int code = -1;
  EXPECT_TRUE(task.wait(10.0, code));
  EXPECT_EQ(code, 0) << read_file((d / "task.log").string());
  rogue.signal(SIGTERM);  // it prints its counts and stops
  if (!rogue.wait(30.0, r.rogue_code)) {
    ADD_FAILURE() << "rogue did not stop";
  }
  r.rogue_log = read_file((d / "rogue.log").string());
  r.sim_log = read_file((d / "sim.log").string());
  r.task_log = read_file((d / "task.log").string());
  if (r.sim_code == 0) {
    r.marker_rows = marker_rows(d / "out" / "telemetry.csv");
  }
  if (fs::exists(d / "out" / "summary.json")) {  // also for a run stopped by a second controller
    r.summary = summary(d / "out");
  }
  return r;
}

// The middleware must keep the rogue away entirely: the simulator runs as if it were not
// there, applies none of its commands, and has nothing to refuse itself.
void expect_kept_out(const RogueRun& r) {
  ASSERT_EQ(r.sim_code, 0) << r.sim_log;
  EXPECT_EQ(r.marker_rows, 0) << "rogue torque commands applied";
  const json& dds = r.summary["dds"];
  EXPECT_EQ(dds["replies"], dds["samples_sent"]);
  EXPECT_EQ(dds["reply_timeouts"], 0);
  // Nothing but the real controller's TorqueCommands reached the simulator.
  EXPECT_EQ(dds["controller"]["torque_writers_seen"], 1) << dds.dump();
  EXPECT_EQ(dds["controller"]["second_controller"], false);
  ASSERT_TRUE(dds.contains("security")) << dds.dump();
  EXPECT_EQ(dds["security"]["torques_refused_sender"], 0);
  EXPECT_EQ(dds["security"]["torque_writers_refused"], 0);
  // No rogue SAFE command taken: a SAFE entry at all is a link loss (a start-up timeout, the
  // task's never-received timer of 1 s when a loaded machine makes the secure start-up
  // slower, latches none).
  EXPECT_EQ(dds["task"]["commands_accepted"], 0);
  const std::uint64_t losses = dds["task"]["link_losses"].get<std::uint64_t>();
  EXPECT_EQ(dds["task"]["safe_entries"].get<std::uint64_t>(), losses);
  EXPECT_LE(losses + dds["task"]["startup_timeouts"].get<std::uint64_t>(), 1u);
}

// The secure XML alone (no QoS properties) really loads the plugins and the identity: the
// participant's GUID prefix is the one derived from the certificate. The plain XML is not.
TEST(SecurityProfile, SecureXmlLoadsThePluginsAndTheIdentity) {
  const fs::path d = fresh_dir("security_xml");
  std::vector<std::string> env = env_for(true);
  env.push_back("ACS_IDENTITY=operator");
  const std::string cert = kPki + "/operator/cert.pem";
  EXPECT_EQ(run_to_end({ROGUE_EXE, "--domain", "10", "--probe-prefix", cert}, env, d / "secure.log", 30.0), 0)
      << read_file((d / "secure.log").string());
  EXPECT_EQ(run_to_end({ROGUE_EXE, "--domain", "10", "--probe-prefix", cert}, env_for(false),
                       d / "plain.log", 30.0),
            1)
      << read_file((d / "plain.log").string());
}

// A scenario through both programs on the plain and on the secure bus (domains dom_plain,
// dom_secure): the same telemetry to the last bit. Returns the summaries (plain, secure).
void secure_equals_plain(const std::string& name, const std::string& scenario,
                         const std::string& config, const char* dom_plain, const char* dom_secure,
                         json out[2]) {
  const fs::path d = fresh_dir(name);
  for (int secure = 0; secure < 2; ++secure) {
    const std::string tag = secure != 0 ? "secure" : "plain";
    const std::string dom = secure != 0 ? dom_secure : dom_plain;
    std::vector<std::string> task_argv = {ACS_TASK_EXE, "--config", kSource + "/config/" + config,
                                          "--lockstep", "--domain", dom};
    std::vector<std::string> sim_argv = {ACS_SIM_EXE, "--scenario",
                                         kSource + "/config/scenarios/" + scenario, "--out",
                                         (d / tag).string(), "--no-plots", "--quiet",
                                         "--controller", "dds-lockstep", "--domain", dom};
    if (secure != 0) {
      task_argv.insert(task_argv.end(), {"--security", kPki});
      sim_argv.insert(sim_argv.end(), {"--security", kPki});
    }
    ChildProcess task;
    ASSERT_TRUE(task.start(task_argv, env_for(secure != 0), (d / (tag + "_task.log")).string()));
    ASSERT_EQ(run_to_end(sim_argv, env_for(secure != 0), d / (tag + "_sim.log"), 120.0), 0)
        << read_file((d / (tag + "_sim.log")).string());
    ASSERT_TRUE(task.signal(SIGTERM));
    int code = -1;
    ASSERT_TRUE(task.wait(10.0, code));
    EXPECT_EQ(code, 0);
    out[secure] = summary(d / tag);
    EXPECT_EQ(out[secure]["dds"]["reply_timeouts"], 0);
    EXPECT_EQ(out[secure]["dds"]["replies"], out[secure]["dds"]["samples_sent"]);
    EXPECT_EQ(out[secure]["dds"].contains("security"), secure != 0);
  }
  const std::string a = read_file((d / "plain" / "telemetry.csv").string());
  const std::string b = read_file((d / "secure" / "telemetry.csv").string());
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << "secure telemetry differs from plain";
}

// Example 1: the same result on the secure bus; the round trips of both are printed
// (docs/security.md).
TEST(SecurityLoopback, Example1SecureEqualsPlain) {
  json s[2];
  secure_equals_plain("security_example1", "example1.toml", "acs.toml", "12", "11", s);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_EQ(s[1]["dds"]["replies"], 15001);
  const double p50[2] = {s[0]["dds"]["round_trip_p50_s"].get<double>(),
                         s[1]["dds"]["round_trip_p50_s"].get<double>()};
  const double p99[2] = {s[0]["dds"]["round_trip_p99_s"].get<double>(),
                         s[1]["dds"]["round_trip_p99_s"].get<double>()};
  std::printf("round trip p50 / p99: plain %.1f / %.1f us, secure %.1f / %.1f us (+%.1f us p50)\n",
              p50[0] * 1e6, p99[0] * 1e6, p50[1] * 1e6, p99[1] * 1e6, (p50[1] - p50[0]) * 1e6);
}

// Example 2 commands a REORIENT: on the secure bus it goes out from the operator participant
// (the simulator's child process), passes the task's pin, is acknowledged, and the run is
// the plain one to the bit.
TEST(SecurityLoopback, Example2OperatorCommandSecureEqualsPlain) {
  json s[2];
  secure_equals_plain("security_example2", "example2.toml", "acs-example2.toml", "21", "20", s);
  ASSERT_FALSE(HasFatalFailure());
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(s[i]["dds"]["task"]["commands_accepted"], 1) << i;
    EXPECT_EQ(s[i]["dds"]["task"]["commands_rejected"], 0) << i;
  }
  EXPECT_EQ(s[1]["dds"]["security"]["task_commands_refused_sender"], 0);
}

// Control: on the plain bus the same rogue does reach the simulator (so the rogue tests below
// can fail), and an unauthenticated participant reads the samples. Its TorqueCommands come
// from a second writer while the real controller answers too: the simulator takes that for a
// second controller on the domain and stops the run (exit 1) instead of mixing the two (before
// that guard, 602 of 3000 steps flew the rogue's torque in one run). The rogue answers only
// samples it has read (--answer-only): spraying, it stopped some runs before the first sample
// reached it, and the read count, which this control must show, was 0.
TEST(SecurityRogue, PlainBusControlRogueIsASecondController) {
  const RogueRun r = run_with_rogue("security_rogue_control", 13, false, false, {"--answer-only"});
  EXPECT_EQ(r.sim_code, 1) << r.sim_log;
  EXPECT_NE(r.sim_log.find("a second controller answers"), std::string::npos) << r.sim_log;
  ASSERT_TRUE(r.summary.is_object()) << r.sim_log;
  EXPECT_EQ(r.summary["dds"]["controller"]["second_controller"], true);
  EXPECT_GE(r.summary["dds"]["controller"]["torque_writers_seen"].get<int>(), 2);
  EXPECT_EQ(rogue_value(r.rogue_log, "torque_writer"), "ok") << r.rogue_log;
  EXPECT_GE(std::atoi(rogue_value(r.rogue_log, "readers_matched_max").c_str()), 1) << r.rogue_log;
  EXPECT_GT(std::atoi(rogue_value(r.rogue_log, "samples_read").c_str()), 0) << r.rogue_log;
  std::printf("plain bus: the run stopped after %s steps\n", r.summary["steps"].dump().c_str());
}

// A participant that matches the simulator's endpoints the way acs_task does (it reads
// samples, writes TorqueCommands and answers) but is no acs_task: it sends no health showing
// that its torque writer has matched the simulator's reader, so the simulator does not start
// a run on it (before, the first matched pair was taken for the controller).
TEST(SecurityRogue, PlainBusRogueAloneIsNotTakenForTheTask) {
  const fs::path d = fresh_dir("security_rogue_alone");
  ChildProcess rogue;
  ASSERT_TRUE(rogue.start({ROGUE_EXE, "--domain", "22", "--seconds", "30", "--answer-only"},
                          env_for(false), (d / "rogue.log").string()));
  const int code = run_to_end({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                               "--duration", "60", "--out", (d / "out").string(), "--no-plots",
                               "--quiet", "--controller", "dds-lockstep", "--domain", "22",
                               "--connect-timeout", "2"},
                              env_for(false), d / "sim.log", 60.0);
  rogue.signal(SIGTERM);
  int rogue_code = -1;
  EXPECT_TRUE(rogue.wait(30.0, rogue_code));
  const std::string log = read_file((d / "sim.log").string());
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find("sends no ControllerHealth"), std::string::npos) << log;
  const std::string rlog = read_file((d / "rogue.log").string());
  EXPECT_EQ(rogue_value(rlog, "samples_read"), "0") << rlog;  // no sample was sent
}

// A participant without security on the secure bus: not matched, reads nothing.
TEST(SecurityRogue, NoSecurityIsKeptOut) {
  const RogueRun r = run_with_rogue("security_rogue_plain", 14, true, false, {});
  expect_kept_out(r);
  EXPECT_EQ(rogue_value(r.rogue_log, "torque_writer"), "ok") << r.rogue_log;
  EXPECT_EQ(rogue_value(r.rogue_log, "readers_matched_max"), "0") << r.rogue_log;
  EXPECT_EQ(rogue_value(r.rogue_log, "samples_read"), "0") << r.rogue_log;
}

// A valid identity without publish permission: its own library refuses the writer.
TEST(SecurityRogue, ValidIdentityWithoutPublishPermissionIsKeptOut) {
  const RogueRun r = run_with_rogue("security_rogue_intruder", 15, true, true, real_trust("intruder"));
  expect_kept_out(r);
  EXPECT_EQ(r.rogue_code, 3) << r.rogue_log;
  EXPECT_NE(r.rogue_log.find("torque_writer refused: Not Allowed By Security"), std::string::npos)
      << r.rogue_log;
}

// An identity from another identity CA (its own trust anchor): authentication fails.
TEST(SecurityRogue, IdentityFromAnotherCaIsKeptOut) {
  const RogueRun r = run_with_rogue(
      "security_rogue_alien", 16, true, true,
      rogue_identity("alien", kPki + "/foreign/identity/ca.pem", kPki + "/permissions_ca.pem",
                     kPki + "/governance.p7s"));
  expect_kept_out(r);
  EXPECT_EQ(rogue_value(r.rogue_log, "torque_writer"), "ok") << r.rogue_log;
  EXPECT_EQ(rogue_value(r.rogue_log, "readers_matched_max"), "0") << r.rogue_log;
  EXPECT_EQ(rogue_value(r.rogue_log, "samples_read"), "0") << r.rogue_log;
}

// Permissions (granting torque) signed by another permissions CA: refused at the handshake.
TEST(SecurityRogue, PermissionsFromAnotherCaAreKeptOut) {
  const RogueRun r = run_with_rogue(
      "security_rogue_forger", 17, true, true,
      rogue_identity("forger", kPki + "/identity_ca.pem", kPki + "/foreign/permissions/ca.pem",
                     kPki + "/foreign/governance.p7s"));
  expect_kept_out(r);
  EXPECT_EQ(rogue_value(r.rogue_log, "torque_writer"), "ok") << r.rogue_log;
  EXPECT_EQ(rogue_value(r.rogue_log, "readers_matched_max"), "0") << r.rogue_log;
  EXPECT_EQ(rogue_value(r.rogue_log, "samples_read"), "0") << r.rogue_log;
}

// A valid identity with signed permission to publish TorqueCommand and ModeCommand (and to
// read the samples, so it answers each one at once): the middleware lets it in; the pins in
// the simulator and the task refuse every sample, and both count them.
TEST(SecurityRogue, PermittedWriterThatIsNotTheControllerIsRefusedByThePin) {
  std::vector<std::string> rogue_args = real_trust("impostor");
  rogue_args.push_back("--sensor-samples");  // also a sensor impostor (issue 12: the sample pin)
  const RogueRun r = run_with_rogue("security_rogue_impostor", 18, true, true, rogue_args);
  ASSERT_EQ(r.sim_code, 0) << r.sim_log;
  EXPECT_EQ(rogue_value(r.rogue_log, "torque_writer"), "ok") << r.rogue_log;
  EXPECT_GE(std::atoi(rogue_value(r.rogue_log, "readers_matched_max").c_str()), 1)
      << "the impostor should pass the middleware: " << r.rogue_log;
  EXPECT_GT(std::atoi(rogue_value(r.rogue_log, "samples_read").c_str()), 100) << r.rogue_log;
  EXPECT_EQ(r.marker_rows, 0) << "rogue torque commands applied";
  const json& dds = r.summary["dds"];
  EXPECT_EQ(dds["replies"], dds["samples_sent"]);
  EXPECT_EQ(dds["reply_timeouts"], 0);
  EXPECT_GT(dds["security"]["torques_refused_sender"].get<std::uint64_t>(), 100u) << dds.dump();
  EXPECT_EQ(dds["security"]["torque_writers_refused"], 1);
  EXPECT_GT(dds["security"]["task_commands_refused_sender"].get<std::uint64_t>(), 0u) << dds.dump();
  // No rogue SAFE command taken: a SAFE entry at all is a link loss (a start-up timeout, the
  // task's never-received timer of 1 s when a loaded machine makes the secure start-up
  // slower, latches none).
  EXPECT_EQ(dds["task"]["commands_accepted"], 0);
  const std::uint64_t losses = dds["task"]["link_losses"].get<std::uint64_t>();
  EXPECT_EQ(dds["task"]["safe_entries"].get<std::uint64_t>(), losses);
  EXPECT_LE(losses + dds["task"]["startup_timeouts"].get<std::uint64_t>(), 1u);
  EXPECT_NE(r.sim_log.find("refused writer"), std::string::npos) << r.sim_log;
  EXPECT_NE(r.task_log.find("refused writer"), std::string::npos) << r.task_log;
  // The task's last line counts the samples its pin refused (refused_by_pin=N, N > 0).
  const auto pin_at = r.task_log.find("refused_by_pin=");
  ASSERT_NE(pin_at, std::string::npos) << r.task_log;
  EXPECT_GT(std::atoll(r.task_log.c_str() + pin_at + 15), 0) << r.task_log;
  // Its SensorSamples (sequence and time far ahead, every validity bit) are refused by the
  // task's sample pin before its history: the flight above was not disturbed by them.
  EXPECT_EQ(rogue_value(r.rogue_log, "sample_writer"), "ok") << r.rogue_log;
  EXPECT_GT(std::atoi(rogue_value(r.rogue_log, "sensor_samples_written").c_str()), 10) << r.rogue_log;
  const auto sample_pin_at = r.task_log.find("samples_refused_by_pin=");
  ASSERT_NE(sample_pin_at, std::string::npos) << r.task_log;
  EXPECT_GT(std::atoll(r.task_log.c_str() + sample_pin_at + 23), 0) << r.task_log;
  EXPECT_EQ(dds["task"]["samples_other_writer"], 0) << "refused before the executive";
  EXPECT_EQ(dds["task"]["sequence_jumps"], 0);
  std::printf("impostor: %llu torque commands refused by the simulator's pin, %llu mode "
              "commands by the task's\n",
              static_cast<unsigned long long>(dds["security"]["torques_refused_sender"].get<std::uint64_t>()),
              static_cast<unsigned long long>(dds["security"]["task_commands_refused_sender"].get<std::uint64_t>()));
}

// A copy of the PKI with one file replaced (empty `from`: removed).
fs::path broken_pki(const std::string& name, const std::string& file, const std::string& from) {
  const fs::path d = fs::path(ACS_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::copy(kPki, d, fs::copy_options::recursive);
  fs::remove(d / file);
  if (!from.empty()) {
    fs::copy_file(fs::path(kPki) / from, d / file);
  }
  return d;
}

struct BrokenCase {
  const char* name;
  const char* file;
  const char* from;
  const char* says;  // part of the message
};

// acs_task --security with a missing, expired or wrong file stops before DDS, exit 2, and
// says which file and why.
TEST(SecurityStart, TaskRefusesMissingExpiredOrWrongFiles) {
  const BrokenCase cases[] = {
      {"missing_key", "controller/key.pem", "", "controller/key.pem: cannot open"},
      {"expired_cert", "controller/cert.pem", "expired/cert.pem", "certificate expired on"},
      {"foreign_cert", "controller/cert.pem", "alien/cert.pem", "not issued by the CA"},
      {"wrong_key", "controller/key.pem", "actuator/key.pem", "not the private key of"},
      {"foreign_permissions", "controller/permissions.p7s", "forger/permissions.p7s",
       "not signed by the permissions CA"},
      {"foreign_governance", "governance.p7s", "foreign/governance.p7s", "not signed by the permissions CA"},
      {"other_subject", "controller/permissions.p7s", "actuator/permissions.p7s", "no grant for the subject"},
      {"missing_operator_cert", "operator/cert.pem", "", "operator/cert.pem: cannot open"},
  };
  for (const BrokenCase& c : cases) {
    const fs::path pki = broken_pki(std::string("security_broken_task_") + c.name, c.file, c.from);
    const fs::path log = fs::path(ACS_BINARY_DIR) / (std::string("security_broken_task_") + c.name + ".log");
    fs::remove(log);
    EXPECT_EQ(run_to_end({ACS_TASK_EXE, "--config", kSource + "/config/acs.toml", "--lockstep",
                          "--domain", "19", "--security", pki.string()},
                         env_for(true), log, 30.0),
              2)
        << c.name;
    const std::string text = read_file(log.string());
    EXPECT_NE(text.find(c.says), std::string::npos) << c.name << ": " << text;
    EXPECT_EQ(text.find("running lockstep"), std::string::npos) << c.name << ": " << text;
  }
}

TEST(SecurityStart, SimulatorRefusesMissingExpiredOrWrongFiles) {
  const BrokenCase cases[] = {
      {"missing_key", "actuator/key.pem", "", "actuator/key.pem: cannot open"},
      {"expired_controller_cert", "controller/cert.pem", "expired/cert.pem", "certificate expired on"},
      {"foreign_cert", "actuator/cert.pem", "alien/cert.pem", "not issued by the CA"},
      {"foreign_operator_permissions", "operator/permissions.p7s", "forger/permissions.p7s",
       "not signed by the permissions CA"},
      {"missing_identity_ca", "identity_ca.pem", "", "identity_ca.pem: cannot open"},
  };
  for (const BrokenCase& c : cases) {
    const fs::path pki = broken_pki(std::string("security_broken_sim_") + c.name, c.file, c.from);
    const fs::path log = fs::path(ACS_BINARY_DIR) / (std::string("security_broken_sim_") + c.name + ".log");
    fs::remove(log);
    EXPECT_EQ(run_to_end({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                          "--out", (fs::path(ACS_BINARY_DIR) / "security_broken_out").string(),
                          "--no-plots", "--quiet", "--controller", "dds-lockstep", "--domain",
                          "19", "--connect-timeout", "2", "--security", pki.string()},
                         env_for(true), log, 30.0),
              2)
        << c.name;
    const std::string text = read_file(log.string());
    EXPECT_NE(text.find(c.says), std::string::npos) << c.name << ": " << text;
  }
}

// acs_ctl on the secure bus (issue 14 item 5): the operator identity's command is taken and
// acknowledged, its events and health read; a console without the secure profile gets no
// answer (it cannot even discover the task), and the task's pin counts nothing from it.
TEST(SecurityCtl, TheOperatorsConsoleIsAnsweredAndAPlainOneIsNot) {
  const fs::path d = fresh_dir("secure_ctl");
  const std::string dom = "37";
  const std::string cfg = kSource + "/config/acs.toml";
  ChildProcess task;
  ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", cfg, "--lockstep", "--domain", dom,
                          "--security", kPki},
                         env_for(true), (d / "task.log").string()));
  auto ctl = [&](const std::vector<std::string>& args, bool secure, const std::string& name) {
    std::vector<std::string> argv = {ACS_CTL_EXE, "--config", cfg, "--domain", dom, "--timeout", "8"};
    if (secure) {
      argv.insert(argv.end(), {"--security", kPki});
    }
    argv.insert(argv.end(), args.begin(), args.end());
    const int code = run_to_end(argv, env_for(secure), d / (name + ".log"), 30.0);
    return std::make_pair(code, read_file((d / (name + ".log")).string()));
  };
  const auto safe = ctl({"mode", "safe"}, true, "safe");
  EXPECT_EQ(safe.first, 0) << safe.second << read_file((d / "task.log").string());
  EXPECT_NE(safe.second.find("accepted (counter "), std::string::npos) << safe.second;
  const auto events = ctl({"events", "--json"}, true, "events");
  EXPECT_EQ(events.first, 0) << events.second;
  EXPECT_NE(events.second.find("\"name\":\"COMMAND_ACCEPTED\""), std::string::npos) << events.second;
  EXPECT_NE(events.second.find("\"name\":\"SAFE_ENTERED\""), std::string::npos) << events.second;
  const auto health = ctl({"health", "--json"}, true, "health");
  EXPECT_EQ(health.first, 0) << health.second;
  EXPECT_NE(health.second.find("\"commands_accepted\":1"), std::string::npos) << health.second;
  const auto plain = ctl({"--timeout", "2", "mode", "stabilize"}, false, "plain");
  EXPECT_EQ(plain.first, 3) << plain.second;
  EXPECT_NE(plain.second.find("no answer"), std::string::npos) << plain.second;
  ASSERT_TRUE(task.signal(SIGTERM));
  int code = -1;
  ASSERT_TRUE(task.wait(10.0, code));
  EXPECT_EQ(code, 0);
  const std::string log = read_file((d / "task.log").string());
  EXPECT_NE(log.find("commands_accepted=1 "), std::string::npos) << log;
}

}  // namespace
