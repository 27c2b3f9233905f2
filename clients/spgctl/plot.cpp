#include "plot.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "app.hpp"

extern char** environ;

namespace spg::ctl {
namespace {

std::ofstream open_out(const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw LocalError("cannot write " + path);
  out.precision(10);
  return out;
}

/// gnuplot string literal (single quotes, doubled to escape).
std::string quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// Writes "deformation force stiffness" rows; stiffness by central differences of the points.
void write_template(const std::string& path, const v1::StiffnessTemplate& t) {
  auto out = open_out(path);
  out << "# " << t.label() << ": deformation_mm force_n stiffness_n_per_mm\n";
  const int n = t.points_size();
  for (int i = 0; i < n; ++i) {
    const int lo = i > 0 ? i - 1 : i;
    const int hi = i + 1 < n ? i + 1 : i;
    const double dd = t.points(hi).deformation_mm() - t.points(lo).deformation_mm();
    const double k = dd > 0 ? (t.points(hi).force_n() - t.points(lo).force_n()) / dd : NAN;
    out << t.points(i).deformation_mm() << ' ' << t.points(i).force_n() << ' ';
    if (std::isfinite(k))
      out << k;
    else
      out << "NaN";
    out << '\n';
  }
}

void put(std::ostream& out, double v) {
  if (std::isfinite(v))
    out << v;
  else
    out << "NaN";
}

}  // namespace

std::string write_plot_files(const std::string& dir, const v1::StiffnessProfile& profile,
                             const v1::ListTemplatesResponse& templates, const std::string& png) {
  {
    auto out = open_out(dir + "/profile.dat");
    out << "# curve: deformation_mm force_n stiffness_n_per_mm stiffness_sigma_n_per_mm\n";
    for (const auto& c : profile.curve()) {
      put(out, c.deformation_mm());
      out << ' ';
      put(out, c.force_n());
      out << ' ';
      put(out, c.stiffness_n_per_mm());
      out << ' ';
      put(out, c.stiffness_sigma_n_per_mm());
      out << '\n';
    }
  }
  {
    auto out = open_out(dir + "/steps.dat");
    out << "# accepted steps: deformation_mm force_n force_ci95_n smoothed_stiffness sigma "
           "pressure_kpa\n";
    for (const auto& s : profile.steps()) {
      if (!s.accepted()) continue;
      put(out, s.deformation_mm());
      out << ' ';
      put(out, s.force_n());
      out << ' ';
      put(out, s.force_ci95_n());
      out << ' ';
      put(out, s.smoothed_stiffness_n_per_mm());
      out << ' ';
      put(out, s.stiffness_sigma_n_per_mm());
      out << ' ';
      put(out, s.pressure_kpa());
      out << '\n';
    }
  }
  std::ostringstream force_plot;
  std::ostringstream stiff_plot;
  for (int i = 0; i < templates.templates_size(); ++i) {
    const auto& t = templates.templates(i);
    const std::string file = dir + "/template_" + std::to_string(i) + ".dat";
    write_template(file, t);
    const std::string style = " with lines dt 2 lw 1.5 lc " + std::to_string(i + 2) + " title " +
                              quoted("template " + t.label());
    force_plot << quoted(file) << " using 1:2" << style << ", ";
    stiff_plot << quoted(file) << " using 1:3" << style << ", ";
  }
  const std::string label =
      profile.id() + (profile.classification().label().empty()
                          ? std::string()
                          : " (classified " + profile.classification().label() + ")");
  force_plot << quoted(dir + "/profile.dat") << " using 1:2 with lines lw 2 lc 1 title "
             << quoted("sensed curve") << ", " << quoted(dir + "/steps.dat")
             << " using 1:2:3 with yerrorbars pt 7 lc 1 title " << quoted("sensed steps (95 %)");
  stiff_plot << quoted(dir + "/profile.dat") << " using 1:3 with linespoints pt 6 lc 1 title "
             << quoted("sensed k_O (local)") << ", " << quoted(dir + "/steps.dat")
             << " using 1:4:5 with yerrorbars pt 7 lc 7 title "
             << quoted("sensed k_O (smoothed, 1 sigma)");

  // Show the sensed range with some of the templates beyond it (they reach far larger forces).
  double max_deformation = 0.0;
  for (const auto& c : profile.curve()) {
    if (std::isfinite(c.deformation_mm())) {
      max_deformation = std::max(max_deformation, c.deformation_mm());
    }
  }
  const double x_max = max_deformation > 0.0 ? 1.5 * max_deformation + 0.5 : 6.0;

  const std::string script = dir + "/plot.gp";
  auto out = open_out(script);
  out << "set terminal pngcairo size 1000,900 noenhanced font 'sans,10'\n"
      << "set output " << quoted(png) << "\n"
      << "set datafile missing 'NaN'\n"
      << "set grid\nset key top left\nset xrange [0:" << x_max << "]\n"
      << "set multiplot layout 2,1 title " << quoted("stiffness profile " + label) << "\n"
      << "set xlabel 'deformation delta_O (mm)'\nset ylabel 'force F_O (N)'\n"
      << "plot " << force_plot.str() << "\n"
      << "set ylabel 'stiffness k_O (N/mm)'\n"
      << "plot " << stiff_plot.str() << "\n"
      << "unset multiplot\n";
  return script;
}

void run_gnuplot(const std::string& gnuplot, const std::string& script, const std::string& dir) {
  const std::string err_file = dir + "/gnuplot.err";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string prog = gnuplot;
  std::string arg = script;
  char* argv[] = {prog.data(), arg.data(), nullptr};
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, prog.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw LocalError("cannot run " + gnuplot + " (is gnuplot installed?)");
  int status = 0;
  bool done = false;
  for (int i = 0; i < 3000 && !done; ++i) {  // at most 60 s
    done = ::waitpid(pid, &status, WNOHANG) == pid;
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!done) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    throw LocalError(gnuplot + " did not finish within 60 s");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(err_file);
    std::ostringstream text;
    text << in.rdbuf();
    throw LocalError(gnuplot + " failed:\n" + text.str());
  }
}

}  // namespace spg::ctl
