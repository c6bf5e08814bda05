// SPDX-License-Identifier: Apache-2.0
// The task's log lines on stderr, each with its syslog priority as a "<N>" prefix when
// stderr is the journal (systemd sets JOURNAL_STREAM to its device and inode; journald then
// files the line at that priority, so `journalctl -p warning` works) and without it on a
// terminal or a file. ACS_LOG_PRIORITY_PREFIX=1 forces the prefix, =0 suppresses it.
// Each line is formatted into a stack buffer and written with one write(2): lines of two
// threads never interleave, and nothing is allocated. Lines longer than kMaxLine are cut.
#pragma once

#include <cstddef>

#include "acs/task/events.hpp"

namespace acs::task {

inline constexpr std::size_t kMaxLogLine = 2048;

// Decides the prefix from the environment and sets the program name ("acs_task"). Init time.
void log_init(const char* program) noexcept;
// "<4>acs_task: " + the formatted text + "\n".
void log_line(Severity s, const char* fmt, ...) noexcept __attribute__((format(printf, 2, 3)));
// The event as a log line at its severity ("acs_task: event #3 t=... SAFE_ENTERED ...").
void log_event(const EventMsg& e) noexcept;

}  // namespace acs::task
