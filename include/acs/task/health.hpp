// SPDX-License-Identifier: Apache-2.0
// Task health: the counters and timing the executive keeps (F Prime rate-group style: cycle
// slips and max execution time), published as ControllerHealth.
//
// The list is declared once, here. Everything else is derived from it: the TaskHealth
// struct, the ControllerHealth message of the bus (acs/task/bus.hpp), the conversion to the
// IDL type (a field missing there fails to compile), the task's exit line and the
// simulator's summary.json ("task" section). X(name, type, one-line meaning).
#pragma once

#include <cstdint>

#define ACS_TASK_HEALTH_COUNTERS(X)                                                            \
  X(cycles, std::uint64_t, "control cycles run (samples answered)")                            \
  X(ticks, std::uint64_t, "realtime ticks")                                                    \
  X(cycle_slips, std::uint64_t, "ticks woken later than one whole period")                     \
  X(last_exec_ns, std::int64_t, "execution time of the last cycle, ns")                        \
  X(max_exec_ns, std::int64_t, "longest cycle execution time, ns")                             \
  X(last_wake_late_ns, std::int64_t, "realtime: lateness of the last wake-up, ns")             \
  X(max_wake_late_ns, std::int64_t, "realtime: largest wake-up lateness, ns")                  \
  X(samples_received, std::uint64_t, "sensor samples taken from the bus, every writer")        \
  X(samples_stale, std::uint64_t, "too old at their tick, superseded, or a tick with none")   \
  X(samples_rejected, std::uint64_t, "data the controller refused (invalid values)")           \
  X(samples_out_of_order, std::uint64_t, "duplicate, older sequence, or time not increasing")  \
  X(samples_missing, std::uint64_t, "sequence gaps of the active writer")                      \
  X(sequence_jumps, std::uint64_t, "sequence or time far ahead: a glitch, refused, not a gap") \
  X(samples_ahead, std::uint64_t, "source time ahead of the reception clock (refused)")        \
  X(samples_other_writer, std::uint64_t, "from a sensor writer that is not the active one")   \
  X(sample_writers_seen, std::uint64_t, "distinct sensor writers seen")                        \
  X(sample_writer_switches, std::uint64_t, "the active sensor writer changed")                 \
  X(stream_restarts, std::uint64_t, "explicit, validated restarts of a writer's stream")       \
  X(resyncs, std::uint64_t, "streams resynchronized after the resync window of refusals")      \
  X(commands_accepted, std::uint64_t, "mode commands the controller accepted")                 \
  X(commands_rejected, std::uint64_t, "mode commands the controller refused")                  \
  X(commands_replayed, std::uint64_t, "mode commands refused as repeats of their writer's")    \
  X(command_writers_seen, std::uint64_t, "distinct mode-command writers seen")                 \
  X(torques_published, std::uint64_t, "torque commands written")                               \
  X(publish_errors, std::uint64_t, "bus writes that failed")                                   \
  X(link_losses, std::uint64_t, "sample timeouts after samples had arrived (-> SAFE)")         \
  X(startup_timeouts, std::uint64_t, "no valid sample within the timeout since start")        \
  X(events, std::uint64_t, "events handed to the bus (acs/task/events.hpp)")                  \
  X(events_dropped, std::uint64_t, "events the bus could not take (a full queue): lost")       \
  X(stream_ends, std::uint64_t, "sample timeouts after the active sensor writer left the bus")

namespace acs::task {

struct TaskHealth {
#define ACS_HEALTH_MEMBER(name, type, doc) type name = 0;
  ACS_TASK_HEALTH_COUNTERS(ACS_HEALTH_MEMBER)
#undef ACS_HEALTH_MEMBER
  bool link_ok = false;
};

}  // namespace acs::task
