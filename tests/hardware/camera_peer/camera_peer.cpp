// spg-camera-peer (test tool): a stereo camera whose frames follow the pressure of the simulated
// regulator (tests/hardware/modbus_regulator_sim.py), delivered as an MJPEG stream over HTTP on
// 127.0.0.1, the way an IP camera is read (docs/hardware-camera.md, "How the tests simulate a
// camera").
//
// Each frame: the regulator simulator's true pressure from its state file (rewritten every
// 20 ms), applied to the mock's physics (drivers/src/mock: the finger surface, the tube with its
// creep and hysteresis) through a MockDriver whose own regulator follows within 0.1 ms, rendered
// by the stereo renderer (drivers/sim) as a side-by-side 2560x720 pair, JPEG-encoded and
// published. The ground truth of every frame (the pressure it shows, each side's deflection,
// force, deformation and the tube's static stiffness there) goes to a CSV file for the tests.
//
//   spg-camera-peer --state STATE.json --address-file ADDR [--port N] [--object medium]
//       [--seed 1] [--fps 15] [--quality 90] [--calibration-out stereo.yml] [--truth truth.csv]
//       [--control control.json]
//
// --calibration-out: the calibration a chessboard calibration of this camera would give (the
// renderer's, perturbed by the mock's calibration_error), for spgd's camera.calibration.
// --control: JSON polled every 100 ms; {"pause": true} keeps the connections open but stops
// sending frames (a camera that stopped delivering). Ends on SIGTERM / SIGINT, closing every
// connection.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "mjpeg_server.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/vision/calibration.hpp"

namespace spg::drivers {
struct TestAccess {
  static CommandKey key() { return {}; }
};
}  // namespace spg::drivers

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*sig*/) { g_stop = 1; }

struct Options {
  std::string state, address_file, object = "medium", calibration_out, truth, control;
  int port = 0;
  unsigned seed = 1;
  double fps = 15.0;
  int quality = 90;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "spg-camera-peer: " << why
            << "\nusage: spg-camera-peer --state FILE --address-file FILE [--port N] "
               "[--object thin|slim|medium|thick|spring|none] [--seed N] [--fps F] [--quality Q] "
               "[--calibration-out FILE] [--truth FILE] [--control FILE]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      usage("missing value after " + a);
    }
    const std::string v = argv[++i];
    try {
      if (a == "--state") {
        o.state = v;
      } else if (a == "--address-file") {
        o.address_file = v;
      } else if (a == "--port") {
        o.port = std::stoi(v);
      } else if (a == "--object") {
        o.object = v;
      } else if (a == "--seed") {
        o.seed = static_cast<unsigned>(std::stoul(v));
      } else if (a == "--fps") {
        o.fps = std::stod(v);
      } else if (a == "--quality") {
        o.quality = std::stoi(v);
      } else if (a == "--calibration-out") {
        o.calibration_out = v;
      } else if (a == "--truth") {
        o.truth = v;
      } else if (a == "--control") {
        o.control = v;
      } else {
        usage("unknown option " + a);
      }
    } catch (const std::exception&) {
      std::string why = "bad value '";
      why += v;
      why += "' for ";
      why += a;
      usage(why);
    }
  }
  if (o.state.empty() || o.address_file.empty()) {
    usage("--state and --address-file are required");
  }
  if (!(o.fps > 0.0) || o.fps > 60.0 || o.quality < 50 || o.quality > 100) {
    usage("--fps must be in (0, 60], --quality in [50, 100]");
  }
  return o;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp, std::ios::binary) << text;
  std::rename(tmp.c_str(), path.c_str());
}

/// The number after "key": in the simulator's flat JSON; NaN if absent or unreadable.
double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) {
    return std::nan("");
  }
  try {
    return std::stod(json.substr(at + key.size() + 3));
  } catch (const std::exception&) {
    return std::nan("");
  }
}

bool json_true(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  return at != std::string::npos &&
         json.find("true", at) == json.find_first_not_of(' ', at + key.size() + 3);
}

std::int64_t steady_ns() {
  using namespace std::chrono;
  return duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count();
}

