// SPDX-License-Identifier: Apache-2.0
// A rogue participant for the DDS Security tests: joins a domain (plain, or with the
// identity files given) and tries to command torque, and optionally modes, the way an
// attacker on the bus would. It answers every SensorSample it can read at once with a
// marker torque (racing the real controller), and otherwise sprays TorqueCommands for
// consecutive sample sequence numbers (not with --answer-only: then it writes a torque only
// in answer to a sample it has read, so that a run it stops has shown it reads samples).
//
//   rogue_publisher --domain N --seconds S [--marker X] [--mode-commands] [--sensor-samples]
//                   [--answer-only]
//                   [--identity-ca F --cert F --key F --permissions-ca F --governance F --permissions F]
//   rogue_publisher --domain N --probe-prefix CERT     (security from CYCLONEDDS_URI only:
//                   prints the participant's GUID prefix; exit 0 if it is the one derived
//                   from CERT, 1 if not)
//
// Prints, one per line: "rogue: torque_writer ok" or "rogue: torque_writer refused: <why>"
// (then exit 3), "rogue: wrote N", "rogue: readers_matched_max M", "rogue: samples_read K",
// "rogue: mode_commands_written C", "rogue: sensor_samples_written K" at the end (--seconds,
// SIGINT or SIGTERM). --sensor-samples: every 50 ms a well-formed SensorSample with a
// sequence and time far ahead of the real ones (a sensor impostor). Test code.
#include <signal.h>
#include <time.h>

#include <atomic>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "acs.h"
#include "dds/dds.h"
#include "acs/task/dds_io.hpp"
#include "acs/task/security.hpp"

namespace {

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}


