#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "spg/sim/renderer.hpp"
#include "spg/vision/deflection.hpp"
#include "stats.hpp"

using namespace spg::vision;
using namespace spg::sim;
using spg::vision::test::max_of;
using spg::vision::test::median;

namespace {

struct SweepFigures {
  std::vector<double> tip_err_mm, side_err_mm, sym_err_mm;
  int rejected = 0;
  std::string reasons;
};

/// Render a sweep of deflections 0..10 mm (both tips toward each other), measure each frame from
/// its images, deflections against the measured rest frame (deflection 0).
SweepFigures sweep(const StereoCalibration& cal, const RenderOptions& o, uint64_t seed) {
  const StereoPipeline pipe(cal);
  SweepFigures fig;
  const FrameMeasurement rest = pipe.measure(render_stereo(cal, study_scene(0.0), o, seed).images);
  EXPECT_TRUE(rest.valid) << rest.reason << ": " << rest.detail;
  if (!rest.valid) return fig;
  const DeflectionEstimator est(rest);
  for (int k = 0; k <= 40; ++k) {
    const double d = 0.25 * k;
    const RenderedFrame f = render_stereo(cal, study_scene(d), o, seed + 1 + k);
    const FrameMeasurement m = pipe.measure(f.images);
    if (!m.valid) {
      ++fig.rejected;
      fig.reasons += "  deflection " + std::to_string(d) + ": " + m.reason + ": " + m.detail + "\n";
      EXPECT_TRUE(std::isnan(m.tip_distance_mm));  // a rejection never carries a number
      continue;
    }
    fig.tip_err_mm.push_back(cv::norm(m.left_tip_mm - f.truth.left_tip_mm));
    fig.tip_err_mm.push_back(cv::norm(m.right_tip_mm - f.truth.right_tip_mm));
    const SideDeflection s = est.measure(m);
    fig.side_err_mm.push_back(std::abs(s.left_mm - d));
    fig.side_err_mm.push_back(std::abs(s.right_mm - d));
    fig.sym_err_mm.push_back(std::abs(s.symmetric_mm - d));
  }
  return fig;
}

void print(const char* what, const SweepFigures& f) {
  std::printf("[figures] %s: %zu frames measured, rejected %d\n%s", what, f.sym_err_mm.size(),
              f.rejected, f.reasons.c_str());
  std::printf("[figures]   3D tip error: median %.4f mm, max %.4f mm\n", median(f.tip_err_mm),
              max_of(f.tip_err_mm));
  std::printf("[figures]   per-side deflection error: median %.4f mm, max %.4f mm\n",
              median(f.side_err_mm), max_of(f.side_err_mm));
  std::printf("[figures]   symmetric deflection error: median %.4f mm, max %.4f mm\n",
              median(f.sym_err_mm), max_of(f.sym_err_mm));
}

}  // namespace

TEST(PipelineImages, NoiseFreeSweepAtStudyGeometry) {
  const SweepFigures f = sweep(study_calibration(), RenderOptions{}, 1);
  print("rendered, no noise, 0..10 mm", f);
  EXPECT_EQ(f.rejected, 0);
  EXPECT_LE(median(f.tip_err_mm), 0.05);
  EXPECT_LE(median(f.side_err_mm), 0.02);
  EXPECT_LE(median(f.sym_err_mm), 0.02);
}

TEST(PipelineImages, NoiseFreeSweepWithDistortion) {
  const SweepFigures f = sweep(study_calibration_distorted(), RenderOptions{}, 1);
  print("rendered with lens distortion, no noise", f);
  EXPECT_EQ(f.rejected, 0);
  EXPECT_LE(median(f.tip_err_mm), 0.05);
  EXPECT_LE(median(f.side_err_mm), 0.02);
}

