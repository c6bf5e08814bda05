// SPDX-License-Identifier: Apache-2.0
// acs_ctl: the operator's console of the ACS task (docs/operations.md).
//   acs_ctl [options] mode standby|stabilize|safe
//   acs_ctl [options] reorient --t1 S --q X Y Z [--qdot X Y Z]
//   acs_ctl [options] axis X Y Z
//   acs_ctl [options] target X Y Z
//   acs_ctl [options] health [--follow] [--json]
//   acs_ctl [options] events [--follow] [--json]
// A command waits for the task's acknowledgement of that command: the task's Event
// COMMAND_ACCEPTED / COMMAND_REFUSED (or its health's last_command_*) carrying the command's
// counter. The counter is the console's wall clock in ns at the send: strictly increasing for
// a writer, and different for two consoles.
// Exit status: 0 accepted (health, events: shown), 1 refused by the task (the reason is
// printed), 2 usage or bad input (nothing sent), 3 no answer within --timeout.
#include <signal.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "acs/controller.hpp"
#include "acs/status.hpp"
#include "acs/task/bus.hpp"
#include "acs/task/config.hpp"
#include "acs/task/dds_io.hpp"
#include "acs/task/events.hpp"
#include "acs/task/idl_convert.hpp"
#include "acs/task/parse.hpp"
#include "acs/task/security.hpp"
#include "acs/version.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRefused = 1;
constexpr int kExitUsage = 2;
constexpr int kExitNoAnswer = 3;

constexpr const char* kDefaultConfig = "/etc/acs/acs.toml";
// A vector given by hand: within this of unit norm it is normalized, beyond it refused.
constexpr double kUnitTolerance = 1e-3;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

void usage(std::FILE* f) {
  std::fprintf(
      f,
      "usage: acs_ctl [--config FILE] [--domain N] [--security DIR] [--timeout S] COMMAND\n"
      "Operator console of the ACS task (acs_task) over Cyclone DDS.\n"
      "Commands (each waits for the task's acknowledgement of that command):\n"
      "  mode standby|stabilize|safe        change the mode\n"
      "  reorient --t1 S --q X Y Z [--qdot X Y Z]\n"
      "                                     Theorem 2 manoeuvre: q_B(t1) = q, dq_B/dt(t1) = qdot\n"
      "                                     (default 0); t1 on the task's sample clock, s\n"
      "  axis X Y Z                         the body axis e_B to point (unit vector)\n"
      "  target X Y Z                       the inertial target direction (unit vector)\n"
      "Monitoring:\n"
      "  health [--follow] [--json]         the latest ControllerHealth (table, or JSON lines)\n"
      "  events [--follow] [--json]         the task's events (the recent ones, then new ones\n"
      "                                     with --follow, until SIGINT)\n"
      "Options:\n"
      "  --config FILE    the task's configuration, for its [dds] section (domain, QoS): the\n"
      "                   console's endpoints must match the task's (default %s)\n"
      "  --domain N       DDS domain id 0..230 (overrides the configuration's)\n"
      "  --security DIR   DDS Security: the operator identity DIR/operator, CAs and\n"
      "                   governance in DIR (the layout of config/security/make-pki.sh)\n"
      "  --timeout S      how long to wait for the task (default 5 s; 0.1..600)\n"
      "  --version        print the version and exit\n"
      "  -h, --help       print this help and exit\n"
      "Vectors: three finite numbers; a vector within %g of unit norm is normalized, any other\n"
      "is refused.\n"
      "Exit status: 0 accepted (or shown), 1 refused by the task (the reason is printed),\n"
      "2 usage or bad input (nothing is sent), 3 no answer from the task within the timeout.\n"
      "Environment: CYCLONEDDS_URI selects the DDS configuration (as for acs_task).\n",
      kDefaultConfig, kUnitTolerance);
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}
std::int64_t wall_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

bool parse_double(const char* s, double& out) {
  if (s == nullptr || *s == '\0') {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v)) {
    return false;
  }
  out = v;
  return true;
}

// Three numbers from argv[i..i+2]; `what` names the argument in the message.
bool parse_vector(int argc, char** argv, int i, const char* what, double (&v)[3]) {
  if (i + 2 >= argc) {
    std::fprintf(stderr, "acs_ctl: %s: expected three numbers X Y Z\n", what);
    return false;
  }
  for (int k = 0; k < 3; ++k) {
    if (!parse_double(argv[i + k], v[k])) {
      std::fprintf(stderr, "acs_ctl: %s: '%s' is not a finite number\n", what, argv[i + k]);
      return false;
    }
  }
  return true;
}

