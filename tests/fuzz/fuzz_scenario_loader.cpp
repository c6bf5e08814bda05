// SPDX-License-Identifier: Apache-2.0
// The simulator's scenario loader (sim/scenario) on arbitrary text, through its in-memory
// entry point parse_scenario() with the scenario directory of the repository as the base for
// `controller_config` (so "../acs.toml" loads the real controller configuration).
//
// Properties (abort on violation), for every input:
//   * no exception leaves the API (the loader throws internally; a leak aborts here);
//   * accepted ⇒ a usable scenario: a non-empty name, duration_s >= control period > 0 and
//     at most 1e7 periods, the controller configuration accepted by validate(), commands in
//     time order, every sensor rate <= 1 kHz, integrator max_step_s >= 1 ms and tolerances
//     >= 1e-15 (the bounds of docs/scenario-reference.md that keep a run finite);
//   * refused ⇒ a non-empty message without control characters, at most two lines, whose
//     last line is the scenario's own:
//     "fuzz.toml:LINE:COLUMN: key: reason" (LINE, COLUMN >= 1, a non-empty reason) or
//     "fuzz.toml: reason" (no position: the simulator's dry run, a runtime error); a bad
//     controller configuration puts the task loader's "file:line:column: key: reason" line
//     first (sim/scenario/README.md).
#include <algorithm>
#include <cstring>
#include <exception>
#include <string>

#include "acs_sim/scenario.hpp"
#include "fuzz_common.hpp"

using namespace acs;

namespace {

const std::string kSource = "fuzz.toml";
const std::string kBase = ACS_SOURCE_DIR "/config/scenarios";

bool digits(const std::string& s, std::size_t& i) {
  const std::size_t start = i;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
  return i > start && i - start < 10 && s[start] != '0';
}

// "file:L:C: key: reason" with file = `file` (or any file when `file` is empty).
bool positioned(const std::string& line, const std::string& file) {
  std::size_t i = 0;
  if (!file.empty()) {
    if (line.compare(0, file.size(), file) != 0) return false;
    i = file.size();
  } else {
    // The task loader's line names the controller configuration's path: up to ":<digit>".
    const std::size_t c = line.find(':');
    if (c == std::string::npos || c == 0) return false;
    i = c;
  }
  if (i >= line.size() || line[i] != ':') return false;
  ++i;
  if (!digits(line, i) || i >= line.size() || line[i] != ':') return false;
  ++i;
  if (!digits(line, i) || line.compare(i, 2, ": ") != 0) return false;
  i += 2;
  const std::size_t sep = line.find(": ", i);
  return sep != std::string::npos && sep + 2 < line.size();  // a key ("" is one) and a reason
}

const std::string* g_error = nullptr;

void describe() {
  if (g_error != nullptr) {
    std::fprintf(stderr, "error message: [%s]\n", g_error->c_str());
  }
}

void check_error(const std::string& error) {
  g_error = &error;
  fuzz::g_describe = describe;
  FUZZ_CHECK(!error.empty());
  for (char ch : error) {
    const auto u = static_cast<unsigned char>(ch);
    FUZZ_CHECK(ch == '\n' || (u >= 0x20 && u != 0x7f));  // no control characters
  }
  FUZZ_CHECK(std::count(error.begin(), error.end(), '\n') <= 1);
  const std::size_t nl = error.rfind('\n');
  const std::string last = nl == std::string::npos ? error : error.substr(nl + 1);
  const bool plain = last.compare(0, kSource.size() + 2, kSource + ": ") == 0 &&
                     last.size() > kSource.size() + 2;
  FUZZ_CHECK(positioned(last, kSource) || plain);
  if (nl != std::string::npos) {
    // The controller configuration's own message, one line, then the scenario's.
    const std::string first = error.substr(0, nl);
    FUZZ_CHECK(first.find('\n') == std::string::npos);
    FUZZ_CHECK(positioned(first, ""));
  }
}

void check_spec(const sim::ScenarioSpec& s) {
  FUZZ_CHECK(!s.name.empty());
  FUZZ_CHECK(validate(s.task.controller).status == Status::kOk);
  FUZZ_CHECK(s.sim.control_period_s > 0.0 && std::isfinite(s.sim.control_period_s));
  FUZZ_CHECK(std::isfinite(s.sim.duration_s) && s.sim.duration_s >= s.sim.control_period_s);
  FUZZ_CHECK(s.sim.duration_s <= 1e7 * s.sim.control_period_s * (1.0 + 1e-9));
  const sim::SensorConfig& sc = s.sim.sensors;
  for (double rate : {sc.gyro.timing.rate_hz, sc.star_tracker.timing.rate_hz,
                      sc.direction.timing.rate_hz, sc.navigation.timing.rate_hz}) {
    FUZZ_CHECK(rate >= 0.0 && rate <= 1000.0);
  }
  FUZZ_CHECK(s.sim.plant.max_step_s >= 1e-3 && s.sim.plant.abs_tol >= 1e-15 &&
             s.sim.plant.rel_tol >= 1e-14);
  for (std::size_t i = 1; i < s.sim.commands.size(); ++i) {
    FUZZ_CHECK(s.sim.commands[i - 1].t_s <= s.sim.commands[i].t_s);
  }
}

bool parse(std::string_view text, std::string& error, sim::ScenarioSpec& spec) {
  try {
    return sim::parse_scenario(text, kSource, kBase, spec, error);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exception leaked from parse_scenario: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "exception leaked from parse_scenario\n");
  }
  FUZZ_CHECK(!"no exception leaves parse_scenario");
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (64u << 10)) {
    return 0;  // scenario files are a few kB; load_scenario allows 4 MiB, parsing is linear
  }
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  sim::ScenarioSpec spec;
  std::string error;
  const bool ok = parse(text, error, spec);
  if (ok) {
    check_spec(spec);
  } else {
    check_error(error);
  }
  return 0;
}
