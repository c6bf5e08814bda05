// SPDX-License-Identifier: Apache-2.0
// The task's events: what happened, when, how severe, with a few numeric arguments. The
// executive detects them on the control thread from state it already keeps (the mode the
// health reports, the controller's counters, the link, the sample gate) and hands each to
// the bus (Bus::write_event): the DDS bus queues it to the telemetry thread, which publishes
// the Event topic (idl/acs.idl, TRANSIENT_LOCAL, bounded history) and writes the same line
// on stderr with its syslog priority. No heap, no I/O on the control thread.
//
// The list is declared once, here: X(name, code, severity, a[] and x[] meaning). Codes are
// part of the interface (acs_ctl and ground tools decode them): never renumber, only add.
#pragma once

#include <cstddef>
#include <cstdint>

namespace acs::task {

// Syslog priorities (RFC 5424), as journald reads them from a "<N>" line prefix.
enum class Severity : std::uint8_t { kError = 3, kWarning = 4, kNotice = 5, kInfo = 6 };
const char* to_string(Severity s) noexcept;

#define ACS_TASK_EVENTS(X)                                                                    \
  X(kConfigLoaded, 1, kInfo, "configuration loaded: a0 FNV-1a hash of the file, a1 guidance " \
                             "kind, a2 initial mode, x0 rate Hz")                             \
  X(kTaskStarted, 2, kInfo, "control loop started: a0 1 lockstep / 0 realtime, a1 domain, "   \
                            "x0 rate Hz")                                                     \
  X(kTaskStopping, 3, kNotice, "control loop stopped: a0 cycles run, a1 exit code")           \
  X(kModeChanged, 4, kNotice, "mode changed: a0 from, a1 to, a2 cause")                       \
  X(kSafeEntered, 5, kWarning, "SAFE entered: a0 cause, a1 mode before, a2 last status")      \
  X(kSafeExited, 6, kNotice, "SAFE left: a0 cause, a1 mode now")                              \
  X(kLinkLost, 7, kWarning, "sensor link lost: a0 link losses so far, x0 s since the last "   \
                            "valid sample")                                                   \
  X(kLinkRecovered, 8, kNotice, "sensor link recovered: x0 outage s")                         \
  X(kNoSamplesYet, 9, kNotice, "no valid sensor sample since start: x0 s waited")             \
  X(kStreamStarted, 10, kInfo, "first valid sensor sample: a0 writer")                        \
  X(kPlanBuilt, 11, kInfo, "manoeuvre planned: a0 plans built, x0 t1 s, x1 time to go s")     \
  X(kPlanRepaired, 12, kNotice, "manoeuvre planned with a repaired plan: a0 plans repaired, " \
                                "x0 t1 s")                                                    \
  X(kPlanRefused, 13, kWarning, "manoeuvre refused by the planner: a0 plans refused, a1 "     \
                                "status")                                                     \
  X(kCommandAccepted, 14, kInfo, "command accepted: a0 counter, a1 writer, a2 kind")          \
  X(kCommandRefused, 15, kWarning, "command refused: a0 counter, a1 writer, a2 kind, a3 "     \
                                   "status")                                                  \
  X(kSensorWriterCompeting, 16, kWarning, "another sensor writer: a0 writers seen, a1 the "   \
                                          "active one")                                       \
  X(kSensorWriterSwitched, 17, kNotice, "active sensor writer changed: a0 new writer, a1 "    \
                                        "switches so far")                                    \
  X(kStreamResynced, 18, kNotice, "sensor stream started again: a0 1 explicit restart / 2 "   \
                                  "resync after refusals")                                    \
  X(kPassPhaseChanged, 19, kInfo, "pass phase changed: a0 from, a1 to (acs::PassPhase)")      \
  X(kAcquisition, 20, kInfo, "ground station visible (AOS): x0 elevation rad, x1 range m")    \
  X(kLossOfSignal, 21, kInfo, "ground station below the mask (LOS): x0 elevation rad, x1 "    \
                              "range m")                                                      \
  X(kLoopStalled, 22, kError, "control loop not advancing (watchdog pings withheld): x0 s "   \
                              "since it last advanced")                                       \
  X(kLoopResumed, 23, kNotice, "control loop advancing again: x0 s it was stalled")           \
  X(kEventsDropped, 24, kWarning, "events lost to a full queue: a0 count")                    \
  X(kStreamEnded, 25, kNotice, "the active sensor writer left the bus (deleted, not silent): " \
                               "a0 writer, x0 s since its last valid sample")

enum class EventCode : std::uint16_t {
  kNone = 0,
#define ACS_EVENT_ENUM(name, code, sev, doc) name = code,
  ACS_TASK_EVENTS(ACS_EVENT_ENUM)
#undef ACS_EVENT_ENUM
};
const char* to_string(EventCode c) noexcept;  // "SAFE_ENTERED", ...; "UNKNOWN" if not listed
Severity severity_of(EventCode c) noexcept;   // the declared severity (kError if not listed)
const char* describe(EventCode c) noexcept;   // the line of the list above ("" if not listed)

// Why a mode changed (EventCode::kModeChanged a2, kSafeEntered / kSafeExited a0).
enum class EventCause : std::uint8_t {
  kNone = 0,
  kCommand = 1,      // an operator command
  kInputFault = 2,   // invalid inputs for invalid_steps_to_safe steps (the controller's latch)
  kLinkLoss = 3,     // no valid sample for sample_timeout_s
  kRecovery = 4,     // valid inputs for valid_steps_to_recover steps
  kPlanRefused = 5,  // a REORIENT the planner refused (the controller stabilizes instead)
  kAutomatic = 6,    // the controller's own logic otherwise
  kStreamEnded = 7,  // the sensor writer left the bus (a simulator that finished)
};
const char* to_string(EventCause c) noexcept;

struct EventMsg {
  std::uint64_t sequence = 0;  // 1, 2, ... per run (the bus numbers them; a gap: lost)
  std::int64_t t_ns = 0;       // sample clock: the last processed sample's time
  std::int64_t wall_ns = 0;    // the task's wall clock
  Severity severity = Severity::kInfo;
  EventCode code = EventCode::kNone;
  std::uint8_t mode = 0;       // acs::Mode the health reports after it
  std::int64_t a[4] = {};
  double x[2] = {};
};

// One line, without a priority prefix or a newline: "t=12.300 s SAFE_ENTERED cause=link-loss
// from=STABILIZE status=..." (acs_task's stderr, acs_ctl events). Returns what snprintf
// returns; never writes more than size bytes.
int format_event(const EventMsg& e, char* out, std::size_t size) noexcept;

// FNV-1a 64 of a byte range (the configuration's fingerprint in kConfigLoaded).
std::uint64_t fnv1a64(const void* data, std::size_t n,
                      std::uint64_t h = 14695981039346656037ULL) noexcept;

}  // namespace acs::task
