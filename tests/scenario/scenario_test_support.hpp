// SPDX-License-Identifier: Apache-2.0
// Scenario text for the scenario tests (test_scenario_loader.cpp, test_scenario_cli.cpp): a
// small valid scenario as lines, and the edits the tests make to it.
#pragma once

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace scenario_test {

// A small valid scenario (Example 1's spacecraft and ground station) named `name`, with
// controller_config = `controller_config`; tests edit single lines (1-based numbers in the
// comments).
inline std::vector<std::string> scenario_lines(const std::string& name,
                                               const std::string& controller_config) {
  return {
      "[scenario]",                                                    // 1
      "name = \"" + name + "\"",                                       // 2
      "controller_config = \"" + controller_config + "\"",             // 3
      "duration_s = 10.0",                                             // 4
      "seed = 3",                                                      // 5
      "",                                                              // 6
      "[initial]",                                                     // 7
      "lambda_IB = [0.670900566645541, -0.077273729904976, -0.1628015368791540, "
      "-0.719316939833235]",                                           // 8
      "omega_BI_B = [0.0, 0.001, 0.0]",                                // 9
      "",                                                              // 10
      "[orbit]",                                                       // 11
      "a_m = 7028.0e3",                                                // 12
      "e = 0.001",                                                     // 13
      "i_rad = 1.439897",                                              // 14
      "raan_rad = 1.523599",                                           // 15
      "argp_rad = 0.0",                                                // 16
      "mean_anomaly_rad = 1.23",                                       // 17
      "",                                                              // 18
      "[earth]",                                                       // 19
      "theta0_deg = 0.0",                                              // 20
      "",                                                              // 21
      "[target]",                                                      // 22
      "kind = \"ground_station\"",                                     // 23
      "lat_deg = 45.0",                                                // 24
      "lon_deg = 60.0",                                                // 25
  };
}

// The lines as a file's text, each ended by '\n'.
inline std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) {
    s += l + "\n";
  }
  return s;
}

// `text` split into lines (on '\n').
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) {
    v.push_back(l);
  }
  return v;
}

// `lines` with line number `line` (1-based) replaced by `text`.
inline std::vector<std::string> with(std::vector<std::string> lines, int line,
                                     const std::string& text) {
  lines.at(static_cast<std::size_t>(line - 1)) = text;
  return lines;
}

// `lines` with `more` appended.
inline std::vector<std::string> plus(std::vector<std::string> lines,
                                     const std::vector<std::string>& more) {
  lines.insert(lines.end(), more.begin(), more.end());
  return lines;
}

}  // namespace scenario_test