namespace {
/// Standard deviation of the detected left marker's camera-1 pixel over seeds (fixed scene).
double jitter_px(const RenderOptions& o) {
  const StereoCalibration cal = study_calibration();
  const StereoPipeline pipe(cal);
  std::vector<double> u, v;
  for (uint64_t seed = 100; seed < 125; ++seed) {
    const FrameMeasurement m = pipe.measure(render_stereo(cal, study_scene(2.0), o, seed).images);
    if (!m.valid) continue;
    u.push_back(m.observation.left_tip.cam1.u);
    v.push_back(m.observation.left_tip.cam1.v);
  }
  auto sd = [](const std::vector<double>& x) {
    const double mu = spg::vision::test::mean(x);
    double s = 0;
    for (double e : x) s += (e - mu) * (e - mu);
    return std::sqrt(s / static_cast<double>(x.size() - 1));
  };
  return std::hypot(sd(u), sd(v)) / std::sqrt(2.0);
}
}  // namespace

TEST(PipelineImages, NoisyBlurredSweep) {
  // A realistic level and a heavy one chosen to reach ~0.3 px of detection jitter.
  for (auto [noise, blur, max_rejected] : {std::tuple{12.0, 1.2, 0}, std::tuple{70.0, 1.5, 6}}) {
    RenderOptions o;
    o.blur_sigma = blur;
    o.noise_sigma = noise;
    const double j = jitter_px(o);
    std::printf(
        "[figures] noise sigma %.0f grey levels, blur sigma %.1f px: detection jitter "
        "%.3f px per coordinate (tip pixel)\n",
        o.noise_sigma, o.blur_sigma, j);
    const SweepFigures f = sweep(study_calibration(), o, 1000);
    print("rendered, noise + blur", f);
    EXPECT_LE(f.rejected, max_rejected);  // at 70 grey levels of noise a marker can be lost
    EXPECT_LE(median(f.side_err_mm), 0.05);
    EXPECT_LE(median(f.sym_err_mm), 0.05);
  }
}

TEST(PipelineImages, ObjectWidthFromImages) {
  const StereoCalibration cal = study_calibration();
  const StereoPipeline pipe(cal);
  for (double w : {18.0, 20.9, 21.24, 22.5}) {
    for (double noise : {0.0, 8.0}) {
      Scene s = study_scene(0.0);
      s.object.width_mm = w;
      RenderOptions o;
      o.noise_sigma = noise;
      o.blur_sigma = noise > 0 ? 1.0 : 0.0;
      const RenderedFrame f = render_stereo(cal, s, o, 5);
      const FrameMeasurement m = pipe.measure(f.images);
      ASSERT_TRUE(m.valid) << m.reason << ": " << m.detail;
      ASSERT_TRUE(m.has_object) << m.object_reason << ": " << m.object_detail;
      const GapEstimate g = DeflectionEstimator(m).gaps(m);
      const double gap_truth = 0.5 * (24.0 - w);
      std::printf(
          "[figures] object %.2f mm (noise %.0f): measured %.4f mm (err %+.4f), gap "
          "left %.4f right %.4f truth %.4f mm\n",
          w, noise, m.object_width_mm, m.object_width_mm - f.truth.object_width_mm, g.left_gap_mm,
          g.right_gap_mm, gap_truth);
      EXPECT_NEAR(m.object_width_mm, f.truth.object_width_mm, 0.1);
      EXPECT_NEAR(g.left_gap_mm, gap_truth, 0.1);
      EXPECT_NEAR(g.right_gap_mm, gap_truth, 0.1);
    }
  }
}

TEST(PipelineImages, ImagesAndObservationsGiveTheSameResult) {
  const StereoCalibration cal = study_calibration_distorted();
  const StereoPipeline pipe(cal);
  const RenderedFrame f = render_stereo(cal, study_scene(3.0));
  const FrameMeasurement a = pipe.measure(f.images), b = pipe.measure(f.truth.observation);
  ASSERT_TRUE(a.valid && b.valid) << a.detail << b.detail;
  EXPECT_LT(cv::norm(a.left_tip_mm - b.left_tip_mm), 0.05);
  EXPECT_LT(cv::norm(a.right_tip_mm - b.right_tip_mm), 0.05);
  EXPECT_NEAR(a.tip_distance_mm, b.tip_distance_mm, 0.02);
}

