// acs_task: the attitude-controller task.
//   acs_task --config FILE [--domain N] [--lockstep] [--check-config] [--security DIR]
// Exit codes: 0 clean stop, 1 runtime failure (bus), 2 bad command line or configuration.
#include <sched.h>
#include <sys/mman.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "acs/task/config.hpp"
#include "acs/task/executive.hpp"
#include "acs/task/dds_bus.hpp"
#include "acs/task/dds_io.hpp"
#include "acs/task/security.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: acs_task --config FILE [--domain N] [--lockstep] [--check-config]\n"
               "  --config FILE    task configuration (TOML), validated whole before start\n"
               "  --domain N       DDS domain id 0..230 (overrides [dds] domain_id)\n"
               "  --lockstep       step on each new sample with the sample's time (the\n"
               "                   simulator owns time) instead of the fixed-rate clock\n"
               "  --check-config   validate the configuration and exit (0 valid, 2 not)\n"
               "  --print-config-reference  write the configuration keys as markdown\n"
               "                   (docs/config-reference.md) and exit\n"
               "  --security DIR   DDS Security profile: identity DIR/controller, CAs and\n"
               "                   governance in DIR, ModeCommands accepted only from the\n"
               "                   participant of DIR/operator/cert.pem, SensorSamples only\n"
               "                   from DIR/actuator/cert.pem (README \"DDS Security\")\n"
               "  --alloc-probe-warmup N  (tests) count heap allocations on the control\n"
               "                   thread after N cycles; needs a probe build\n"
               "Environment: CYCLONEDDS_URI selects the DDS configuration.\n");
}

