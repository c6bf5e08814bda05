// acs_print_reference task|scenario: writes the configuration reference generated from the
// loader's table (docs/config-reference.md, docs/scenario-reference.md) to stdout. The ctest
// tests config_reference_in_sync and scenario_reference_in_sync compare it with docs/.
#include <cstdio>
#include <cstring>
#include <string>

#include "acs/task/config.hpp"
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
  std::fprintf(stderr, "usage: acs_print_reference task|scenario\n");
  return 2;
}
