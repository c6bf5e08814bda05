// SPDX-License-Identifier: Apache-2.0
// Prediction of a ground station's next pass (AOS, LOS, maximum elevation) from the on-board
// navigation state, for the `preposition` pointing policy (controller.hpp, PassPolicy).
//
// The navigation state (r_G, v_G) is propagated in the rotating frame G with the corrected
// two-body model (48) and a classical fourth-order Runge–Kutta step; the spacecraft's
// elevation over the station's geodetic horizon is checked after every step. A crossing of
// the mask is refined on the cubic Hermite interpolant of the two steps' positions and
// velocities by bisection (kRefineIterations halvings of the step: 20 s / 2^24 ≈ 1.2 µs).
//
// The search is incremental: advance() takes at most `steps_per_cycle` Runge–Kutta steps (and
// at most two refinements: the AOS's and the LOS's), so its cost per control cycle is
// bounded whatever the horizon; a search over horizon_s needs
// ceil(horizon_s / (step_s · steps_per_cycle)) calls. No heap, no exceptions.
//
// The model is two-body. Against the simulator's J2 truth, searches started 1000–1800 s
// ahead put AOS within 1.3 s and LOS within 5.1 s (docs/passes.md); the controller searches
// again from every fresh fix once a search is done, so the slew onto a pass is planned from a
// search started at most one search latency before it.
#pragma once

#include <cstdint>

#include "acs/guidance.hpp"
#include "acs/types.hpp"

namespace acs {

struct PassPredictorParams {
  double horizon_s = 6000.0;          // how far ahead a search looks (about one LEO orbit)
  double step_s = 20.0;               // Runge–Kutta step
  std::uint32_t steps_per_cycle = 4;  // the per-cycle budget
};

// The result of the last completed search.
struct PassPrediction {
  bool valid = false;                 // a search has completed
  bool aos_found = false;             // an AOS within [searched_from_s, searched_to_s]
  bool los_found = false;             // its LOS too (else the pass runs past the horizon)
  double searched_from_s = 0.0;       // the navigation fix the search started from
  double searched_to_s = 0.0;
  double aos_s = 0.0;                 // first time the elevation reaches the mask from below
  double los_s = 0.0;                 // the time it falls below the mask again
  double max_elevation_rad = 0.0;     // over the pass (parabola through the top three steps)
  Vec3 los_I_at_aos = Vec3::UnitX();  // spacecraft → station at AOS, unit, inertial axes
};

class PassPredictor {
 public:
  static constexpr int kRefineIterations = 24;
  // A state outside these radii is not searched (start() ignores it; a propagation that
  // leaves them ends the search): half the Earth's equatorial radius, 10^9 m.
  static constexpr double kMinRadius_m = 0.5 * kWgs84A_m;
  static constexpr double kMaxRadius_m = 1e9;

  // s_G, up_G: the station and its geodetic up (guidance.hpp). The parameters are validated
  // by the controller (validate()).
  void configure(const Vec3& s_G, const Vec3& up_G, double elevation_mask_rad,
                 const EarthModel& earth, const PassPredictorParams& params) noexcept;
  // Forgets the search under way and the last result.
  void reset() noexcept;
  // Starts a search from a navigation fix at t_s (ignored while one is under way).
  void start(double t_s, const Vec3& r_G, const Vec3& v_G) noexcept;
  bool searching() const noexcept { return phase_ != Phase::kIdle; }
  // Advances the search under way by at most steps_per_cycle steps; returns the steps taken.
  std::uint32_t advance() noexcept;
  const PassPrediction& latest() const noexcept { return latest_; }
  // Calls to advance() one search over the horizon needs.
  std::uint32_t cycles_per_search() const noexcept;

 private:
  enum class Phase : std::uint8_t { kIdle, kWaitBelow, kWaitAos, kWaitLos };

  // sin(elevation) of position r_G over the station's horizon (−1 when r_G is on the station).
  double sin_elevation(const Vec3& r_G) const noexcept;
  void rk4(Vec3& r, Vec3& v) const noexcept;
  // The time in [t_a, t_a + step] where sin_elevation − sin_mask changes sign (f_a, f_b the
  // values at the ends), on the Hermite interpolant; r_at is the position there.
  double refine(const Vec3& r_a, const Vec3& v_a, const Vec3& r_b, const Vec3& v_b, double t_a,
                double f_a, Vec3& r_at) const noexcept;
  void finish() noexcept;

  Vec3 s_G_ = Vec3::Zero();
  Vec3 up_G_ = Vec3::UnitZ();
  double sin_mask_ = 0.0;
  EarthModel earth_{};
  PassPredictorParams p_{};

  Phase phase_ = Phase::kIdle;
  double t_s_ = 0.0;
  double t_end_s_ = 0.0;
  Vec3 r_G_ = Vec3::Zero();
  Vec3 v_G_ = Vec3::Zero();
  double f_ = 0.0;                    // sin_elevation − sin_mask at t_s_
  double f_prev_ = 0.0;               // at the step before (for the maximum's parabola)
  PassPrediction work_{};
  PassPrediction latest_{};
};

}  // namespace acs
