#pragma once
// Private state of MockDriver, shared by its translation units.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <mutex>
#include <random>

#include "mock/physics.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/sim/renderer.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::drivers {

using MockClock = std::chrono::steady_clock;

inline double quantize(double v, double step) {
  return step > 0.0 ? std::round(v / step) * step : v;
}

struct MockDriver::Impl {
  MockConfig cfg;
  SpaModel model = default_srt_m3064_model();
  mock::SpaSide left_spa, right_spa;
  mock::ObjectLaw object;
  mock::ObjectDynamics dynamics;
  mock::ObjectState left_state, right_state;  ///< the object's history at each contact
  mock::SideGeometry geometry;
  vision::StereoCalibration calib = vision::study_calibration();  ///< the camera's truth
  vision::StereoCalibration pipeline_calib = calib;               ///< what calibration() gives
  sim::Scene base_scene = sim::study_scene(0.0);
  cv::Vec3d centre_mm, axis;  ///< midpoint of the rest tips, unit left -> right
  MockClock::time_point t0 = MockClock::now();

  mutable std::mutex m;
  std::mt19937_64 rng;
  double sim_s = 0.0;  ///< time the regulator state refers to
  double commanded = 0.0;
  double pressure = 0.0;  ///< true
  /// The regulator valve closes within this of the command; a leak then lets the pressure sag.
  static constexpr double kValveCloseKpa = 0.5;
  bool reached = false;  ///< pressure came within kValveCloseKpa of the command
  double reached_s = 0.0;
  bool camera_lost = false;
  bool stuck = false;
  double stuck_value = 0.0;
  double last_read = 0.0;
  double leak = 0.0;
  double leak_since_s = 0.0;
  double slow = 1.0;
  double rig_stall = kNaN;
  double rig_pos = kNaN;
  uint64_t frame_seed = 0;

