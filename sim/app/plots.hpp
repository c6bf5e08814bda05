// SPDX-License-Identifier: Apache-2.0
// Plots of a run's telemetry.csv through gnuplot (pngcairo), run as a child process on a
// script written into the output directory (plots.gp; its output goes to gnuplot.log).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace acs::sim::app {

enum class PsiScale { kBoth, kLinear, kLog };

struct PlotRequest {
  std::string out_dir;               // holds telemetry.csv; the PNGs are written here
  std::string scenario;              // for the titles
  double psi_threshold_deg = 0.1;    // drawn on the Ψ plot
  std::vector<double> t1_s;          // REORIENT terminal times (vertical markers)
  bool has_plan = false;             // a REORIENT is commanded: draw q̂_B and the tracking error
  double torque_limit_Nm = 0.0;      // actuator limit drawn on the torque plot (0: none)
  PsiScale psi_scale = PsiScale::kBoth;
  // A ground station: pass.png (Ψ and the elevation with the AOS/LOS marks on one figure).
  bool station = false;
  double elevation_mask_deg = 5.0;
  std::vector<std::pair<double, double>> passes;  // AOS, LOS (s; < 0: not in the run)
};

enum class PlotResult { kOk, kSkipped, kFailed };

// Writes psi.png (Ψ(t), the paper's Figures 2 and 4), rates.png (ω_B^BI, Figures 3 and 5),
// q_B.png (q_B and q̂_B), torque.png and, for a ground station, pass.png. kSkipped (with a warning in `message`) when gnuplot
// is not installed; kFailed when it ran and failed.
PlotResult make_plots(const PlotRequest& req, std::vector<std::string>& written,
                      std::string& message);

}  // namespace acs::sim::app
