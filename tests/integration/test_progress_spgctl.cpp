// spgctl follows long operations on the mock: plain progress lines on stderr when not a terminal
// (or --progress lines), the bar with --progress bar, the result on stdout as before.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "daemon.hpp"
#include "spg/v1/gripper.pb.h"
#include "spgctl_runner.hpp"

namespace spg::test {
namespace {

struct Line {
  std::string operation, phase;
  unsigned step = 0, steps = 0;
  double kpa = 0.0;
};

/// The progress lines of stderr ("<Operation> op-N step k/n <phase> <p> kPa ...").
std::vector<Line> progress_lines(const std::string& err) {
  static const std::regex re(R"(^(\w+) op-\d+ step (\d+)/(\d+) (\w+) ([0-9.]+) kPa.*$)");
  std::vector<Line> out;
  std::istringstream in(err);
  std::string text;
  std::smatch m;
  while (std::getline(in, text)) {
    if (!std::regex_match(text, m, re)) continue;
    out.push_back({m[1], m[4], static_cast<unsigned>(std::stoul(m[2])),
                   static_cast<unsigned>(std::stoul(m[3])), std::stod(m[5])});
  }
  return out;
}

std::vector<Line> with_phase(const std::vector<Line>& lines, const std::string& phase) {
  std::vector<Line> out;
  for (const auto& l : lines)
    if (l.phase == phase) out.push_back(l);
  return out;
}

TEST(ProgressSpgctl, SenseGraspAndRigShowEachStep) {
  TempDir dir("spg-ctl-progress");
  const auto options = DaemonOptions::for_object("medium");
  Daemon daemon(dir.path(), options);
  const Spgctl ctl(daemon.address(), dir.path());

  // Not a terminal: plain lines by default; stdout has the usual table.
  const auto sensed = ctl.run({"sense", "--pressures", "0,25,50,75,100"}, false);
  ASSERT_EQ(sensed.exit_code, 0) << sensed.err;
  EXPECT_NE(sensed.out.find("classification"), std::string::npos) << sensed.out;
  const auto lines = progress_lines(sensed.err);
  const auto measured = with_phase(lines, "measured");
  ASSERT_EQ(measured.size(), 5u) << sensed.err;
  for (unsigned k = 0; k < 5; ++k) {
    EXPECT_EQ(measured[k].operation, "SenseStiffness");
    EXPECT_EQ(measured[k].step, k + 1);
    EXPECT_EQ(measured[k].steps, 5u);
    EXPECT_DOUBLE_EQ(measured[k].kpa, 25.0 * k);
  }
  EXPECT_EQ(lines.back().phase, "done");

  // Closed loop with --json and explicit lines: one line per iteration of the JSON result.
  const auto grasp = ctl.run({"--progress", "lines", "grasp", "--force", "0.5", "--closed-loop"});
  ASSERT_EQ(grasp.exit_code, 0) << grasp.err;
  spg::v1::GraspResponse r;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(grasp.out, &r).ok()) << grasp.out;
  const auto iterations = progress_lines(grasp.err);
  ASSERT_EQ(iterations.size(), static_cast<size_t>(r.iterations_size())) << grasp.err;
  for (int i = 0; i < r.iterations_size(); ++i) {
    EXPECT_EQ(iterations[i].operation, "Grasp");
    EXPECT_EQ(iterations[i].step, static_cast<unsigned>(i + 1));
    EXPECT_NEAR(iterations[i].kpa, r.iterations(i).applied_pressure_kpa(), 0.05);
  }
  // --json alone: stderr stays empty on success (auto is none with --json).
  ASSERT_EQ(ctl.run({"release"}).exit_code, 0);
  const auto quiet = ctl.run({"grasp", "--force", "0.5", "--closed-loop"});
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
  ASSERT_EQ(ctl.run({"release"}).exit_code, 0);

  // The rig (no object in the gripper), point by point: 3 deflections x 2 pressures; the bar
  // on request.
  TempDir rig_dir("spg-ctl-progress-rig");
  Daemon rig_daemon(rig_dir.path(), DaemonOptions::for_object("none"));
  const auto rig = Spgctl(rig_daemon.address(), rig_dir.path())
                       .run({"--progress", "bar", "fit-model", "--rig", "--deflections", "0", "2",
                             "1", "--pressures", "50", "100", "50"},
                            false);
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  EXPECT_NE(rig.err.find("] 6/6 FitSPAModel rig_point"), std::string::npos) << rig.err;
  EXPECT_NE(rig.err.find("] 1/6 FitSPAModel rig_point"), std::string::npos) << rig.err;
  EXPECT_EQ(rig.err.substr(rig.err.size() - 4), "\r\033[K") << "the bar's line is cleared";
  EXPECT_EQ(rig.err.find('\n'), std::string::npos) << rig.err;
}

}  // namespace
}  // namespace spg::test
