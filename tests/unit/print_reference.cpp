// SPDX-License-Identifier: Apache-2.0
// acs_print_reference task|scenario|events: writes the configuration reference generated from
// the loader's table (docs/config-reference.md, docs/scenario-reference.md), or the event
// reference generated from the task's event list (docs/events-reference.md), to stdout. The
// ctest tests config_, scenario_ and events_reference_in_sync compare it with docs/.
#include <cstdio>
#include <cstring>
#include <string>

#include "acs/task/config.hpp"
#include "acs/task/events.hpp"
#ifdef ACS_PRINT_SCENARIO
#include "acs_sim/scenario.hpp"
#endif

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "task") == 0) {
    return acs::task::print_config_reference(stdout) ? 0 : 1;
  }
#ifdef ACS_PRINT_SCENARIO
  if (argc == 2 && std::strcmp(argv[1], "scenario") == 0) {
    const std::string s = acs::sim::scenario_reference_markdown();
    return std::fwrite(s.data(), 1, s.size(), stdout) == s.size() ? 0 : 1;
  }
#endif
  if (argc == 2 && std::strcmp(argv[1], "events") == 0) {
    std::printf(
        "# Event reference\n\n"
        "Generated from the task's event list (`ACS_TASK_EVENTS` in include/acs/task/events.hpp)\n"
        "by `acs_print_reference events`; the ctest test events_reference_in_sync keeps it in\n"
        "step. Each event is published on the `acs_Event` topic (TRANSIENT_LOCAL, the newest\n"
        "32 kept for late joiners) and written on acs_task's stderr at its syslog priority\n"
        "(`<N>` prefix when stderr is the journal). `acs_ctl events` prints them. Codes never\n"
        "change meaning; new ones are added at the end.\n\n"
        "| code | name | severity | meaning and arguments |\n|---:|---|---|---|\n");
#define ACS_EVENT_ROW(name, code, sev, doc)                                                \
  std::printf("| %d | `%s` | %s (%d) | %s |\n", code, acs::task::to_string(acs::task::EventCode::name), \
              acs::task::to_string(acs::task::Severity::sev),                              \
              static_cast<int>(acs::task::Severity::sev), doc);
    ACS_TASK_EVENTS(ACS_EVENT_ROW)
#undef ACS_EVENT_ROW
    std::printf(
        "\nCauses (`SAFE_ENTERED` a0, `SAFE_EXITED` a0, `MODE_CHANGED` a2):");
    for (int c = 1; c <= 7; ++c) {
      std::printf(" %d %s%s", c, acs::task::to_string(static_cast<acs::task::EventCause>(c)),
                  c < 7 ? "," : ".\n");
    }
    std::printf(
        "\nModes: 0 STANDBY, 1 STABILIZE, 2 REORIENT, 3 SAFE. `writer` is the publication handle\n"
        "as the task's reader sees it. `t` is the sample clock of the last processed sample;\n"
        "`wall_ns` the task's wall clock. A gap in `sequence` is an event lost to a full queue\n"
        "(counted in the health's `events_dropped`, and reported by `EVENTS_DROPPED`).\n");
    return 0;
  }
  std::fprintf(stderr, "usage: acs_print_reference task|scenario|events\n");
  return 2;
}