  std::atomic<int64_t> stepped_ns{0};  ///< simulated time of the stepped clock
  double sim_now() const {
    if (cfg.clock == MockClockMode::kStepped) {
      return static_cast<double>(stepped_ns.load()) * 1e-9;
    }
    return std::chrono::duration<double>(MockClock::now() - t0).count() * cfg.time_scale;
  }
  double rest_distance() const {
    return object.present() ? cfg.object_width_mm + 2.0 * cfg.gap_mm : cfg.rest_tip_distance_mm;
  }
  double leak_target(double t) const {
    if (leak <= 0.0 || !reached) {
      return commanded;
    }
    const double since = std::max(reached_s, leak_since_s);
    return std::max(0.0, commanded - leak * std::max(0.0, t - since));
  }
  bool has_history() const {
    return object.present() && (dynamics.creep > 0.0 || dynamics.hysteresis > 0.0);
  }
  /// Integrates the regulator up to now (first order toward the command, sagging with a leak)
  /// and the object's history (creep, hysteresis) along with it.
  void advance() {
    const double now = sim_now();
    const double tau = cfg.pressure_tau_s * slow;
    // Sub-steps keep the leak's moving target and the object's creep accurate (20 ms against
    // time constants of 0.3 s and more; at most 4000 per call); otherwise one step is exact.
    const double span = now - sim_s;
    int steps = 1;
    if (leak > 0.0) steps = std::max(steps, static_cast<int>(span / 0.005));
    if (has_history()) steps = std::max(steps, std::min(4000, static_cast<int>(span / 0.02) + 1));
    const double dt = span / steps;
    for (int i = 0; i < steps && dt > 0.0; ++i) {
      const double t = sim_s + dt * (i + 1);
      const double target = leak_target(t);
      pressure = target + (pressure - target) * std::exp(-dt / tau);
      if (!reached && std::abs(pressure - commanded) <= kValveCloseKpa) {
        reached = true;
        reached_s = t;
      }
      if (has_history()) {
        const StepMemo& x = step_deformations();  // both sides first: a free object couples them
        mock::ObjectLaw::advance(left_state, x.deformation_mm[0], dt, dynamics);
        mock::ObjectLaw::advance(right_state, x.deformation_mm[1], dt, dynamics);
      }
    }
    sim_s = std::max(sim_s, now);
  }
  /// The last equilibrium of the two sides in advance(): the solve is a pure function of the
  /// pressure, the rig's position and the object's history (the rest is set by configure(),
  /// which clears it), so an unchanged input gives the stored result bit for bit. An idle
  /// gripper read at 1 kHz (telemetry) solved both sides on every read (issue 15).
  struct StepMemo {
    bool valid = false;
    uint64_t pressure = 0, blocked = 0;
    uint64_t history[4] = {0, 0, 0, 0};  ///< the inputs' bits: peak and lag, left then right
    double deformation_mm[2] = {0.0, 0.0};
  };
  StepMemo step_memo;
  static uint64_t bits(double v) {
    uint64_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  const StepMemo& step_deformations() {
    const double blocked = stage_blocks() ? rig_pos : kNaN;
    const uint64_t history[4] = {bits(left_state.peak_mm), bits(left_state.lag_mm),
                                 bits(right_state.peak_mm), bits(right_state.lag_mm)};
    StepMemo& memo = step_memo;
    if (memo.valid && memo.pressure == bits(pressure) && memo.blocked == bits(blocked) &&
        std::equal(std::begin(history), std::end(history), std::begin(memo.history))) {
      return memo;
    }
    const Sides x = sides(pressure, true);
    memo = {true,
            bits(pressure),
            bits(blocked),
            {history[0], history[1], history[2], history[3]},
            {x.left.deformation_mm, x.right.deformation_mm}};
    return memo;
  }
  double read_sensor() {
    if (stuck) {
      return stuck_value;
    }
    std::normal_distribution<double> noise(0.0, cfg.pressure_noise_kpa);
    last_read = quantize(pressure + (cfg.pressure_noise_kpa > 0 ? noise(rng) : 0.0),
                         cfg.pressure_resolution_kpa);
    return last_read;
  }
  bool rig_left() const { return cfg.rig_side == "left"; }
  /// The rig's stage holds one tip (configured and engaged).
  bool stage_blocks() const { return cfg.rig && std::isfinite(rig_pos); }
  struct Sides {
    MockSideTruth left, right;
    double object_shift_mm = 0.0;
  };
  /// Both sides' equilibrium at pressure p. with_history false: the object's static backbone
  /// (hand checks). A free object (object_free, no stage engaged) slides until the contact forces
  /// balance; otherwise each side meets the object held at the centre.
  Sides sides(double p, bool with_rig, bool with_history = true) const {
    const mock::ObjectState* ls = with_history ? &left_state : nullptr;
    const mock::ObjectState* rs = with_history ? &right_state : nullptr;
    Sides out;
    if (cfg.object_free && object.present() && !(with_rig && stage_blocks())) {
      const mock::FreeObjectTruth f =
          mock::solve_free_object(left_spa, right_spa, object, geometry, p, ls, rs, dynamics);
      out = {f.left, f.right, f.shift_mm};
    } else {
      const double blocked = with_rig && stage_blocks() ? rig_pos : kNaN;
      out.left = mock::solve_equilibrium(left_spa, object, geometry, p, rig_left() ? blocked : kNaN,
                                         ls, dynamics);
      out.right = mock::solve_equilibrium(right_spa, object, geometry, p,
                                          rig_left() ? kNaN : blocked, rs, dynamics);
    }
    place(out.left, true, out.object_shift_mm);
    place(out.right, false, out.object_shift_mm);
    return out;
  }
  /// Fills a side's stiffness and its tip and edge in camera 1's frame.
  void place(MockSideTruth& t, bool left, double shift_mm) const {
    t.stiffness_n_per_mm = t.touching ? object.stiffness_n_per_mm(t.deformation_mm) : 0.0;
    const double half = rest_distance() / 2.0;
    const double sign = left ? -1.0 : 1.0;
    t.tip_mm = centre_mm + axis * (sign * (half - t.deflection_mm));
    const double half_w = object.present() ? cfg.object_width_mm / 2.0 : 0.0;
    t.edge_mm = centre_mm + axis * (shift_mm + sign * (half_w - t.deformation_mm));
  }
  MockTruth truth_now() const {
    MockTruth t;
    t.sim_time_s = sim_s;
    t.commanded_kpa = commanded;
    t.true_pressure_kpa = pressure;
    t.object_width_mm = object.present() ? cfg.object_width_mm : kNaN;
    t.rest_tip_distance_mm = rest_distance();
    const Sides x = sides(pressure, true);
    t.left = x.left;
    t.right = x.right;
    t.object_shift_mm = x.object_shift_mm;
    t.tip_distance_mm = cv::norm(t.right.tip_mm - t.left.tip_mm);
    t.rig_position_mm = rig_pos;
    return t;
  }
  sim::Scene scene(const MockTruth& t) const {
    sim::Scene s = base_scene;
    s.left.position_mm = t.left.tip_mm;
    s.right.position_mm = t.right.tip_mm;
    s.object.present = object.present();
    s.object.width_mm = cfg.object_width_mm;
    s.object.centre_x_mm = centre_mm[0] + axis[0] * t.object_shift_mm;
    s.object.depth_mm = centre_mm[2];
    return s;
  }
};

}  // namespace spg::drivers
