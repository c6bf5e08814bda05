// SPDX-License-Identifier: Apache-2.0
#include "acs/task/events.hpp"

#include <cstdio>

#include "acs/controller.hpp"
#include "acs/status.hpp"
#include "acs/task/bus.hpp"

namespace acs::task {

namespace {

struct EventInfo {
  EventCode code;
  const char* name;
  Severity severity;
  const char* doc;
};

constexpr EventInfo kEvents[] = {
#define ACS_EVENT_INFO(name, code, sev, doc) {EventCode::name, #name, Severity::sev, doc},
    ACS_TASK_EVENTS(ACS_EVENT_INFO)
#undef ACS_EVENT_INFO
};

// "kSafeEntered" → "SAFE_ENTERED", once per code, in a static table (no heap).
constexpr std::size_t kEventCount = sizeof kEvents / sizeof kEvents[0];
constexpr std::size_t kNameCapacity = 40;
struct NameTable {
  char names[kEventCount][kNameCapacity] = {};
  constexpr NameTable() {
    for (std::size_t i = 0; i < kEventCount; ++i) {
      const char* src = kEvents[i].name + 1;  // skip the 'k'
      std::size_t o = 0;
      for (std::size_t j = 0; src[j] != '\0' && o + 2 < kNameCapacity; ++j) {
        const char c = src[j];
        if (c >= 'A' && c <= 'Z') {
          if (j > 0) {
            names[i][o++] = '_';
          }
          names[i][o++] = c;
        } else {
          names[i][o++] = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
        }
      }
      names[i][o] = '\0';
    }
  }
};
constexpr NameTable kNames{};

const EventInfo* find(EventCode c, std::size_t* index = nullptr) noexcept {
  for (std::size_t i = 0; i < kEventCount; ++i) {
    if (kEvents[i].code == c) {
      if (index != nullptr) {
        *index = i;
      }
      return &kEvents[i];
    }
  }
  return nullptr;
}

const char* mode_name(std::int64_t m) noexcept {
  return m >= 0 && m < kModeCount ? to_string(static_cast<Mode>(m)) : "?";
}

const char* kind_name(std::int64_t k) noexcept {
  switch (k) {
    case kCommandStandby: return "standby";
    case kCommandStabilize: return "stabilize";
    case kCommandReorient: return "reorient";
    case kCommandSafe: return "safe";
    case kCommandPointingAxis: return "axis";
    case kCommandInertialTarget: return "target";
    default: return "?";
  }
}

const char* status_name(std::int64_t s) noexcept {
  return s >= 0 && s <= 255 ? to_string(static_cast<Status>(s)) : "?";
}

const char* cause_name(std::int64_t c) noexcept {
  return c >= 0 && c <= 255 ? to_string(static_cast<EventCause>(c)) : "?";
}

const char* phase_name(std::int64_t p) noexcept {
  return p >= 0 && p <= 3 ? to_string(static_cast<PassPhase>(p)) : "?";
}

constexpr double kRadToDeg = 57.295779513082320876798;

}  // namespace

const char* to_string(Severity s) noexcept {
  switch (s) {
    case Severity::kError: return "error";
    case Severity::kWarning: return "warning";
    case Severity::kNotice: return "notice";
    case Severity::kInfo: return "info";
  }
  return "?";
}

const char* to_string(EventCode c) noexcept {
  std::size_t i = 0;
  return find(c, &i) != nullptr ? kNames.names[i] : "UNKNOWN";
}

Severity severity_of(EventCode c) noexcept {
  const EventInfo* e = find(c);
  return e != nullptr ? e->severity : Severity::kError;
}

const char* describe(EventCode c) noexcept {
  const EventInfo* e = find(c);
  return e != nullptr ? e->doc : "";
}

const char* to_string(EventCause c) noexcept {
  switch (c) {
    case EventCause::kNone: return "none";
    case EventCause::kCommand: return "command";
    case EventCause::kInputFault: return "input-fault";
    case EventCause::kLinkLoss: return "link-loss";
    case EventCause::kRecovery: return "recovery";
    case EventCause::kPlanRefused: return "plan-refused";
    case EventCause::kAutomatic: return "automatic";
    case EventCause::kStreamEnded: return "stream-ended";
  }
  return "?";
}

int format_event(const EventMsg& e, char* out, std::size_t size) noexcept {
  if (out == nullptr || size == 0) {
    return 0;
  }
  char args[160];
  const std::int64_t* a = e.a;
  const double* x = e.x;
  switch (e.code) {
    case EventCode::kConfigLoaded:
      std::snprintf(args, sizeof args, "hash=%016llx guidance=%s initial=%s rate=%g Hz",
                    static_cast<unsigned long long>(a[0]),
                    a[1] >= 0 && a[1] <= 1 ? to_string(static_cast<GuidanceKind>(a[1])) : "?",
                    mode_name(a[2]), x[0]);
      break;
    case EventCode::kTaskStarted:
      std::snprintf(args, sizeof args, "%s domain=%lld rate=%g Hz", a[0] != 0 ? "lockstep" : "realtime",
                    static_cast<long long>(a[1]), x[0]);
      break;
    case EventCode::kTaskStopping:
      std::snprintf(args, sizeof args, "cycles=%lld exit=%lld", static_cast<long long>(a[0]),
                    static_cast<long long>(a[1]));
      break;
    case EventCode::kModeChanged:
      std::snprintf(args, sizeof args, "from=%s to=%s cause=%s", mode_name(a[0]), mode_name(a[1]),
                    cause_name(a[2]));
      break;
    case EventCode::kSafeEntered:
      std::snprintf(args, sizeof args, "cause=%s from=%s status=%s", cause_name(a[0]),
                    mode_name(a[1]), status_name(a[2]));
      break;
    case EventCode::kSafeExited:
      std::snprintf(args, sizeof args, "cause=%s to=%s", cause_name(a[0]), mode_name(a[1]));
      break;
    case EventCode::kLinkLost:
      std::snprintf(args, sizeof args, "losses=%lld silent=%.3f s", static_cast<long long>(a[0]), x[0]);
      break;
    case EventCode::kLinkRecovered:
      std::snprintf(args, sizeof args, "outage=%.3f s", x[0]);
      break;
    case EventCode::kNoSamplesYet:
      std::snprintf(args, sizeof args, "waited=%.3f s", x[0]);
      break;
    case EventCode::kStreamStarted:
      std::snprintf(args, sizeof args, "writer=%llx", static_cast<unsigned long long>(a[0]));
      break;
    case EventCode::kPlanBuilt:
      std::snprintf(args, sizeof args, "plans=%lld t1=%.3f s time_to_go=%.3f s",
                    static_cast<long long>(a[0]), x[0], x[1]);
      break;
    case EventCode::kPlanRepaired:
      std::snprintf(args, sizeof args, "repaired=%lld t1=%.3f s", static_cast<long long>(a[0]), x[0]);
      break;
    case EventCode::kPlanRefused:
      std::snprintf(args, sizeof args, "refused=%lld status=%s", static_cast<long long>(a[0]),
                    status_name(a[1]));
      break;
    case EventCode::kCommandAccepted:
      std::snprintf(args, sizeof args, "counter=%llu writer=%llx kind=%s",
                    static_cast<unsigned long long>(a[0]), static_cast<unsigned long long>(a[1]),
                    kind_name(a[2]));
      break;
    case EventCode::kCommandRefused:
      std::snprintf(args, sizeof args, "counter=%llu writer=%llx kind=%s status=%s",
                    static_cast<unsigned long long>(a[0]), static_cast<unsigned long long>(a[1]),
                    kind_name(a[2]), status_name(a[3]));
      break;
    case EventCode::kSensorWriterCompeting:
      std::snprintf(args, sizeof args, "writers_seen=%lld active=%llx", static_cast<long long>(a[0]),
                    static_cast<unsigned long long>(a[1]));
      break;
    case EventCode::kSensorWriterSwitched:
      std::snprintf(args, sizeof args, "writer=%llx switches=%lld",
                    static_cast<unsigned long long>(a[0]), static_cast<long long>(a[1]));
      break;
    case EventCode::kStreamResynced:
      std::snprintf(args, sizeof args, "how=%s", a[0] == 1 ? "restart" : "resync");
      break;
    case EventCode::kPassPhaseChanged:
      std::snprintf(args, sizeof args, "from=%s to=%s", phase_name(a[0]), phase_name(a[1]));
      break;
    case EventCode::kAcquisition:
    case EventCode::kLossOfSignal:
      std::snprintf(args, sizeof args, "elevation=%.3f deg range=%.1f km", x[0] * kRadToDeg,
                    x[1] / 1000.0);
      break;
    case EventCode::kLoopStalled:
      std::snprintf(args, sizeof args, "stalled=%.3f s", x[0]);
      break;
    case EventCode::kLoopResumed:
      std::snprintf(args, sizeof args, "after=%.3f s", x[0]);
      break;
    case EventCode::kEventsDropped:
      std::snprintf(args, sizeof args, "dropped=%lld", static_cast<long long>(a[0]));
      break;
    case EventCode::kStreamEnded:
      std::snprintf(args, sizeof args, "writer=%llx silent=%.3f s",
                    static_cast<unsigned long long>(a[0]), x[0]);
      break;
    case EventCode::kNone:
    default:
      std::snprintf(args, sizeof args, "a=[%lld %lld %lld %lld] x=[%g %g]",
                    static_cast<long long>(a[0]), static_cast<long long>(a[1]),
                    static_cast<long long>(a[2]), static_cast<long long>(a[3]), x[0], x[1]);
      break;
  }
  return std::snprintf(out, size, "#%llu t=%.3f s %s %s (mode %s)",
                       static_cast<unsigned long long>(e.sequence),
                       static_cast<double>(e.t_ns) * 1e-9, to_string(e.code), args,
                       mode_name(e.mode));
}

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace acs::task