bool unit_vector(const char* what, double (&v)[3]) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(std::fabs(n - 1.0) <= kUnitTolerance)) {
    std::fprintf(stderr,
                 "acs_ctl: %s (%g, %g, %g) has norm %g: a unit vector is expected (norm within "
                 "%g of 1)\n",
                 what, v[0], v[1], v[2], n, kUnitTolerance);
    return false;
  }
  for (double& c : v) {
    c /= n;
  }
  return true;
}

const char* mode_name(std::uint8_t m) {
  return m < acs::kModeCount ? acs::to_string(static_cast<acs::Mode>(m)) : "?";
}

// ---------------------------------------------------------------------------- the bus
struct Console {
  acs::task::DdsIo io;
  acs_msg_ControllerHealth health[acs::task::DdsIo::kMaxTake] = {};
  acs_msg_Event events[acs::task::DdsIo::kMaxTake] = {};
  acs_msg_ControllerHealth latest{};
  bool have_health = false;
};

// Takes what is there; returns the number of events taken into c.events (the health is kept
// in c.latest).
int poll(Console& c) {
  const int nh = c.io.take_health(c.health, acs::task::DdsIo::kMaxTake);
  if (nh > 0) {
    c.latest = c.health[nh - 1];
    c.have_health = true;
  }
  const int ne = c.io.take_events(c.events, acs::task::DdsIo::kMaxTake);
  return ne > 0 ? ne : 0;
}

void print_event(const acs_msg_Event& m, bool json) {
  const acs::task::EventMsg e = acs::task::from_idl(m);
  char text[512];
  acs::task::format_event(e, text, sizeof text);
  const unsigned sev = m.severity;
  const char* sev_name = sev >= 3 && sev <= 6 ? acs::task::to_string(static_cast<acs::task::Severity>(sev)) : "?";
  if (json) {
    std::printf(
        "{\"sequence\":%llu,\"t_s\":%.9g,\"wall_ns\":%lld,\"severity\":\"%s\",\"code\":%u,"
        "\"name\":\"%s\",\"mode\":\"%s\",\"a\":[%lld,%lld,%lld,%lld],\"x\":[%.17g,%.17g],"
        "\"text\":\"%s\"}\n",
        static_cast<unsigned long long>(m.sequence_number), static_cast<double>(m.t_ns) * 1e-9,
        static_cast<long long>(m.wall_ns), sev_name, static_cast<unsigned>(m.code),
        acs::task::to_string(e.code), mode_name(m.mode), static_cast<long long>(m.a[0]),
        static_cast<long long>(m.a[1]), static_cast<long long>(m.a[2]),
        static_cast<long long>(m.a[3]), m.x[0], m.x[1], text);
  } else {
    std::printf("%-7s %s\n", sev_name, text);
  }
  std::fflush(stdout);
}

