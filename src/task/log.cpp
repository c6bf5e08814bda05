// SPDX-License-Identifier: Apache-2.0
#include "acs/task/log.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace acs::task {

namespace {

char g_program[32] = "acs";
bool g_prefix = false;

// JOURNAL_STREAM="<device>:<inode>" of the journal's stream socket (systemd.exec(5)).
bool stderr_is_journal() noexcept {
  const char* js = std::getenv("JOURNAL_STREAM");
  if (js == nullptr || *js == '\0') {
    return false;
  }
  unsigned long long dev = 0;
  unsigned long long ino = 0;
  if (std::sscanf(js, "%llu:%llu", &dev, &ino) != 2) {
    return false;
  }
  struct stat st {};
  if (fstat(STDERR_FILENO, &st) != 0) {
    return false;
  }
  return static_cast<unsigned long long>(st.st_dev) == dev &&
         static_cast<unsigned long long>(st.st_ino) == ino;
}

void write_all(const char* p, std::size_t n) noexcept {
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, p, n);
    if (w < 0 && errno == EINTR) {
      continue;
    }
    if (w <= 0) {
      return;  // nowhere to report it: stderr is gone
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

void vlog(Severity s, const char* fmt, va_list ap) noexcept {
  char line[kMaxLogLine];
  int n = 0;
  if (g_prefix) {
    n = std::snprintf(line, sizeof line, "<%u>%s: ", static_cast<unsigned>(s), g_program);
  } else {
    n = std::snprintf(line, sizeof line, "%s: ", g_program);
  }
  if (n < 0) {
    return;
  }
  std::size_t used = static_cast<std::size_t>(n) < sizeof line ? static_cast<std::size_t>(n)
                                                                  : sizeof line - 1;
  const int m = std::vsnprintf(line + used, sizeof line - used, fmt, ap);
  if (m > 0) {
    used += static_cast<std::size_t>(m) < sizeof line - used ? static_cast<std::size_t>(m)
                                                             : sizeof line - used - 1;
  }
  if (used >= sizeof line - 1) {
    used = sizeof line - 2;  // cut: keep room for the newline
  }
  // The text may end with its own newline: one newline only.
  while (used > 0 && line[used - 1] == '\n') {
    --used;
  }
  line[used++] = '\n';
  write_all(line, used);
}

}  // namespace

void log_init(const char* program) noexcept {
  if (program != nullptr) {
    std::snprintf(g_program, sizeof g_program, "%s", program);
  }
  const char* force = std::getenv("ACS_LOG_PRIORITY_PREFIX");
  if (force != nullptr && std::strcmp(force, "1") == 0) {
    g_prefix = true;
  } else if (force != nullptr && std::strcmp(force, "0") == 0) {
    g_prefix = false;
  } else {
    g_prefix = stderr_is_journal();
  }
}

void log_line(Severity s, const char* fmt, ...) noexcept {
  va_list ap;
  va_start(ap, fmt);
  vlog(s, fmt, ap);
  va_end(ap);
}

void log_event(const EventMsg& e) noexcept {
  char text[512];
  format_event(e, text, sizeof text);
  log_line(e.severity, "event %s", text);
}

}  // namespace acs::task
