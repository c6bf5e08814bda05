// SPDX-License-Identifier: Apache-2.0
#include "plots.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "outputs.hpp"

namespace acs::sim::app {

namespace {

// Column names in the script are written @name@ and replaced by their 1-based numbers here:
// gnuplot is about three times faster with column numbers than with columnhead names. An @
// that does not start a known @name@ (enhanced text uses @) is kept.
std::string resolve_columns(const std::string& script) {
  std::vector<std::string> cols;
  std::stringstream hs(telemetry_header());
  for (std::string c; std::getline(hs, c, ',');) {
    cols.push_back(c);
  }
  std::string out;
  std::size_t i = 0;
  while (i < script.size()) {
    if (script[i] == '@') {
      const std::size_t j = script.find('@', i + 1);
      if (j != std::string::npos) {
        const std::string name = script.substr(i + 1, j - i - 1);
        const auto it = std::find(cols.begin(), cols.end(), name);
        if (it != cols.end()) {
          out += std::to_string(it - cols.begin() + 1);
          i = j + 1;
          continue;
        }
      }
    }
    out += script[i++];
  }
  return out;
}

// Enhanced-text safe: the scenario name may hold '_' (a subscript in enhanced mode).
std::string plain(const std::string& s) {
  std::string q;
  for (char c : s) {
    if (c == '_' || c == '^' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}') {
      q += '\\';  // enhanced text: \_ is a literal _ (single-quoted gnuplot string)
    }
    q += c;
  }
  return q;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

bool on_path(const char* exe) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) {
    return false;
  }
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + exe;
    if (::access(p.c_str(), X_OK) == 0) {
      return true;
    }
  }
  return false;
}