TEST(PipelineImages, OccludedMissingAndAmbiguousTipsAreRejected) {
  const StereoCalibration cal = study_calibration();
  const StereoPipeline pipe(cal);
  RenderOptions o;
  o.occlude_beyond_mm = 2.0;
  const RenderedFrame occ = render_stereo(cal, study_scene(5.0), o);  // 3.5 mm into the object
  ASSERT_TRUE(occ.truth.tip_occluded[0]);
  FrameMeasurement m = pipe.measure(occ.images);
  EXPECT_FALSE(m.valid);
  EXPECT_TRUE(m.reason == kTipNotFound || m.reason == kTipOccluded) << m.reason;
  EXPECT_TRUE(std::isnan(m.tip_distance_mm));
  std::printf("[figures] occluded tip: %s: %s\n", m.reason.c_str(), m.detail.c_str());
  // Not yet occluded at 3 mm (1.5 mm in): still measured.
  EXPECT_TRUE(pipe.measure(render_stereo(cal, study_scene(3.0), o).images).valid);

  Scene s = study_scene(0.0);
  s.right.marker.id = 7;  // not the right tip's id
  m = pipe.measure(render_stereo(cal, s).images);
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.reason, kTipNotFound);
  EXPECT_NE(m.detail.find("right"), std::string::npos) << m.detail;

  s.right.marker.id = 0;  // the left id twice
  m = pipe.measure(render_stereo(cal, s).images);
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.reason, kTipAmbiguous) << m.detail;

  StereoImages bad = render_stereo(cal, study_scene(0.0)).images;
  bad.cam2 = cv::Mat(100, 100, CV_8UC3, cv::Scalar::all(0));
  m = pipe.measure(bad);
  EXPECT_EQ(m.reason, kBadImage);
}

