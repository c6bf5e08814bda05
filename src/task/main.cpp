// SPDX-License-Identifier: Apache-2.0
// acs_task: the attitude-controller task.
//   acs_task --config FILE [--domain N] [--lockstep] [--check-config] [--security DIR]
// Exit codes: 0 clean stop, 1 runtime failure (bus), 2 bad command line or configuration.
// Log lines on stderr carry their syslog priority when stderr is the journal
// (acs/task/log.hpp); under systemd (Type=notify) it reports READY after init, pings the
// watchdog while the control loop advances and reports STOPPING (acs/task/service_notify.hpp).
#include <sched.h>
#include <sys/mman.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "acs/task/config.hpp"
#include "acs/task/dds_bus.hpp"
#include "acs/task/dds_io.hpp"
#include "acs/task/events.hpp"
#include "acs/task/executive.hpp"
#include "acs/task/log.hpp"
#include "acs/task/parse.hpp"
#include "acs/task/security.hpp"
#include "acs/task/service_notify.hpp"
#include "acs/version.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

using acs::task::Severity;
using acs::task::log_line;

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: acs_task --config FILE [--domain N] [--lockstep] [--check-config]\n"
               "Attitude-controller task (uniaxial pointing, vector-motion model): reads sensor\n"
               "samples and operator commands over Cyclone DDS, publishes torque commands,\n"
               "health and events.\n"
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
               "                   from DIR/actuator/cert.pem (docs/security.md)\n"
               "  --shared-memory  as [dds] shared_memory = true: samples and torques eligible\n"
               "                   for Cyclone's shared-memory transport (with\n"
               "                   config/cyclonedds-shm.xml and iox-roudi: sim/with-roudi.sh)\n"
               "  --stage-timing   (benchmarks) time the task's stages of each round trip\n"
               "                   (sample delivery, control, output hand-off, torque\n"
               "                   write; wall clock) and log their quantiles at the stop\n"
               "  --alloc-probe-warmup N  (tests) count heap allocations on the control\n"
               "                   thread after N cycles; needs a probe build\n"
               "  --version        print the version and exit\n"
               "  -h, --help       print this help and exit\n"
               "Exit status: 0 clean stop (SIGTERM, SIGINT), 1 runtime failure (DDS), 2 bad\n"
               "command line or configuration.\n"
               "Environment: CYCLONEDDS_URI selects the DDS configuration; NOTIFY_SOCKET and\n"
               "WATCHDOG_USEC (set by systemd for a Type=notify unit) enable the readiness\n"
               "and watchdog notifications; ACS_LOG_PRIORITY_PREFIX=1|0 forces the syslog\n"
               "priority prefix of the log lines on or off (default: on when stderr is the\n"
               "journal).\n");
}

