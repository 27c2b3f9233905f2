#pragma once
// The `plot` subcommand's work: data files and a gnuplot script for a profile's force and
// stiffness over deformation with the templates overlaid, rendered to PNG by gnuplot.
#include <string>

#include "spg/v1/gripper.pb.h"

namespace spg::ctl {

/// Writes profile.dat, steps.dat, template_<i>.dat and plot.gp into `dir`; returns the script path.
std::string write_plot_files(const std::string& dir, const v1::StiffnessProfile& profile,
                             const v1::ListTemplatesResponse& templates, const std::string& png);

/// Runs `gnuplot script` (bounded wait); throws LocalError with gnuplot's stderr on failure.
void run_gnuplot(const std::string& gnuplot, const std::string& script, const std::string& dir);

}  // namespace spg::ctl