spg::drivers::MockConfig mock_config(const Options& o) {
  spg::drivers::DriverParams p;
  p.set("object", o.object);
  p.set("seed", std::to_string(o.seed));
  p.set("camera", "images");
  p.set("rig", "false");
  // The mock's own regulator only follows the simulator's pressure: no lag, no noise.
  p.set("pressure_tau_s", "0.0001");
  p.set("pressure_noise_kpa", "0");
  p.set("pressure_resolution_kpa", "0");
  return spg::drivers::MockConfig::from_params(p);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace spg::drivers;
  const Options opt = parse(argc, argv);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  MockDriver mock(mock_config(opt));
  if (Status s = mock.configure(); !s.ok) {
    std::cerr << "spg-camera-peer: mock: [" << s.reason << "] " << s.detail << "\n";
    return 1;
  }
  if (Status s = mock.activate(); !s.ok) {
    std::cerr << "spg-camera-peer: mock: [" << s.reason << "] " << s.detail << "\n";
    return 1;
  }
  if (!opt.calibration_out.empty()) {
    write_atomically(opt.calibration_out, spg::vision::calibration_to_string(*mock.calibration()));
  }
  std::ofstream truth;
  if (!opt.truth.empty()) {
    const bool fresh = read_file(opt.truth).empty();
    truth.open(opt.truth, std::ios::app);
    if (fresh) {
      truth << "seq,render_ns,pressure_kpa,left_deflection_mm,right_deflection_mm,left_force_n,"
               "right_force_n,left_deformation_mm,right_deformation_mm,left_stiffness_n_per_mm,"
               "right_stiffness_n_per_mm,touching\n";
    }
  }
  spg::test::MjpegServer server(opt.port);
  write_atomically(opt.address_file, "127.0.0.1:" + std::to_string(server.port()) + "\n");
  std::cerr << "spg-camera-peer: serving http://127.0.0.1:" << server.port() << "/stream.mjpg ("
            << opt.object << ", up to " << opt.fps << " fps)\n";

  const auto period = std::chrono::duration<double>(1.0 / opt.fps);
  double pressure = 0.0;
  long seq = 0;
  auto next_control = std::chrono::steady_clock::now();
  while (g_stop == 0) {
    const auto start = std::chrono::steady_clock::now();
    if (!opt.control.empty() && start >= next_control) {
      server.set_paused(json_true(read_file(opt.control), "pause"));
      next_control = start + std::chrono::milliseconds(100);
    }
    const double p = json_number(read_file(opt.state), "pressure_kpa");
    if (std::isfinite(p)) {
      pressure = p;  // else (the simulator is between writes): the last one
    }
    const PressureLimits lim = mock.limits();
    const double command = std::min(std::max(pressure, lim.min_kpa), lim.max_kpa);
    if (Status s = mock.set_pressure_kpa(TestAccess::key(), command); !s.ok) {
      std::cerr << "spg-camera-peer: [" << s.reason << "] " << s.detail << "\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // >> the 0.1 ms time constant
    const std::int64_t render_ns = steady_ns();
    Result<Frame> f = mock.capture();
    const MockTruth t = mock.truth();
    if (!f.ok() || !f.value.images) {
      std::cerr << "spg-camera-peer: render failed: [" << f.status.reason << "] " << f.status.detail
                << "\n";
      return 1;
    }
    cv::Mat sbs;
    cv::hconcat(f.value.images->cam1, f.value.images->cam2, sbs);
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", sbs, jpeg, {cv::IMWRITE_JPEG_QUALITY, opt.quality});
    server.publish(std::move(jpeg));
    if (truth.is_open()) {
      truth << ++seq << ',' << render_ns << ',' << t.true_pressure_kpa << ','
            << t.left.deflection_mm << ',' << t.right.deflection_mm << ',' << t.left.force_n << ','
            << t.right.force_n << ',' << t.left.deformation_mm << ',' << t.right.deformation_mm
            << ',' << t.left.stiffness_n_per_mm << ',' << t.right.stiffness_n_per_mm << ','
            << (t.left.touching && t.right.touching ? 1 : 0) << '\n'
            << std::flush;
    }
    std::this_thread::sleep_until(start + period);
  }
  server.stop();
  std::cerr << "spg-camera-peer: stopped after " << server.frames_sent() << " frames sent to "
            << server.connections() << " connections\n";
  return 0;
}