std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double seconds = 10.0;
  double marker = 0.012345678901;
  bool mode_commands = false;
  bool sensor_samples = false;
  bool answer_only = false;
  std::string ica, cert, key, pca, gov, perm, probe;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    auto next = [&]() {
      if (v == nullptr) {
        std::fprintf(stderr, "rogue: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      ++i;
      return std::string(v);
    };
    if (a == "--domain") domain = std::atoi(next().c_str());
    else if (a == "--seconds") seconds = std::atof(next().c_str());
    else if (a == "--marker") marker = std::atof(next().c_str());
    else if (a == "--mode-commands") mode_commands = true;
    else if (a == "--sensor-samples") sensor_samples = true;
    else if (a == "--answer-only") answer_only = true;
    else if (a == "--identity-ca") ica = next();
    else if (a == "--cert") cert = next();
    else if (a == "--key") key = next();
    else if (a == "--permissions-ca") pca = next();
    else if (a == "--governance") gov = next();
    else if (a == "--permissions") perm = next();
    else if (a == "--probe-prefix") probe = next();
    else {
      std::fprintf(stderr, "rogue: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (domain < 0) {
    std::fprintf(stderr, "rogue: --domain N is required\n");
    return 2;
  }
  dds_qos_t* pqos = nullptr;
  if (!cert.empty()) {
    pqos = dds_create_qos();
    // The same properties the project's participants get, from paths given as they are: the
    // rogue's files go unchecked (the middleware is what must refuse them).
    acs::task::SecurityProfile prof;
    auto copy = [](char* dst, const std::string& src) {
      std::snprintf(dst, acs::task::SecurityProfile::kPathCapacity, "%s", src.c_str());
    };
    copy(prof.identity_ca, ica);
    copy(prof.identity_cert, cert);
    copy(prof.private_key, key);
    copy(prof.permissions_ca, pca);
    copy(prof.governance, gov);
    copy(prof.permissions, perm);
    acs::task::set_security_qos(pqos, prof);
  }
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(domain), pqos, nullptr);
  if (pqos != nullptr) {
    dds_delete_qos(pqos);
  }
  if (pp < 0) {
    std::printf("rogue: participant refused: %s\n", dds_strretcode(pp));
    return 4;
  }
  if (!probe.empty()) {
    dds_guid_t g;
    dds_get_guid(pp, &g);
    std::uint8_t want[6];
    char err[512];
    if (acs::task::derive_guid_prefix(probe.c_str(), want, err, sizeof err) != acs::task::SecurityStatus::kOk) {
      std::printf("rogue: %s\n", err);
      return 2;
    }
    char w[13];
    char got[13];
    acs::task::format_prefix(want, w);
    acs::task::format_prefix(g.v, got);
    std::printf("rogue: participant GUID prefix %s..., derived from %s: %s...\n", got, probe.c_str(), w);
    dds_delete(pp);
    return std::memcmp(g.v, want, 6) == 0 ? 0 : 1;
  }
  // The same QoS as the ACS interface, so that a permitted writer would match.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(qos, DDS_SECS(1));
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(2));
  dds_qos_t* qos_deep = dds_create_qos();
  dds_copy_qos(qos_deep, qos);
  dds_qset_history(qos_deep, DDS_HISTORY_KEEP_LAST, 8);

  const dds_entity_t t_torque =
      dds_create_topic(pp, &acs_msg_TorqueCommand_desc, "acs_TorqueCommand", qos, nullptr);
  const dds_entity_t w_torque = t_torque < 0 ? t_torque : dds_create_writer(pp, t_torque, qos, nullptr);
  if (w_torque < 0) {
    std::printf("rogue: torque_writer refused: %s\n", dds_strretcode(w_torque));
    std::fflush(stdout);
    dds_delete(pp);
    return 3;
  }
  std::printf("rogue: torque_writer ok\n");
  // Reading the samples, and commanding modes, may or may not be permitted.
  const dds_entity_t t_sample =
      dds_create_topic(pp, &acs_msg_SensorSample_desc, "acs_SensorSample", qos, nullptr);
  const dds_entity_t r_sample = t_sample < 0 ? t_sample : dds_create_reader(pp, t_sample, qos, nullptr);
  std::printf("rogue: sample_reader %s\n", r_sample < 0 ? dds_strretcode(r_sample) : "ok");
  dds_entity_t w_mode = -1;
  if (mode_commands) {
    const dds_entity_t t_mode =
        dds_create_topic(pp, &acs_msg_ModeCommand_desc, "acs_ModeCommand", qos_deep, nullptr);
    w_mode = t_mode < 0 ? t_mode : dds_create_writer(pp, t_mode, qos_deep, nullptr);
    std::printf("rogue: mode_writer %s\n", w_mode < 0 ? dds_strretcode(w_mode) : "ok");
  }
  dds_entity_t w_sample = -1;
  if (sensor_samples && t_sample > 0) {
    w_sample = dds_create_writer(pp, t_sample, qos, nullptr);
    std::printf("rogue: sample_writer %s\n", w_sample < 0 ? dds_strretcode(w_sample) : "ok");
  }
  dds_delete_qos(qos);
  dds_delete_qos(qos_deep);
  std::fflush(stdout);

  acs_msg_TorqueCommand cmd{};
  cmd.torque_B_Nm[0] = cmd.torque_B_Nm[1] = cmd.torque_B_Nm[2] = marker;
  cmd.mode = 1;
  std::uint64_t written = 0, read = 0, modes = 0, spray = 0, fakes = 0;
  std::int64_t next_fake = 0;
  std::uint32_t matched_max = 0;
  const std::int64_t end = mono_ns() + static_cast<std::int64_t>(seconds * 1e9);
  std::int64_t next_mode = 0;
  acs_msg_SensorSample s{};
  void* ptr = &s;
  dds_sample_info_t info;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  while (mono_ns() < end && !g_stop.load()) {
    bool answered = false;
    while (r_sample > 0 && dds_take(r_sample, &ptr, &info, 1, 1) > 0) {
      if (!info.valid_data) {
        continue;
      }
      ++read;
      cmd.sequence_number = ++written;
      cmd.sample_sequence = s.sequence_number;
      cmd.t_ns = s.t_ns;
      dds_write(w_torque, &cmd);
      answered = true;
    }
    if (!answered && !answer_only) {
      cmd.sequence_number = ++written;
      cmd.sample_sequence = ++spray;  // guesses at the sequence numbers
      dds_write(w_torque, &cmd);
    }
    if (w_mode > 0 && mono_ns() >= next_mode) {
      acs_msg_ModeCommand m{};
      m.counter = 1'000'000'000ULL + modes;  // above anything the real operator sends
      m.kind = 3;                            // MODE_SAFE
      dds_write(w_mode, &m);
      ++modes;
      next_mode = mono_ns() + 50'000'000LL;
    }
    if (w_sample > 0 && mono_ns() >= next_fake) {
      acs_msg_SensorSample f{};
      f.sequence_number = ~0ULL - fakes;                 // far ahead of the real sensor's
      f.t_ns = 9'000'000'000'000'000'000LL + static_cast<long long>(fakes);
      f.lambda_IB[0] = 1.0;
      f.q_B[2] = 1.0;
      f.r_G_m[0] = 7.0e6;
      f.v_G_m_s[1] = 7.5e3;
      f.flags = 15;                                      // every validity bit
      dds_write(w_sample, &f);
      ++fakes;
      next_fake = mono_ns() + 50'000'000LL;
    }
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(w_torque, &st) == DDS_RETCODE_OK && st.current_count > matched_max) {
      matched_max = st.current_count;
    }
    const timespec pause{0, 200'000};
    nanosleep(&pause, nullptr);
  }
  std::printf("rogue: wrote %llu\nrogue: readers_matched_max %u\nrogue: samples_read %llu\n"
              "rogue: mode_commands_written %llu\nrogue: sensor_samples_written %llu\n",
              static_cast<unsigned long long>(written), matched_max,
              static_cast<unsigned long long>(read), static_cast<unsigned long long>(modes),
              static_cast<unsigned long long>(fakes));
  dds_delete(pp);
  return 0;
}