// Decimal digits only (no sign, no space, no base prefix), at most `max`.
bool parse_uint(const char* s, unsigned long max, unsigned long& out) {
  if (s == nullptr || *s == '\0') {
    return false;
  }
  for (const char* c = s; *c != '\0'; ++c) {
    if (*c < '0' || *c > '9') {
      return false;
    }
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(s, &end, 10);
  if (errno != 0 || *end != '\0' || v > max || s[0] == '-') {
    return false;
  }
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const char* config_path = nullptr;
  const char* security_dir = nullptr;
  bool lockstep = false;
  bool check_only = false;
  bool have_domain = false;
  unsigned long domain = 0;
  unsigned long probe_warmup = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    if (std::strcmp(a, "--config") == 0 && has_value) {
      config_path = argv[++i];
    } else if (std::strcmp(a, "--domain") == 0 && has_value) {
      // 0..230: the domains Cyclone DDS can map to ports (232 is its limit) that the
      // security permissions also grant (config/security/permissions: 0..230).
      if (!parse_uint(argv[++i], 230, domain)) {
        std::fprintf(stderr, "acs_task: --domain: expected an integer 0..230, got '%s'\n", argv[i]);
        return 2;
      }
      have_domain = true;
    } else if (std::strcmp(a, "--alloc-probe-warmup") == 0 && has_value) {
      if (!parse_uint(argv[++i], 1000000000UL, probe_warmup)) {
        std::fprintf(stderr, "acs_task: --alloc-probe-warmup: expected a count, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (std::strcmp(a, "--security") == 0 && has_value) {
      security_dir = argv[++i];
    } else if (std::strcmp(a, "--lockstep") == 0) {
      lockstep = true;
    } else if (std::strcmp(a, "--check-config") == 0) {
      check_only = true;
    } else if (std::strcmp(a, "--print-config-reference") == 0) {
      return acs::task::print_config_reference(stdout) ? 0 : 1;
    } else if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else {
      std::fprintf(stderr, "acs_task: unknown or incomplete argument '%s'\n", a);
      usage(stderr);
      return 2;
    }
  }
  if (config_path == nullptr) {
    std::fprintf(stderr, "acs_task: --config FILE is required\n");
    usage(stderr);
    return 2;
  }

  // Init: everything that allocates happens here, before the control loop.
  static acs::task::TaskConfig cfg;
  static acs::task::ConfigError err;
  if (!acs::task::load_task_config(config_path, cfg, err)) {
    std::fprintf(stderr, "acs_task: %s\n", err.message);
    return 2;
  }
  if (have_domain) {
    cfg.dds.domain_id = static_cast<std::uint32_t>(domain);
  }
  // The secure profile: every file checked before DDS sees it (init time; OpenSSL allocates).
  static acs::task::SecurityProfile security;
  if (security_dir != nullptr) {
    char sec_err[1024];
    char op_cert[acs::task::SecurityProfile::kPathCapacity];
    std::snprintf(op_cert, sizeof op_cert, "%s/operator/cert.pem", security_dir);
    acs::task::SecurityStatus st =
        acs::task::make_security_profile(security_dir, "controller", security, sec_err, sizeof sec_err);
    if (st == acs::task::SecurityStatus::kOk) {
      st = acs::task::check_security_profile(security, sec_err, sizeof sec_err);
    }
    if (st == acs::task::SecurityStatus::kOk) {
      st = acs::task::pin_writer_certificate(security, op_cert, "operator", sec_err, sizeof sec_err);
    }
    char act_cert[acs::task::SecurityProfile::kPathCapacity];
    std::snprintf(act_cert, sizeof act_cert, "%s/actuator/cert.pem", security_dir);
    if (st == acs::task::SecurityStatus::kOk) {
      st = acs::task::pin_sample_writer_certificate(security, act_cert, "actuator", sec_err,
                                                    sizeof sec_err);
    }
    if (st != acs::task::SecurityStatus::kOk) {
      std::fprintf(stderr, "acs_task: secure profile (--security %s): %s [%s]\n", security_dir,
                   sec_err, acs::task::to_string(st));
      return 2;
    }
    char own[13];
    char pin[13];
    char sample_pin[13];
    acs::task::format_prefix(security.own_prefix, own);
    acs::task::format_prefix(security.pin_prefix, pin);
    acs::task::format_prefix(security.sample_pin_prefix, sample_pin);
    std::fprintf(stderr,
                 "acs_task: secure profile: identity %s (GUID prefix %s...), ModeCommand only from "
                 "the operator (%s...), SensorSample only from the actuator (%s...)\n",
                 security.identity_cert, own, pin, sample_pin);
  }
  if (check_only) {
    std::printf("acs_task: %s: configuration valid (rate %g Hz, guidance %s, mode %s)\n",
                config_path, cfg.executive.rate_hz, acs::to_string(cfg.controller.guidance.kind),
                acs::to_string(cfg.controller.initial_mode));
    return 0;
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  static acs::task::DdsIo io;
  char dds_err[512];
  if (!io.open(acs::task::DdsIo::Role::kController, cfg.dds.domain_id, cfg.dds, dds_err,
               sizeof dds_err, security_dir != nullptr ? &security : nullptr)) {
    std::fprintf(stderr, "acs_task: %s\n", dds_err);
    return 1;
  }
  static acs::task::DdsBus bus;
  static acs::task::MonotonicClock clock;
  static acs::task::Executive exec;
  if (!bus.start(io)) {
    std::fprintf(stderr, "acs_task: the telemetry thread could not be started\n");
    return 1;
  }
  if (!exec.init(cfg, bus, clock)) {
    std::fprintf(stderr, "acs_task: the executive refused the configuration (%s)\n", config_path);
    return 2;
  }
  exec.set_alloc_probe_warmup(probe_warmup);

  if (cfg.executive.mlockall && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "acs_task: warning: mlockall not permitted (%s); running unlocked\n",
                 std::strerror(errno));
  }
  if (cfg.executive.realtime_priority > 0) {
    sched_param sp{};
    sp.sched_priority = cfg.executive.realtime_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "acs_task: warning: SCHED_FIFO %d not permitted (%s)\n",
                   cfg.executive.realtime_priority, std::strerror(errno));
    }
  }
  std::fprintf(stderr, "acs_task: running %s on domain %u (%s)\n",
               lockstep ? "lockstep" : "realtime", cfg.dds.domain_id, config_path);
  std::fflush(stderr);

  const int rc = lockstep ? exec.run_lockstep(g_stop) : exec.run_realtime(g_stop);

  exec.publish_zero_torque();
  exec.publish_health();
  bus.stop();  // the telemetry thread writes the last snapshot, then ends
  const acs::task::TaskHealth& h = exec.health();
  // One line with every counter of the list (acs/task/health.hpp), name=value.
  std::fprintf(stderr, "acs_task: stopped:");
#define ACS_PRINT_COUNTER(name, type, doc) \
  std::fprintf(stderr, " " #name "=%lld", static_cast<long long>(h.name));
  ACS_TASK_HEALTH_COUNTERS(ACS_PRINT_COUNTER)
#undef ACS_PRINT_COUNTER
  if (io.pinned()) {
    std::fprintf(stderr, " refused_by_pin=%llu refused_writers=%u",
                 static_cast<unsigned long long>(io.refused_samples()), io.refused_writers());
  }
  if (io.sample_pinned()) {
    std::fprintf(stderr, " samples_refused_by_pin=%llu sample_writers_refused=%u",
                 static_cast<unsigned long long>(io.sample_refused_samples()),
                 io.sample_refused_writers());
  }
  std::fprintf(stderr, "\n");
  io.close();
  return rc;
}