// The configuration file's FNV-1a 64 fingerprint (init time), 0 if it cannot be read.
std::uint64_t file_fingerprint(const char* path) {
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    return 0;
  }
  std::uint64_t h = 14695981039346656037ULL;
  unsigned char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    h = acs::task::fnv1a64(buf, n, h);
  }
  std::fclose(f);
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  acs::task::log_init("acs_task");
  const char* config_path = nullptr;
  const char* security_dir = nullptr;
  bool lockstep = false;
  bool check_only = false;
  bool stage_timing = false;
  bool shared_memory = false;
  bool have_domain = false;
  std::uint64_t domain = 0;
  std::uint64_t probe_warmup = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    if (std::strcmp(a, "--config") == 0 && has_value) {
      config_path = argv[++i];
    } else if (std::strcmp(a, "--domain") == 0 && has_value) {
      // 0..230: the domains Cyclone DDS can map to ports (232 is its limit) that the
      // security permissions also grant (config/security/permissions: 0..230).
      if (!acs::task::parse_decimal(argv[++i], 230, domain)) {
        log_line(Severity::kError, "--domain: expected an integer 0..230, got '%s'", argv[i]);
        return 2;
      }
      have_domain = true;
    } else if (std::strcmp(a, "--alloc-probe-warmup") == 0 && has_value) {
      if (!acs::task::parse_decimal(argv[++i], 1000000000ULL, probe_warmup)) {
        log_line(Severity::kError, "--alloc-probe-warmup: expected a count, got '%s'", argv[i]);
        return 2;
      }
    } else if (std::strcmp(a, "--security") == 0 && has_value) {
      security_dir = argv[++i];
    } else if (std::strcmp(a, "--lockstep") == 0) {
      lockstep = true;
    } else if (std::strcmp(a, "--stage-timing") == 0) {
      stage_timing = true;
    } else if (std::strcmp(a, "--shared-memory") == 0) {
      shared_memory = true;
    } else if (std::strcmp(a, "--check-config") == 0) {
      check_only = true;
    } else if (std::strcmp(a, "--print-config-reference") == 0) {
      return acs::task::print_config_reference(stdout) ? 0 : 1;
    } else if (std::strcmp(a, "--version") == 0) {
      std::printf("acs_task %s\n", acs::build_description());
      return 0;
    } else if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else {
      log_line(Severity::kError, "unknown or incomplete argument '%s'", a);
      usage(stderr);
      return 2;
    }
  }
  if (config_path == nullptr) {
    log_line(Severity::kError, "--config FILE is required");
    usage(stderr);
    return 2;
  }

  // Init: everything that allocates happens here, before the control loop.
  static acs::task::TaskConfig cfg;
  static acs::task::ConfigError err;
  if (!acs::task::load_task_config(config_path, cfg, err)) {
    log_line(Severity::kError, "%s", err.message);
    return 2;
  }
  if (shared_memory) {
    cfg.dds.shared_memory = true;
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
      log_line(Severity::kError, "secure profile (--security %s): %s [%s]", security_dir,
               sec_err, acs::task::to_string(st));
      return 2;
    }
    char own[13];
    char pin[13];
    char sample_pin[13];
    acs::task::format_prefix(security.own_prefix, own);
    acs::task::format_prefix(security.pin_prefix, pin);
    acs::task::format_prefix(security.sample_pin_prefix, sample_pin);
    log_line(Severity::kInfo,
             "secure profile: identity %s (GUID prefix %s...), ModeCommand only from the "
             "operator (%s...), SensorSample only from the actuator (%s...)",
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

  // systemd (Type=notify): checked before DDS starts, so that a malformed environment stops
  // start-up with its reason instead of a watchdog kill later.
  static acs::task::ServiceNotifier notifier;
  char notify_err[256];
  if (!notifier.open_from_environment(notify_err, sizeof notify_err)) {
    log_line(Severity::kError, "%s", notify_err);
    return 2;
  }

  static acs::task::DdsIo io;
  char dds_err[512];
  if (!io.open(acs::task::DdsIo::Role::kController, cfg.dds.domain_id, cfg.dds, dds_err,
               sizeof dds_err, security_dir != nullptr ? &security : nullptr)) {
    log_line(Severity::kError, "%s", dds_err);
    return 1;
  }
  static acs::task::DdsBus bus;
  static acs::task::MonotonicClock clock;
  static acs::task::Executive exec;
  if (stage_timing) {
    bus.enable_stage_timing();
  }
  if (!bus.start(io)) {
    log_line(Severity::kError, "the telemetry thread could not be started");
    return 1;
  }
  if (!exec.init(cfg, bus, clock)) {
    log_line(Severity::kError, "the executive refused the configuration (%s)", config_path);
    return 2;
  }
  exec.set_alloc_probe_warmup(probe_warmup);
  exec.announce(acs::task::EventCode::kConfigLoaded,
                static_cast<std::int64_t>(file_fingerprint(config_path)),
                static_cast<std::int64_t>(cfg.controller.guidance.kind),
                static_cast<std::int64_t>(cfg.controller.initial_mode), cfg.executive.rate_hz);

  if (cfg.executive.mlockall && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    log_line(Severity::kWarning, "mlockall not permitted (%s); running unlocked",
             std::strerror(errno));
  }
  if (cfg.executive.realtime_priority > 0) {
    sched_param sp{};
    sp.sched_priority = cfg.executive.realtime_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      log_line(Severity::kWarning, "SCHED_FIFO %d not permitted (%s)",
               cfg.executive.realtime_priority, std::strerror(errno));
    }
  }

  // The watchdog pings from a thread of its own, half of WatchdogSec apart, and only while
  // the control loop advances. A loop slower than that interval would look stalled.
  static acs::task::ServiceWatchdog watchdog;
  if (notifier.watchdog_usec() > 0) {
    const std::int64_t interval_ns = notifier.watchdog_usec() * 1000 / 2;
    // Lockstep passes at least every 100 ms (its wait for data); realtime once per period.
    const std::int64_t pass_ns = lockstep ? 100'000'000LL : exec.period_ns();
    if (pass_ns >= interval_ns) {
      log_line(Severity::kError,
               "WatchdogSec (%.3f s) is too short for a control loop that passes every %.3f s: "
               "the watchdog needs at least 2 passes per half of it; set WatchdogSec >= %.3f s",
               static_cast<double>(notifier.watchdog_usec()) * 1e-6,
               static_cast<double>(pass_ns) * 1e-9, static_cast<double>(pass_ns) * 4e-9);
      return 2;
    }
    if (!watchdog.start(notifier, exec.loop_pass_counter(), interval_ns, &bus)) {
      log_line(Severity::kError, "the service watchdog thread could not be started");
      return 1;
    }
  }
  log_line(Severity::kInfo, "%s: running %s on domain %u (%s)", acs::build_description(),
           lockstep ? "lockstep" : "realtime", cfg.dds.domain_id, config_path);
  exec.announce(acs::task::EventCode::kTaskStarted, lockstep ? 1 : 0,
                static_cast<std::int64_t>(cfg.dds.domain_id), 0, cfg.executive.rate_hz);
  if (notifier.enabled()) {
    char status[160];
    std::snprintf(status, sizeof status, "READY=1\nSTATUS=%s on domain %u, %g Hz",
                  lockstep ? "lockstep" : "realtime", cfg.dds.domain_id, cfg.executive.rate_hz);
    if (!notifier.send(status)) {
      log_line(Severity::kWarning, "READY could not be sent to NOTIFY_SOCKET (%s)",
               std::strerror(errno));
    }
  }

  const int rc = lockstep ? exec.run_lockstep(g_stop) : exec.run_realtime(g_stop);

  notifier.send("STOPPING=1");
  watchdog.stop();
  exec.publish_zero_torque();
  exec.announce(acs::task::EventCode::kTaskStopping, static_cast<std::int64_t>(exec.health().cycles),
                rc);
  exec.publish_health();
  bus.stop();  // the telemetry thread writes the last snapshot and events, then ends
  if (const acs::task::StageTimes* st = bus.stage_times()) {
    // Quantiles at 1 µs resolution below 2 ms (LatenessHistogram).
    auto q = [](const acs::task::LatenessHistogram& hg, double p) {
      return static_cast<long long>(hg.quantile_ns(p));
    };
    log_line(Severity::kInfo,
             "round-trip stages (ns, p50/p99/max): sample_delivery %lld/%lld/%lld over %llu, "
             "control %lld/%lld/%lld over %llu, handoff %lld/%lld/%lld over %llu, "
             "torque_write %lld/%lld/%lld over %llu",
             q(st->sample_delivery, 0.5), q(st->sample_delivery, 0.99),
             static_cast<long long>(st->sample_delivery.max_ns()),
             static_cast<unsigned long long>(st->sample_delivery.count()), q(st->control, 0.5),
             q(st->control, 0.99), static_cast<long long>(st->control.max_ns()),
             static_cast<unsigned long long>(st->control.count()), q(st->handoff, 0.5),
             q(st->handoff, 0.99), static_cast<long long>(st->handoff.max_ns()),
             static_cast<unsigned long long>(st->handoff.count()), q(st->torque_write, 0.5),
             q(st->torque_write, 0.99), static_cast<long long>(st->torque_write.max_ns()),
             static_cast<unsigned long long>(st->torque_write.count()));
  }
  const acs::task::TaskHealth& h = exec.health();
  // One line with every counter of the list (acs/task/health.hpp), name=value.
  char line[acs::task::kMaxLogLine];
  std::size_t used = 0;
  auto append = [&line, &used](const char* fmt, auto... args) {
    if (used < sizeof line) {
      const int n = std::snprintf(line + used, sizeof line - used, fmt, args...);
      used += n > 0 ? static_cast<std::size_t>(n) : 0;
    }
  };
  append("%s", "stopped:");
#define ACS_PRINT_COUNTER(name, type, doc) append(" " #name "=%lld", static_cast<long long>(h.name));
  ACS_TASK_HEALTH_COUNTERS(ACS_PRINT_COUNTER)
#undef ACS_PRINT_COUNTER
  if (io.pinned()) {
    append(" refused_by_pin=%llu refused_writers=%u",
           static_cast<unsigned long long>(io.refused_samples()), io.refused_writers());
  }
  if (io.sample_pinned()) {
    append(" samples_refused_by_pin=%llu sample_writers_refused=%u",
           static_cast<unsigned long long>(io.sample_refused_samples()), io.sample_refused_writers());
  }
  append(" watchdog_pings=%llu watchdog_withheld=%llu",
         static_cast<unsigned long long>(watchdog.pings()),
         static_cast<unsigned long long>(watchdog.withheld()));
  log_line(rc == 0 ? Severity::kInfo : Severity::kError, "%s", line);
  io.close();
  return rc;
}
