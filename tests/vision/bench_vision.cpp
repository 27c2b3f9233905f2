// Vision benchmarks: detection + triangulation of one stereo frame (2 x 1280x720) against the
// camera's 33 ms frame period (issue 15: <= 3 ms per stereo frame), and the renderer used by the
// mock. Before the timings, the tracked path (markers searched around the previous frame's, the
// cameras in parallel) is compared with the full-frame path on the same frames of a sweep: the
// same tips within 0.01 px, or the program fails (an accuracy check, not a timed one).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core/utility.hpp>
#include <vector>

#include "spg/sim/renderer.hpp"
#include "spg/vision/pipeline.hpp"

using namespace spg::vision;
using namespace spg::sim;

namespace {

void one_thread() { cv::setNumThreads(0); }  // OpenCV's own pool off: one core

void BM_MeasureStereoImages(benchmark::State& st) {
  one_thread();
  PipelineOptions o;
  o.detection_downscale = static_cast<int>(st.range(0));
  o.find_edges = st.range(1) != 0;
  const StereoCalibration cal = study_calibration();
  const StereoPipeline pipe(cal, o);
  RenderOptions ro;
  ro.noise_sigma = 12;
  ro.blur_sigma = 1.2;
  const RenderedFrame f = render_stereo(cal, study_scene(2.0), ro, 1);
  for (auto _ : st) {
    FrameMeasurement m = pipe.measure(f.images);
    if (!m.valid) st.SkipWithError(m.detail.c_str());
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_MeasureStereoImages)
    ->ArgNames({"downscale", "edges"})
    ->Args({2, 1})
    ->Args({2, 0})
    ->Args({1, 1})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

/// A sweep's frames: the tips deflecting 0 .. 3 mm in 0.25 mm steps (noisy, blurred).
std::vector<RenderedFrame> sweep_frames(const StereoCalibration& cal) {
  RenderOptions ro;
  ro.noise_sigma = 12;
  ro.blur_sigma = 1.2;
  std::vector<RenderedFrame> frames;
  for (int k = 0; k <= 12; ++k) frames.push_back(render_stereo(cal, study_scene(0.25 * k), ro, k));
  return frames;
}

/// Per stereo frame over a sweep, full-frame search (track 0) or tracked (track 1).
void BM_MeasureSweep(benchmark::State& st) {
  one_thread();
  PipelineOptions o;
  o.track_markers = st.range(0) != 0;
  const StereoCalibration cal = study_calibration();
  const StereoPipeline pipe(cal, o);
  const std::vector<RenderedFrame> frames = sweep_frames(cal);
  std::size_t i = 0;
  for (auto _ : st) {
    FrameMeasurement m = pipe.measure(frames[i++ % frames.size()].images);
    if (!m.valid) st.SkipWithError(m.detail.c_str());
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_MeasureSweep)
    ->ArgNames({"track"})
    ->Arg(0)
    ->Arg(1)
    ->MeasureProcessCPUTime()  // the tracked path searches camera 2 on a second thread
    ->Unit(benchmark::kMillisecond);

double max_pixel_difference(const FrameMeasurement& a, const FrameMeasurement& b) {
  double d = 0;
  for (const auto& [p, q] : {std::pair{&a.observation.left_tip, &b.observation.left_tip},
                             std::pair{&a.observation.right_tip, &b.observation.right_tip}}) {
    for (const auto& [x, y] : {std::pair{&p->cam1, &q->cam1}, std::pair{&p->cam2, &q->cam2}})
      d = std::max({d, std::abs(x->u - y->u), std::abs(x->v - y->v)});
  }
  return d;
}

/// Both paths on the same sweep frames (forward, then backward): the tips within 0.01 px.
bool tracked_matches_full() {
  const StereoCalibration cal = study_calibration();
  PipelineOptions full_o, tracked_o;
  full_o.track_markers = false;
  const StereoPipeline full(cal, full_o), tracked(cal, tracked_o);
  const std::vector<RenderedFrame> frames = sweep_frames(cal);
  double worst = 0;
  int n = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const auto& f = frames[pass == 0 ? k : frames.size() - 1 - k];
      const FrameMeasurement a = full.measure(f.images), b = tracked.measure(f.images);
      if (a.valid != b.valid || !a.valid) {
        std::printf("FAIL frame %zu: full %s, tracked %s\n", k, a.reason.c_str(), b.reason.c_str());
        return false;
      }
      worst = std::max(worst, max_pixel_difference(a, b));
      ++n;
    }
  }
  std::printf(
      "[bench] tracked vs full-frame search, %d frames: tips differ by at most %.2g px "
      "(<= 0.01 px required)\n",
      n, worst);
  return worst <= 0.01;
}

void BM_MeasureObservation(benchmark::State& st) {
  const StereoCalibration cal = study_calibration_distorted();
  const StereoPipeline pipe(cal);
  const StereoObservation obs = project_scene(cal, study_scene(2.0));
  for (auto _ : st) benchmark::DoNotOptimize(pipe.measure(obs));
}
BENCHMARK(BM_MeasureObservation)->Unit(benchmark::kMicrosecond);

void BM_RenderStereo(benchmark::State& st) {
  one_thread();
  const StereoCalibration cal = st.range(0) ? study_calibration_distorted() : study_calibration();
  RenderOptions ro;
  ro.noise_sigma = static_cast<double>(st.range(1));
  ro.blur_sigma = st.range(1) ? 1.2 : 0.0;
  uint64_t seed = 0;
  for (auto _ : st) benchmark::DoNotOptimize(render_stereo(cal, study_scene(2.0), ro, ++seed));
}
BENCHMARK(BM_RenderStereo)
    ->ArgNames({"distortion", "noise"})
    ->Args({0, 0})
    ->Args({0, 12})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond);

void BM_ProjectScene(benchmark::State& st) {
  const StereoCalibration cal = study_calibration();
  for (auto _ : st) benchmark::DoNotOptimize(project_scene(cal, study_scene(2.0)));
}
BENCHMARK(BM_ProjectScene)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  if (!tracked_matches_full()) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