void print_health(const acs_msg_ControllerHealth& h, bool json) {
  const acs::task::ControllerHealthMsg m = acs::task::from_idl(h);
  constexpr double kDeg = 57.295779513082320876798;
  if (json) {
    std::printf("{\"t_s\":%.9g,\"mode\":\"%s\",\"last_status\":\"%s\",\"link_ok\":%s,"
                "\"psi_deg\":%.9g,\"time_to_go_s\":%.9g,\"pass_phase\":\"%s\","
                "\"visibility_valid\":%s,\"visible\":%s,\"elevation_deg\":%.9g,\"range_m\":%.9g,"
                "\"next_aos_valid\":%s,\"next_aos_s\":%.9g,\"next_los_s\":%.9g,"
                "\"saturation_count\":%llu,\"safe_entries\":%llu,\"last_command_counter\":%llu,"
                "\"last_command_status\":\"%s\",\"sample_writers_alive\":%u,"
                "\"torque_readers_matched\":%u",
                static_cast<double>(m.t_ns) * 1e-9, mode_name(m.mode),
                acs::to_string(static_cast<acs::Status>(m.last_status)),
                m.task.link_ok ? "true" : "false", m.psi_rad * kDeg, m.time_to_go_s,
                m.pass_phase <= 3 ? acs::to_string(static_cast<acs::PassPhase>(m.pass_phase)) : "?",
                m.visibility_valid ? "true" : "false", m.visible ? "true" : "false",
                m.elevation_rad * kDeg, m.range_m, m.next_aos_valid ? "true" : "false",
                m.next_aos_s, m.next_los_s, static_cast<unsigned long long>(m.saturation_count),
                static_cast<unsigned long long>(m.safe_entries),
                static_cast<unsigned long long>(m.last_command_counter),
                acs::to_string(static_cast<acs::Status>(m.last_command_status)),
                m.sample_writers_alive, m.torque_readers_matched);
#define ACS_JSON_COUNTER(name, type, doc) \
  std::printf(",\"" #name "\":%lld", static_cast<long long>(m.task.name));
    ACS_TASK_HEALTH_COUNTERS(ACS_JSON_COUNTER)
#undef ACS_JSON_COUNTER
    std::printf("}\n");
  } else {
    std::printf("t                 %.3f s\n", static_cast<double>(m.t_ns) * 1e-9);
    std::printf("mode              %s\n", mode_name(m.mode));
    const bool never = m.task.cycles == 0 && m.task.link_losses == 0;
    std::printf("link              %s\n", m.task.link_ok ? "ok"
                                         : never        ? "no sample yet (torque zero)"
                                                        : "no valid sample within the timeout (SAFE, torque zero)");
    std::printf("last status       %s\n", acs::to_string(static_cast<acs::Status>(m.last_status)));
    std::printf("psi               %.6f deg\n", m.psi_rad * kDeg);
    std::printf("time to go        %.3f s\n", m.time_to_go_s);
    std::printf("pass phase        %s\n",
                m.pass_phase <= 3 ? acs::to_string(static_cast<acs::PassPhase>(m.pass_phase)) : "?");
    if (m.visibility_valid) {
      std::printf("station           %s, elevation %.3f deg, range %.1f km\n",
                  m.visible ? "visible" : "below the mask", m.elevation_rad * kDeg, m.range_m / 1000.0);
    }
    if (m.next_aos_valid) {
      std::printf("next pass         AOS %.1f s, LOS %.1f s, max elevation %.2f deg\n",
                  m.next_aos_s, m.next_los_s, m.next_max_elevation_rad * kDeg);
    }
    std::printf("last command      counter %llu: %s\n",
                static_cast<unsigned long long>(m.last_command_counter),
                acs::to_string(static_cast<acs::Status>(m.last_command_status)));
    std::printf("peers             %u sensor writer(s) alive, %u torque reader(s)\n",
                m.sample_writers_alive, m.torque_readers_matched);
    std::printf("saturated steps   %llu\nsafe entries      %llu\n",
                static_cast<unsigned long long>(m.saturation_count),
                static_cast<unsigned long long>(m.safe_entries));
#define ACS_TABLE_COUNTER(name, type, doc) \
  std::printf("%-24s %lld\n", #name, static_cast<long long>(m.task.name));
    ACS_TASK_HEALTH_COUNTERS(ACS_TABLE_COUNTER)
#undef ACS_TABLE_COUNTER
  }
  std::fflush(stdout);
}

// Waits until the task is there: a health received (TRANSIENT_LOCAL: at once when the task
// runs) and, for commands, the task's ModeCommand reader matched by our writer.
bool wait_for_task(Console& c, std::int64_t deadline, bool need_command_reader) {
  while (!g_stop.load() && mono_ns() < deadline) {
    (void)poll(c);  // events before the command are not ours
    if (c.have_health && (!need_command_reader || c.io.output_matched() > 0)) {
      return true;
    }
    (void)c.io.wait_for_data(20'000'000LL);
  }
  return false;
}

int send_command(Console& c, acs_msg_ModeCommand m, std::int64_t deadline, double timeout_s,
                 unsigned domain) {
  if (!wait_for_task(c, deadline, true)) {
    std::fprintf(stderr,
                 "acs_ctl: no answer: %s on domain %u within %g s (is acs_task running, with the "
                 "same DDS configuration and discovery tag?)\n",
                 c.have_health ? "the task's ModeCommand reader did not match" : "no ControllerHealth",
                 domain, timeout_s);
    return kExitNoAnswer;
  }
  // t1 in the past: judged on the task's own sample clock.
  if (m.kind == acs::task::kCommandReorient) {
    const double t_task_s = static_cast<double>(c.latest.t_ns) * 1e-9;
    if (!(m.t1_s > t_task_s)) {
      std::fprintf(stderr,
                   "acs_ctl: reorient: t1 %.3f s is not after the task's time %.3f s (the "
                   "sample clock of its last processed sample); nothing sent\n",
                   m.t1_s, t_task_s);
      return kExitUsage;
    }
  }
  m.counter = static_cast<std::uint64_t>(wall_ns());
  if (m.counter <= c.latest.last_command_counter) {
    m.counter = c.latest.last_command_counter + 1;  // a wall clock behind the last command's
  }
  if (!c.io.write_mode_command(m)) {
    std::fprintf(stderr, "acs_ctl: the ModeCommand could not be written (DDS)\n");
    return kExitNoAnswer;
  }
  while (!g_stop.load() && mono_ns() < deadline) {
    const int ne = poll(c);
    for (int i = 0; i < ne; ++i) {
      const acs_msg_Event& e = c.events[i];
      const auto code = static_cast<acs::task::EventCode>(e.code);
      if ((code == acs::task::EventCode::kCommandAccepted ||
           code == acs::task::EventCode::kCommandRefused) &&
          static_cast<std::uint64_t>(e.a[0]) == m.counter) {
        const auto st = static_cast<acs::Status>(e.a[3]);
        if (code == acs::task::EventCode::kCommandAccepted) {
          std::printf("accepted (counter %llu, mode %s)\n",
                      static_cast<unsigned long long>(m.counter), mode_name(e.mode));
          return kExitOk;
        }
        std::printf("refused: %s (counter %llu, mode %s)\n", acs::to_string(st),
                    static_cast<unsigned long long>(m.counter), mode_name(e.mode));
        return kExitRefused;
      }
    }
    // The health acknowledges the newest command too (an event lost to a full queue).
    if (c.have_health && c.latest.last_command_counter == m.counter) {
      const auto st = static_cast<acs::Status>(c.latest.last_command_status);
      if (st == acs::Status::kOk) {
        std::printf("accepted (counter %llu, mode %s)\n", static_cast<unsigned long long>(m.counter),
                    mode_name(c.latest.mode));
        return kExitOk;
      }
      std::printf("refused: %s (counter %llu, mode %s)\n", acs::to_string(st),
                  static_cast<unsigned long long>(m.counter), mode_name(c.latest.mode));
      return kExitRefused;
    }
    (void)c.io.wait_for_data(20'000'000LL);
  }
  std::fprintf(stderr,
               "acs_ctl: no answer: the task did not acknowledge the command (counter %llu) within "
               "%g s\n",
               static_cast<unsigned long long>(m.counter), timeout_s);
  return kExitNoAnswer;
}

int show_health(Console& c, std::int64_t deadline, double timeout_s, bool follow, bool json,
                unsigned domain) {
  if (!wait_for_task(c, deadline, false)) {
    std::fprintf(stderr, "acs_ctl: no answer: no ControllerHealth on domain %u within %g s\n",
                 domain, timeout_s);
    return kExitNoAnswer;
  }
  print_health(c.latest, json);
  if (!follow) {
    return kExitOk;
  }
  std::int64_t last_t = c.latest.t_ns;
  std::uint64_t last_cycles = c.latest.cycles;
  while (!g_stop.load()) {
    (void)c.io.wait_for_data(200'000'000LL);
    const int nh = c.io.take_health(c.health, acs::task::DdsIo::kMaxTake);
    for (int i = 0; i < nh; ++i) {
      const acs_msg_ControllerHealth& h = c.health[i];
      if (h.t_ns != last_t || h.cycles != last_cycles || !json) {
        if (!json) {
          std::printf("--\n");
        }
        print_health(h, json);
        last_t = h.t_ns;
        last_cycles = h.cycles;
      }
    }
    (void)c.io.take_events(c.events, acs::task::DdsIo::kMaxTake);  // not shown here
  }
  return kExitOk;
}

int show_events(Console& c, std::int64_t deadline, double timeout_s, bool follow, bool json,
                unsigned domain) {
  // The task is there once its health (or an event) arrives; its TRANSIENT_LOCAL history of
  // events comes with the match. Without --follow: the recent ones, until 0.5 s pass
  // without a new one.
  bool task_seen = false;
  bool said = false;
  std::int64_t quiet_from = 0;
  while (!g_stop.load()) {
    if (c.io.take_health(c.health, acs::task::DdsIo::kMaxTake) > 0) {
      task_seen = true;
    }
    const int ne = c.io.take_events(c.events, acs::task::DdsIo::kMaxTake);
    for (int k = 0; k < ne; ++k) {
      print_event(c.events[k], json);
    }
    const std::int64_t now = mono_ns();
    if (ne > 0) {
      task_seen = true;
      quiet_from = now;
    } else if (task_seen && quiet_from == 0) {
      quiet_from = now;
    }
    if (!task_seen && now > deadline && (!follow || !said)) {
      std::fprintf(stderr, "acs_ctl: no answer: no task on domain %u within %g s%s\n", domain,
                   timeout_s, follow ? " (still waiting)" : "");
      if (!follow) {
        return kExitNoAnswer;
      }
      said = true;
    }
    if (!follow && task_seen && now - quiet_from > 500'000'000LL) {
      return kExitOk;
    }
    (void)c.io.wait_for_data(100'000'000LL);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  const char* config_path = nullptr;
  const char* security_dir = nullptr;
  bool have_domain = false;
  std::uint64_t domain = 0;
  double timeout_s = 5.0;
  int i = 1;
  for (; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    if (std::strcmp(a, "--config") == 0 && has_value) {
      config_path = argv[++i];
    } else if (std::strcmp(a, "--domain") == 0 && has_value) {
      if (!acs::task::parse_decimal(argv[++i], 230, domain)) {
        std::fprintf(stderr, "acs_ctl: --domain: expected an integer 0..230, got '%s'\n", argv[i]);
        return kExitUsage;
      }
      have_domain = true;
    } else if (std::strcmp(a, "--security") == 0 && has_value) {
      security_dir = argv[++i];
    } else if (std::strcmp(a, "--timeout") == 0 && has_value) {
      if (!parse_double(argv[++i], timeout_s) || timeout_s < 0.1 || timeout_s > 600.0) {
        std::fprintf(stderr, "acs_ctl: --timeout: expected seconds 0.1..600, got '%s'\n", argv[i]);
        return kExitUsage;
      }
    } else if (std::strcmp(a, "--version") == 0) {
      std::printf("acs_ctl %s\n", acs::build_description());
      return kExitOk;
    } else if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      usage(stdout);
      return kExitOk;
    } else if (a[0] == '-') {
      std::fprintf(stderr, "acs_ctl: unknown or incomplete option '%s'\n", a);
      usage(stderr);
      return kExitUsage;
    } else {
      break;
    }
  }
  if (i >= argc) {
    std::fprintf(stderr, "acs_ctl: a command is required\n");
    usage(stderr);
    return kExitUsage;
  }
  const char* command = argv[i++];

  // The command and its arguments, all checked before anything touches the bus.
  acs_msg_ModeCommand m{};
  bool is_command = true;
  bool follow = false;
  bool json = false;
  if (std::strcmp(command, "mode") == 0) {
    if (i + 1 != argc) {
      std::fprintf(stderr, "acs_ctl: mode: expected one of standby, stabilize, safe\n");
      return kExitUsage;
    }
    const char* w = argv[i];
    if (std::strcmp(w, "standby") == 0) {
      m.kind = acs::task::kCommandStandby;
    } else if (std::strcmp(w, "stabilize") == 0) {
      m.kind = acs::task::kCommandStabilize;
    } else if (std::strcmp(w, "safe") == 0) {
      m.kind = acs::task::kCommandSafe;
    } else {
      std::fprintf(stderr,
                   "acs_ctl: mode: '%s' is not one of standby, stabilize, safe (a manoeuvre is "
                   "`acs_ctl reorient`)\n",
                   w);
      return kExitUsage;
    }
  } else if (std::strcmp(command, "reorient") == 0) {
    bool have_t1 = false;
    bool have_q = false;
    double q[3] = {0, 0, 0};
    double qdot[3] = {0, 0, 0};
    for (; i < argc; ++i) {
      if (std::strcmp(argv[i], "--t1") == 0 && i + 1 < argc) {
        if (!parse_double(argv[++i], m.t1_s)) {
          std::fprintf(stderr, "acs_ctl: reorient --t1: '%s' is not a finite number of seconds\n", argv[i]);
          return kExitUsage;
        }
        have_t1 = true;
      } else if (std::strcmp(argv[i], "--q") == 0) {
        if (!parse_vector(argc, argv, i + 1, "reorient --q", q)) {
          return kExitUsage;
        }
        i += 3;
        have_q = true;
      } else if (std::strcmp(argv[i], "--qdot") == 0) {
        if (!parse_vector(argc, argv, i + 1, "reorient --qdot", qdot)) {
          return kExitUsage;
        }
        i += 3;
      } else {
        std::fprintf(stderr, "acs_ctl: reorient: unknown or incomplete argument '%s'\n", argv[i]);
        return kExitUsage;
      }
    }
    if (!have_t1 || !have_q) {
      std::fprintf(stderr, "acs_ctl: reorient: --t1 S and --q X Y Z are required\n");
      return kExitUsage;
    }
    if (!unit_vector("reorient --q", q)) {
      return kExitUsage;
    }
    // The derivative of a unit vector is orthogonal to it.
    const double dot = q[0] * qdot[0] + q[1] * qdot[1] + q[2] * qdot[2];
    const double qdot_norm = std::sqrt(qdot[0] * qdot[0] + qdot[1] * qdot[1] + qdot[2] * qdot[2]);
    if (std::fabs(dot) > 1e-6 * (1.0 + qdot_norm)) {
      std::fprintf(stderr,
                   "acs_ctl: reorient --qdot (%g, %g, %g) is not orthogonal to --q (q . qdot = "
                   "%g): the rate of a unit vector is\n",
                   qdot[0], qdot[1], qdot[2], dot);
      return kExitUsage;
    }
    m.kind = acs::task::kCommandReorient;
    for (int k = 0; k < 3; ++k) {
      m.q_B_t1[k] = q[k];
      m.q_B_dot_t1[k] = qdot[k];
    }
  } else if (std::strcmp(command, "axis") == 0 || std::strcmp(command, "target") == 0) {
    double v[3] = {0, 0, 0};
    if (i + 3 != argc) {
      std::fprintf(stderr, "acs_ctl: %s: expected three numbers X Y Z\n", command);
      return kExitUsage;
    }
    if (!parse_vector(argc, argv, i, command, v) || !unit_vector(command, v)) {
      return kExitUsage;
    }
    m.kind = std::strcmp(command, "axis") == 0 ? acs::task::kCommandPointingAxis
                                                : acs::task::kCommandInertialTarget;
    for (int k = 0; k < 3; ++k) {
      m.vector[k] = v[k];
    }
  } else if (std::strcmp(command, "health") == 0 || std::strcmp(command, "events") == 0) {
    is_command = false;
    for (; i < argc; ++i) {
      if (std::strcmp(argv[i], "--follow") == 0) {
        follow = true;
      } else if (std::strcmp(argv[i], "--json") == 0) {
        json = true;
      } else {
        std::fprintf(stderr, "acs_ctl: %s: unknown argument '%s' (--follow, --json)\n", command, argv[i]);
        return kExitUsage;
      }
    }
  } else {
    std::fprintf(stderr, "acs_ctl: unknown command '%s'\n", command);
    usage(stderr);
    return kExitUsage;
  }

  // The task's [dds] section: the console's QoS must match the task's.
  static acs::task::TaskConfig cfg;
  static acs::task::ConfigError err;
  const char* path = config_path != nullptr ? config_path : kDefaultConfig;
  if (!acs::task::load_task_config(path, cfg, err)) {
    std::fprintf(stderr, "acs_ctl: %s%s\n", err.message,
                 config_path == nullptr ? " (the default; give the task's with --config FILE)" : "");
    return kExitUsage;
  }
  const auto dom = static_cast<std::uint32_t>(have_domain ? domain : cfg.dds.domain_id);

  static acs::task::SecurityProfile security;
  if (security_dir != nullptr) {
    char sec_err[1024];
    acs::task::SecurityStatus st =
        acs::task::make_security_profile(security_dir, "operator", security, sec_err, sizeof sec_err);
    if (st == acs::task::SecurityStatus::kOk) {
      st = acs::task::check_security_profile(security, sec_err, sizeof sec_err);
    }
    if (st != acs::task::SecurityStatus::kOk) {
      std::fprintf(stderr, "acs_ctl: secure profile (--security %s): %s [%s]\n", security_dir,
                   sec_err, acs::task::to_string(st));
      return kExitUsage;
    }
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  static Console c;
  char dds_err[512];
  if (!c.io.open(acs::task::DdsIo::Role::kOperator, dom, cfg.dds, dds_err, sizeof dds_err,
                 security_dir != nullptr ? &security : nullptr)) {
    std::fprintf(stderr, "acs_ctl: %s\n", dds_err);
    return kExitNoAnswer;
  }
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  int rc = kExitOk;
  if (is_command) {
    rc = send_command(c, m, deadline, timeout_s, dom);
  } else if (std::strcmp(command, "health") == 0) {
    rc = show_health(c, deadline, timeout_s, follow, json, dom);
  } else {
    rc = show_events(c, deadline, timeout_s, follow, json, dom);
  }
  c.io.close();
  return rc;
}