std::string script(const PlotRequest& r) {
  std::ostringstream s;
  const std::string name = plain(r.scenario);
  s << "# Written by acs_sim: plots of telemetry.csv (run: cd <this directory> && gnuplot "
       "plots.gp)\n"
       "set encoding utf8\n"
       "set terminal pngcairo size 1200,800 enhanced font 'DejaVu Sans,12' linewidth 1.5\n"
       "set datafile separator ','\n"
       "set datafile columnheaders\n"
       "set grid lc rgb '#d0d0d0'\n"
       "set key inside right top box opaque samplen 3 spacing 1.3\n"
       "set lmargin 12\nset rmargin 4\n"
       "set autoscale xfix\n"
       "set xlabel 't (s)'\n"
       "set style line 1 lc rgb '#1f77b4' lw 2\n"
       "set style line 2 lc rgb '#d62728' lw 2\n"
       "set style line 3 lc rgb '#2ca02c' lw 2\n"
       "set style line 11 lc rgb '#1f77b4' lw 2 dt (6,4)\n"
       "set style line 12 lc rgb '#d62728' lw 2 dt (6,4)\n"
       "set style line 13 lc rgb '#2ca02c' lw 2 dt (6,4)\n"
       "set style line 20 lc rgb '#555555' lw 1.5 dt (3,3)\n"
       "f = 'telemetry.csv'\n";
  // Terminal-time markers.
  std::string t1_marks;
  for (double t1 : r.t1_s) {
    t1_marks += "set arrow from " + num(t1) + ", graph 0 to " + num(t1) +
                ", graph 1 nohead lc rgb '#7f7f7f' dt (8,4) lw 1.5\n"
                "set label 't_1' at " + num(t1) + ", graph 0.95 offset 0.5,0 tc rgb '#555555'\n";
  }
  const std::string thr = num(r.psi_threshold_deg);

  // Ψ(t).
  s << "\nset output 'psi.png'\n" << t1_marks;
  const std::string psi_title = "set title '" + name + ": pointing error Ψ(t) = ∠(q_B, goal) (eq. 60)'\n";
  const std::string lin =
      "set ylabel 'Ψ (deg)'\nunset logscale y\nset format y '%g'\n"
      "plot f using @t_s@:@psi_deg@ with lines ls 1 title 'Ψ'\n";
  const std::string log =
      std::string("set ylabel 'Ψ (deg), log scale'\nset logscale y\nset format y '10^{%L}'\n")
      + "plot f using @t_s@:@psi_deg@ with lines ls 1 title 'Ψ', \\\n" +
      (r.has_plan ? std::string("     f using @t_s@:@qhat_err_deg@ with lines ls 2 title '∠(q_B, q̂_B): "
                    "tracking error', \\\n")
                  : std::string()) +
      "     " + thr + " with lines ls 20 title sprintf('threshold %g°', " + thr + ")\n";
  switch (r.psi_scale) {
    case PsiScale::kLinear: s << psi_title << lin; break;
    case PsiScale::kLog: s << psi_title << log; break;
    case PsiScale::kBoth:
      s << "set multiplot layout 2,1 title '" << name
        << ": pointing error Ψ(t) = ∠(q_B, goal) (eq. 60)'\n"
        << lin << log << "unset multiplot\n";
      break;
  }
  s << "unset logscale y\nset format y '%g'\nunset title\n";

  // Angular rates.
  s << "\nset output 'rates.png'\n"
       "set title '" << name << ": angular rate ω@_B^{BI} (truth)'\n"
       "set ylabel 'ω (mrad/s)'\n"
       "plot f using @t_s@:(1e3*$@omega_BI_B_x@) with lines ls 1 title 'ω_x', \\\n"
       "     f using @t_s@:(1e3*$@omega_BI_B_y@) with lines ls 2 title 'ω_y', \\\n"
       "     f using @t_s@:(1e3*$@omega_BI_B_z@) with lines ls 3 title 'ω_z'\n";

  // Target direction and plan.
  s << "\nset output 'q_B.png'\n"
       "set title '" << name
    << (r.has_plan ? ": target direction q_B (truth, solid) and planned q̂_B (dashed)'\n"
                   : ": target direction q_B in body axes (truth)'\n")
    << "set ylabel 'component (unit vector in B)'\n"
       "set yrange [-1.05:1.05]\n"
    << t1_marks
    << "plot f using @t_s@:@q_B_x@ with lines ls 1 title 'q_{B,x}', \\\n"
       "     f using @t_s@:@q_B_y@ with lines ls 2 title 'q_{B,y}', \\\n"
       "     f using @t_s@:@q_B_z@ with lines ls 3 title 'q_{B,z}'";
  if (r.has_plan) {
    s << ", \\\n"
         "     f using @t_s@:@qhat_B_x@ with lines ls 11 title 'q̂_{B,x}', \\\n"
         "     f using @t_s@:@qhat_B_y@ with lines ls 12 title 'q̂_{B,y}', \\\n"
         "     f using @t_s@:@qhat_B_z@ with lines ls 13 title 'q̂_{B,z}'";
  }
  s << "\nset autoscale y\nunset arrow\nunset label\n";

  // Torque.
  s << "\nset output 'torque.png'\n"
       "set title '" << name << ": control torque M_u, applied (solid) and commanded (dashed)'\n"
       "set ylabel 'torque (mN·m)'\n"
       "plot f using @t_s@:(1e3*$@torque_B_x@) with lines ls 1 title 'M_x', \\\n"
       "     f using @t_s@:(1e3*$@torque_B_y@) with lines ls 2 title 'M_y', \\\n"
       "     f using @t_s@:(1e3*$@torque_B_z@) with lines ls 3 title 'M_z', \\\n"
       "     f using @t_s@:(1e3*$@torque_cmd_B_x@) with lines ls 11 title 'cmd_x', \\\n"
       "     f using @t_s@:(1e3*$@torque_cmd_B_y@) with lines ls 12 title 'cmd_y', \\\n"
       "     f using @t_s@:(1e3*$@torque_cmd_B_z@) with lines ls 13 title 'cmd_z'";
  if (r.torque_limit_Nm > 0.0) {
    const std::string l = num(1e3 * r.torque_limit_Nm);
    s << ", \\\n     " << l << " with lines ls 20 title 'actuator limit', -" << l
      << " with lines ls 20 notitle";
  }
  s << "\nunset arrow\nunset label\n";

  // A ground station: Ψ (log scale, left) and the elevation (right) with the AOS/LOS marks.
  if (r.station) {
    std::string marks;
    for (const auto& [aos, los] : r.passes) {
      if (aos >= 0.0) {
        marks += "set arrow from " + num(aos) + ", graph 0 to " + num(aos) +
                 ", graph 1 nohead lc rgb '#2ca02c' dt (8,4) lw 1.5\n"
                 "set label 'AOS' at " + num(aos) + ", graph 0.95 offset 0.5,0 tc rgb '#2ca02c'\n";
      }
      if (los >= 0.0) {
        marks += "set arrow from " + num(los) + ", graph 0 to " + num(los) +
                 ", graph 1 nohead lc rgb '#9467bd' dt (8,4) lw 1.5\n"
                 "set label 'LOS' at " + num(los) + ", graph 0.95 offset 0.5,0 tc rgb '#9467bd'\n";
      }
    }
    const std::string mask = num(r.elevation_mask_deg);
    s << "\nset output 'pass.png'\n"
      << marks
      << "set title '" << name << ": pointing error Ψ and the elevation of the station'\n"
         "set key inside left bottom box opaque\n"
         "set ylabel 'Ψ (deg), log scale'\nset logscale y\nset format y '10^{%L}'\n"
         "set y2label 'elevation (deg)'\nset y2range [-90:90]\nset y2tics 30\nset ytics nomirror\n"
         "plot f using @t_s@:@psi_deg@ with lines ls 1 title 'Ψ', \\\n"
         "     " << thr << " with lines ls 20 title sprintf('requirement %g°', " << thr << "), \\\n"
         "     f using @t_s@:@elevation_deg@ axes x1y2 with lines ls 2 title 'elevation', \\\n"
         "     " << mask << " axes x1y2 with lines ls 13 title sprintf('mask %g°', " << mask << ")\n"
         "unset logscale y\nset format y '%g'\nunset y2label\nunset y2tics\nset ytics mirror\n"
         "unset arrow\nunset label\n";
  }
  s << "\nset output\n";
  return s.str();
}

}  // namespace

