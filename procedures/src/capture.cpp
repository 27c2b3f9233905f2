// Frames, their average, the rest frame and the gaps (capture.hpp).
#include "capture.hpp"

#include <cmath>

#include "spg/core/error.hpp"
#include "spg/vision/deflection.hpp"
#include "util.hpp"

namespace spg::procedures::detail {

using drivers::Driver;
using drivers::Frame;
using drivers::kNaN;
using drivers::Result;

vision::FrameMeasurement capture_one(Driver& driver, const vision::StereoPipeline& pipeline,
                                     double pressure_kpa, int64_t& stamp_ns,
                                     double& frame_pressure_kpa) {
  Result<Frame> f = driver.capture();
  if (!f.ok()) {
    throw Unavailable(f.status.reason,
                      "capture at " + kp(pressure_kpa) + " failed: " + f.status.detail);
  }
  stamp_ns = f.value.stamp_ns;
  frame_pressure_kpa = f.value.pressure_kpa;
  if (f.value.observation) {
    return pipeline.measure(*f.value.observation);
  }
  if (f.value.images) {
    return pipeline.measure(*f.value.images);
  }
  throw Unavailable("EMPTY_FRAME", "the driver returned a frame without images or pixels");
}

vision::FrameMeasurement average_valid(const vision::StereoPipeline& pipeline,
                                       const std::vector<vision::FrameMeasurement>& valid) {
  if (valid.size() == 1) {
    return valid.front();
  }
  vision::StereoObservation mean = valid.front().observation;
  const auto acc = [&](vision::Correspondence vision::StereoObservation::*c) {
    vision::Correspondence sum{{0, 0}, {0, 0}};
    for (const auto& m : valid) {
      const vision::Correspondence& x = m.observation.*c;
      sum.cam1.u += x.cam1.u, sum.cam1.v += x.cam1.v, sum.cam2.u += x.cam2.u;
      sum.cam2.v += x.cam2.v;
    }
    const double k = 1.0 / static_cast<double>(valid.size());
    mean.*c = {{sum.cam1.u * k, sum.cam1.v * k}, {sum.cam2.u * k, sum.cam2.v * k}};
  };
  acc(&vision::StereoObservation::left_tip);
  acc(&vision::StereoObservation::right_tip);
  bool edges = true;
  for (const auto& m : valid) {
    edges = edges && m.observation.has_edges;
  }
  mean.has_edges = edges;
  if (edges) {
    acc(&vision::StereoObservation::left_edge);
    acc(&vision::StereoObservation::right_edge);
  }
  mean.undistorted = true;  // the pipeline reports undistorted pixels
  return pipeline.measure(mean);
}

vision::FrameMeasurement capture_measure(Driver& driver, const vision::StereoPipeline& pipeline,
                                         int n, double pressure_kpa, int64_t& stamp_ns,
                                         double& frame_pressure_kpa) {
  std::vector<vision::FrameMeasurement> valid;
  vision::FrameMeasurement last;
  for (int i = 0; i < n; ++i) {
    last = capture_one(driver, pipeline, pressure_kpa, stamp_ns, frame_pressure_kpa);
    if (last.valid) {
      valid.push_back(last);
    }
  }
  return valid.empty() ? last : average_valid(pipeline, valid);
}

void rest_and_gaps(Motion& motion, const vision::StereoPipeline& pipeline, const SettleRule& rule,
                   int rest_frames, double object_width_mm, SweepResult& out) {
  Driver& driver = motion.device();
  settle_at(motion, 0.0, rule);
  int64_t stamp = 0;
  double frame_p = kNaN;
  out.rest = capture_measure(driver, pipeline, rest_frames, 0.0, stamp, frame_p);
  if (!out.rest.valid) {
    throw FailedPrecondition("REST_FRAME_INVALID", "the 0 kPa rest frame was rejected: " +
                                                       out.rest.reason + " " + out.rest.detail);
  }
  const vision::DeflectionEstimator estimator(out.rest);
  if (out.rest.has_object) {
    out.gaps = estimator.gaps(out.rest);
  }
  double width = object_width_mm;
  out.gap_source = "plan_width";
  if (!std::isfinite(width) && std::isfinite(driver.object_width_hint_mm())) {
    width = driver.object_width_hint_mm();
    out.gap_source = "driver_width";
  }
  if (std::isfinite(width)) {
    const double g = (out.rest.tip_distance_mm - width) / 2.0;
    out.input.left_gap_mm = out.input.right_gap_mm = g;
    out.input.object_width_mm = width;
  } else if (std::isfinite(out.gaps.left_gap_mm) && std::isfinite(out.gaps.right_gap_mm)) {
    out.gap_source = "edges";
    out.input.left_gap_mm = out.gaps.left_gap_mm;
    out.input.right_gap_mm = out.gaps.right_gap_mm;
    out.input.object_width_mm = out.gaps.object_width_mm;
  } else {
    throw FailedPrecondition(
        "GAP_UNKNOWN", "the rest frame shows no object edges (" + out.rest.object_reason + ": " +
                           out.rest.object_detail + ") and no object width is known");
  }
}

SweepSample measured_sample(SweepFrame& frame, const vision::DeflectionEstimator& estimator,
                            double pressure_kpa) {
  SweepSample sample;
  sample.pressure_kpa = pressure_kpa;
  frame.valid = frame.measurement.valid;
  frame.reason = frame.measurement.reason;
  frame.detail = frame.measurement.detail;
  if (frame.valid) {
    frame.deflection = estimator.measure(frame.measurement);
    sample.left_deflection_mm = frame.deflection.left_mm;
    sample.right_deflection_mm = frame.deflection.right_mm;
    sample.symmetric_deflection_mm = frame.deflection.symmetric_mm;
  } else {
    sample.valid = false;
    sample.reason = frame.reason;
  }
  return sample;
}

}  // namespace spg::procedures::detail
