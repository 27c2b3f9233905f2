#pragma once
// Private helpers of the sensing procedures (sweep.cpp, ramp.cpp): frames, their pixel average,
// the rest frame and the gaps.
#include <cstdint>
#include <vector>

#include "spg/drivers/driver.hpp"
#include "spg/procedures/motion.hpp"
#include "spg/procedures/settle.hpp"
#include "spg/procedures/sweep.hpp"
#include "spg/vision/deflection.hpp"
#include "spg/vision/pipeline.hpp"

namespace spg::procedures::detail {

/// One frame from the camera, measured by the pipeline. Throws Unavailable (the driver's reason)
/// when the capture fails; `pressure_kpa` names the pressure in the message.
vision::FrameMeasurement capture_one(drivers::Driver& driver,
                                     const vision::StereoPipeline& pipeline, double pressure_kpa,
                                     int64_t& stamp_ns, double& frame_pressure_kpa);

/// The pixel-by-pixel mean of valid measurements, measured again; one: itself. Not empty.
vision::FrameMeasurement average_valid(const vision::StereoPipeline& pipeline,
                                       const std::vector<vision::FrameMeasurement>& valid);

/// Captures n frames and measures them; several valid frames are averaged pixel by pixel; none
/// valid: the last frame's rejection.
vision::FrameMeasurement capture_measure(drivers::Driver& driver,
                                         const vision::StereoPipeline& pipeline, int n,
                                         double pressure_kpa, int64_t& stamp_ns,
                                         double& frame_pressure_kpa);

/// Takes the frame's measurement as measured: its validity and rejection, its deflection
/// against the rest frame when valid; returns the sensing sample at `pressure_kpa`.
SweepSample measured_sample(SweepFrame& frame, const vision::DeflectionEstimator& estimator,
                            double pressure_kpa);

/// Settles at 0 kPa, captures the (averaged) rest frame into out.rest and sets out.gaps,
/// out.gap_source and the input's gaps and width (plan width, else the driver's hint, else the
/// rest frame's edges). Throws FailedPrecondition "REST_FRAME_INVALID", "GAP_UNKNOWN".
void rest_and_gaps(Motion& motion, const vision::StereoPipeline& pipeline, const SettleRule& rule,
                   int rest_frames, double object_width_mm, SweepResult& out);

}  // namespace spg::procedures::detail
