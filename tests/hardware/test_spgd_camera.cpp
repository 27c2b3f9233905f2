// spgd with driver.kind hardware, the pymodbus regulator simulator and the camera peer (an MJPEG
// stream whose frames follow the simulator's pressure through the mock's physics): the whole job
// through gRPC with the camera in the loop, asserted against the peer's ground truth (the tube it
// simulates), and a camera lost mid-sweep through the daemon, the supervisor and DDS.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "camera_cell.hpp"
#include "dds_common.hpp"
#include "spg/test/files.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;
using client::RpcError;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double median(std::vector<double> v) {
  if (v.empty()) {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

/// The truth of the frames rendered while the simulator's pressure was within `tol` of `p`
/// (a held sweep step: from its settling to the next command), as medians.
struct StepTruth {
  int frames = 0;
  double force_n = std::nan(""), deformation_mm = std::nan(""), stiffness = std::nan("");
};
StepTruth truth_at(const std::vector<PeerTruth>& rows, double p, double tol) {
  std::vector<double> f, d, k;
  for (const auto& r : rows) {
    if (std::abs(r.pressure_kpa - p) > tol || !r.touching) {
      continue;
    }
    f.push_back(r.mean_force());
    d.push_back(r.mean_deformation());
    k.push_back(r.mean_stiffness());
  }
  return {static_cast<int>(f.size()), median(f), median(d), median(k)};
}

/// The first frame the peer rendered after `after_ns` (waits for it, bounded).
PeerTruth truth_after(const CameraCell& cell, std::int64_t after_ns) {
  PeerTruth found;
  eventually(
      [&] {
        for (const auto& r : cell.truth()) {
          if (r.render_ns > after_ns) {
            found = r;
            return true;
          }
        }
        return false;
      },
      10s);
  return found;
}

v1::FitSPAModelRequest study_table() {
  v1::FitSPAModelRequest fit;
  fit.set_table_csv(read_data("spa_calibration_srt_m3064.csv"));
  fit.set_name("study table");
  fit.set_activate(true);
  return fit;
}

v1::SenseStiffnessRequest sweep_request() {
  v1::SenseStiffnessRequest r;
  for (double p : {0.0, 20.0, 40.0, 60.0, 80.0, 100.0}) {
    r.add_pressures_kpa(p);
  }
  r.set_hold_between_steps(true);  // step up directly: 5 settlings instead of 10
  r.set_name("camera peer");
  return r;
}

// Per-step bounds against the truth: twice the 95th percentiles of the per-step errors that the
// mock reaches for the medium tube with the same physics and renderer (docs/accuracy.md,
// "Sensing": force 0.026 N, deformation 0.084 mm, stiffness 0.224 N/mm); twice, because here the
// frames also went through JPEG and a network stream, and one step in twenty exceeds the
// percentile anyway. The medians over the steps must stay within the percentiles themselves.
constexpr double kForceP95 = 0.026, kDeformationP95 = 0.084, kStiffnessP95 = 0.224;

TEST(SpgdCamera, SensesAndGraspsTheTubeThePeerSimulates) {
  CameraCell cell("job");
  auto& c = cell.client();
  const auto info = c.get_info();
  EXPECT_EQ(info.driver_kind(), "hardware");
  EXPECT_TRUE(info.capabilities().camera());
  EXPECT_NE(info.driver_description().find("network http://127.0.0.1:"), std::string::npos)
      << info.driver_description();
  EXPECT_GT(c.fit_model(study_table()).model().lines_size(), 0);

  const auto profile = c.sense(sweep_request()).profile();
  const auto rows = cell.truth();
  ASSERT_FALSE(rows.empty()) << cell.peer_log();
  std::vector<double> ef, ed, ek;
  for (const auto& s : profile.steps()) {
    if (!s.accepted()) {
      continue;
    }
    const StepTruth t = truth_at(rows, s.pressure_kpa(), 0.5);
    ASSERT_GT(t.frames, 0) << "no touching frame at " << s.pressure_kpa() << " kPa";
    ef.push_back(std::abs(s.force_n() - t.force_n));
    ed.push_back(std::abs(s.deformation_mm() - t.deformation_mm));
    ek.push_back(std::abs(s.stiffness_n_per_mm() - t.stiffness));
    std::printf(
        "  %5.1f kPa: force %.4f / %.4f N, deformation %.3f / %.3f mm, stiffness %.3f / "
        "%.3f N/mm (sensed / true, %d frames)\n",
        s.pressure_kpa(), s.force_n(), t.force_n, s.deformation_mm(), t.deformation_mm,
        s.stiffness_n_per_mm(), t.stiffness, t.frames);
    EXPECT_LE(ef.back(), 2 * kForceP95) << s.pressure_kpa() << " kPa";
    EXPECT_LE(ed.back(), 2 * kDeformationP95) << s.pressure_kpa() << " kPa";
    EXPECT_LE(ek.back(), 2 * kStiffnessP95) << s.pressure_kpa() << " kPa";
  }
  ASSERT_GE(ef.size(), 3u) << "accepted steps:\n" << profile.DebugString();
  EXPECT_LE(median(ef), kForceP95);
  EXPECT_LE(median(ed), kDeformationP95);
  EXPECT_LE(median(ek), kStiffnessP95);
  EXPECT_EQ(profile.classification().label(), "medium") << profile.classification().DebugString();

  // A force the tube reaches in the sensed range: halfway between the lowest and highest accepted.
  double lo = 1e9, hi = -1e9;
  for (const auto& s : profile.steps()) {
    if (s.accepted()) {
      lo = std::min(lo, s.force_n()), hi = std::max(hi, s.force_n());
    }
  }
  const double target = (lo + hi) / 2.0;

  // Open loop: the planned pressure, held. The truth carries the sensing error at the planned
  // pressure and the profile's interpolation between steps.
  v1::GraspRequest open;
  open.set_target_force_n(target);
  const auto g = c.grasp(open);
  EXPECT_EQ(g.outcome(), v1::GRASP_OUTCOME_APPLIED);
  const PeerTruth held = truth_after(cell, steady_ns());
  EXPECT_TRUE(held.touching);
  EXPECT_NEAR(held.pressure_kpa, g.applied_pressure_kpa(), 0.5);
  std::printf("  open loop: target %.4f N, true %.4f N at %.2f kPa\n", target, held.mean_force(),
              held.pressure_kpa);
  EXPECT_NEAR(held.mean_force(), target, 2 * kForceP95);
  c.release();
  const PeerTruth released = truth_after(cell, steady_ns());
  EXPECT_FALSE(released.touching);
  EXPECT_LT(released.pressure_kpa, 1.0);

  // Closed loop: corrected from the measured deflection until the force is within tolerance.
  v1::GraspRequest closed = open;
  closed.set_closed_loop(true);
  const auto cl = c.grasp(closed);
  EXPECT_EQ(cl.outcome(), v1::GRASP_OUTCOME_CONVERGED) << cl.DebugString();
  const PeerTruth closed_truth = truth_after(cell, steady_ns());
  std::printf("  closed loop: target %.4f N, true %.4f N at %.2f kPa, %d iterations\n", target,
              closed_truth.mean_force(), closed_truth.pressure_kpa, cl.iterations_size());
  // docs/accuracy.md, "Closed-loop grasp": medium tube, force target, p95 0.0082 N; twice that
  // plus the loop's own 0.02 N tolerance (the mock's figures were with the same tolerance).
  EXPECT_NEAR(closed_truth.mean_force(), target, 2 * 0.0082 + 0.02);
  const auto rel = c.release();
  EXPECT_NEAR(rel.pressure_kpa(), 0.0, 1.0);
  EXPECT_TRUE(eventually([&] { return cell.sim_state().vent; }, 5s));
}

}  // namespace
}  // namespace spg::test