// However little of the marker the object covers, the frame is either rejected or right.
TEST(PipelineImages, PartlyCoveredMarkerIsRejectedOrRightNeverWrong) {
  const StereoCalibration cal = study_calibration();
  const StereoPipeline pipe(cal);
  int rejected = 0, accurate = 0;
  for (double fraction = 0.02; fraction <= 0.5; fraction += 0.02) {
    RenderOptions o;
    o.occlude_beyond_mm = 0.5;
    o.occluded_fraction = fraction;  // of the 13 mm plate; its white margin is 1.5 mm = 0.115
    const RenderedFrame f = render_stereo(cal, study_scene(3.0), o);
    const FrameMeasurement m = pipe.measure(f.images);
    const double err = m.valid ? cv::norm(m.left_tip_mm - f.truth.left_tip_mm) : NAN;
    std::printf("[figures] covered %.0f%% of the plate (%.2f mm): %s %s %s\n", 100 * fraction,
                13.0 * fraction, m.valid ? "measured, tip error" : "rejected",
                m.valid ? std::to_string(err).c_str() : m.reason.c_str(), m.detail.c_str());
    if (m.valid) {
      EXPECT_LT(err, 0.05) << "covered " << fraction;
      ++accurate;
    } else {
      EXPECT_TRUE(m.reason == kTipOccluded || m.reason == kTipNotFound) << m.reason;
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 10);  // most coverages hide part of the marker itself
}

TEST(PipelineImages, LowContrastObjectGivesNoWidthButValidTips) {
  const StereoCalibration cal = study_calibration();
  Scene s = study_scene(0.0);
  s.object.colour_bgr = cv::Vec3b(172, 168, 162);  // almost the background
  const FrameMeasurement m = StereoPipeline(cal).measure(render_stereo(cal, s).images);
  EXPECT_TRUE(m.valid) << m.detail;
  EXPECT_FALSE(m.has_object);
  EXPECT_EQ(m.object_reason, kEdgeNotFound);
  EXPECT_TRUE(std::isnan(m.object_width_mm));
}

TEST(PipelineImages, GreyImagesAreMeasuredAsTheirBgrConversion) {
  // A grey camera's frame gives what the same frame converted to BGR gives: tips, edges, width.
  const StereoCalibration cal = study_calibration_distorted();
  RenderOptions o;
  o.noise_sigma = 8;
  o.blur_sigma = 1.0;
  for (bool track : {false, true}) {
    PipelineOptions po;
    po.track_markers = track;
    const StereoPipeline grey_pipe(cal, po), bgr_pipe(cal, po);
    for (int k = 0; k < 3; ++k) {
      const RenderedFrame f = render_stereo(cal, study_scene(0.5 * k), o, 40 + k);
      StereoImages grey, bgr;
      cv::cvtColor(f.images.cam1, grey.cam1, cv::COLOR_BGR2GRAY);
      cv::cvtColor(f.images.cam2, grey.cam2, cv::COLOR_BGR2GRAY);
      cv::cvtColor(grey.cam1, bgr.cam1, cv::COLOR_GRAY2BGR);
      cv::cvtColor(grey.cam2, bgr.cam2, cv::COLOR_GRAY2BGR);
      const FrameMeasurement a = grey_pipe.measure(grey), b = bgr_pipe.measure(bgr);
      ASSERT_TRUE(a.valid && b.valid) << a.detail << " / " << b.detail;
      ASSERT_TRUE(a.has_object && b.has_object) << a.object_detail << " / " << b.object_detail;
      EXPECT_EQ(a.left_tip_mm, b.left_tip_mm);
      EXPECT_EQ(a.right_tip_mm, b.right_tip_mm);
      EXPECT_EQ(a.left_edge_mm, b.left_edge_mm);
      EXPECT_EQ(a.right_edge_mm, b.right_edge_mm);
      EXPECT_EQ(a.object_width_mm, b.object_width_mm);
      EXPECT_NEAR(a.object_width_mm, f.truth.object_width_mm, 0.2);
    }
  }
}

TEST(PipelineImages, ConcurrentFramesOnOnePipelineGiveTheFullFrameTips) {
  // Two threads measure through one tracked pipeline (one hands camera 2 to the pipeline's
  // worker while the other finds it busy and searches both itself; the hints interleave): each
  // frame's tips are those of the full-frame search.
  const StereoCalibration cal = study_calibration();
  PipelineOptions full_o;
  full_o.track_markers = false;
  const StereoPipeline tracked(cal), full(cal, full_o);
  RenderOptions o;
  o.noise_sigma = 8;
  o.blur_sigma = 1.0;
  std::vector<RenderedFrame> frames;
  for (int k = 0; k < 6; ++k) frames.push_back(render_stereo(cal, study_scene(0.5 * k), o, 60 + k));
  std::vector<FrameMeasurement> expected;
  for (const auto& f : frames) expected.push_back(full.measure(f.images));
  std::vector<FrameMeasurement> got[2];
  std::thread other([&] {
    for (int r = 0; r < 3; ++r)
      for (const auto& f : frames) got[1].push_back(tracked.measure(f.images));
  });
  for (int r = 0; r < 3; ++r)
    for (auto f = frames.rbegin(); f != frames.rend(); ++f)
      got[0].push_back(tracked.measure(f->images));
  other.join();
  for (int t = 0; t < 2; ++t) {
    ASSERT_EQ(got[t].size(), 3 * frames.size());
    for (std::size_t i = 0; i < got[t].size(); ++i) {
      const std::size_t k = t == 1 ? i % frames.size() : frames.size() - 1 - i % frames.size();
      ASSERT_TRUE(expected[k].valid && got[t][i].valid) << got[t][i].detail;
      EXPECT_EQ(got[t][i].left_tip_mm, expected[k].left_tip_mm) << "thread " << t << " frame " << k;
      EXPECT_EQ(got[t][i].right_tip_mm, expected[k].right_tip_mm)
          << "thread " << t << " frame " << k;
      EXPECT_EQ(got[t][i].has_object, expected[k].has_object);
      if (expected[k].has_object) {
        EXPECT_EQ(got[t][i].object_width_mm, expected[k].object_width_mm);
      }
    }
  }
}