PlotResult make_plots(const PlotRequest& req, std::vector<std::string>& written,
                      std::string& message) {
  if (!on_path("gnuplot")) {
    message = "gnuplot not found on PATH: plots skipped (apt-get install gnuplot-nox)";
    return PlotResult::kSkipped;
  }
  const std::string gp = req.out_dir + "/plots.gp";
  {
    std::ofstream f(gp, std::ios::binary | std::ios::trunc);
    f << resolve_columns(script(req));
    if (!f) {
      message = gp + ": cannot write";
      return PlotResult::kFailed;
    }
  }
  const std::string log_path = req.out_dir + "/gnuplot.log";
  const pid_t pid = ::fork();
  if (pid < 0) {
    message = std::string("fork: ") + std::strerror(errno);
    return PlotResult::kFailed;
  }
  if (pid == 0) {
    // Child: run in the output directory, output to gnuplot.log.
    if (::chdir(req.out_dir.c_str()) != 0) {
      ::_exit(126);
    }
    const int fd = ::open("gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) {
      ::dup2(null_in, STDIN_FILENO);
      ::close(null_in);
    }
    char arg0[] = "gnuplot";
    char arg1[] = "plots.gp";
    char* argv[] = {arg0, arg1, nullptr};
    ::execvp("gnuplot", argv);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      message = std::string("waitpid: ") + std::strerror(errno);
      return PlotResult::kFailed;
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    message = "gnuplot could not be started: plots skipped";
    return PlotResult::kSkipped;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream lf(log_path);
    std::ostringstream ls;
    ls << lf.rdbuf();
    message = "gnuplot failed (" +
              (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                 : std::string("killed by a signal")) +
              "); see " + log_path + ":\n" + ls.str();
    return PlotResult::kFailed;
  }
  std::vector<std::string> expected = {"psi.png", "rates.png", "q_B.png", "torque.png"};
  if (req.station) {
    expected.push_back("pass.png");
  }
  for (const std::string& png : expected) {
    const std::string p = req.out_dir + "/" + png;
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0 || st.st_size == 0) {
      message = p + ": gnuplot wrote no image; see " + log_path;
      return PlotResult::kFailed;
    }
    written.push_back(p);
  }
  return PlotResult::kOk;
}

}  // namespace acs::sim::app
