#include "camera_cell.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "spg/test/files.hpp"

namespace spg::test {
namespace fs = std::filesystem;

namespace {

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  write_file(tmp, text);
  fs::rename(tmp, path);
}

std::string replace_once(std::string text, const std::string& what, const std::string& with) {
  const auto at = text.find(what);
  if (at == std::string::npos) {
    throw std::logic_error("no '" + what + "' in the configuration");
  }
  return text.replace(at, what.size(), with);
}

/// A free loopback port below the kernel's ephemeral range. The peer is stopped and started
/// again on the port spgd's configuration names; a port from bind(0) is in the ephemeral range,
/// where, while the peer is down, any other process's bind(0) or connect() may take it (tests
/// run in parallel) and the restarted peer could not listen. Below the range only processes
/// that ask for that port by number get it.
int port_below_the_ephemeral_range() {
  int low = 32768;
  std::ifstream("/proc/sys/net/ipv4/ip_local_port_range") >> low;
  if (low < 12000) {
    return 0;  // no room below: take what bind(0) gives
  }
  std::mt19937 pick(std::random_device{}());
  std::uniform_int_distribution<int> in(low - 10000, low - 1);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int port = in(pick);
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
      break;
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool free = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    if (free) {
      return port;
    }
  }
  return 0;
}

}  // namespace

CameraCell::CameraCell(const std::string& name, CameraCellOptions options)
    : dir_("spg-hwcam-" + name), options_(std::move(options)) {
  const fs::path d = dir_.path();
  sim_control("{}");
  peer_control("{}");
  peer_port_ = port_below_the_ephemeral_range();
  std::vector<std::string> argv{SPG_TEST_PYTHON,  SPG_TEST_MODBUS_SIM,
                                "--address-file", (d / "sim.address").string(),
                                "--control",      (d / "control.json").string(),
                                "--state",        (d / "state.json").string()};
  argv.insert(argv.end(), options_.sim_args.begin(), options_.sim_args.end());
  sim_ = std::make_unique<Process>(argv, SpawnOptions{d / "sim.log", {}, {}});
  const std::string sim_addr = wait_for_address(d / "sim.address", *sim_, std::chrono::seconds(60));
  if (sim_addr.empty()) {
    throw std::runtime_error("simulator did not listen:\n" + read_file_if_present(d / "sim.log"));
  }
  start_peer();
  write_file(d / "spgd.yaml", spgd_config(std::stoi(sim_addr.substr(sim_addr.rfind(':') + 1))));
  std::vector<std::string> env;
  if (!options_.dds_config.empty()) {
    env.push_back("CYCLONEDDS_URI=file://" + options_.dds_config.string());
  }
  spgd_ = std::make_unique<Process>(
      std::vector<std::string>{SPG_TEST_SPGD, "--config", (d / "spgd.yaml").string(),
                               "--address-file", (d / "spgd.address").string()},
      SpawnOptions{d / "spgd.log", {}, env});
  const std::string addr = wait_for_address(d / "spgd.address", *spgd_, std::chrono::seconds(60));
  if (addr.empty()) {
    throw std::runtime_error("spgd did not serve:\n" + spgd_log());
  }
  client_ = std::make_unique<client::Client>(
      client::ClientOptions{addr, std::chrono::milliseconds(60000)});
}

CameraCell::~CameraCell() {
  if (::testing::Test::HasFailure()) {
    dir_.keep();  // the logs, the truth and the subscriber's output, for the failure's reader
  }
  client_.reset();
  if (spgd_) {
    spgd_->stop();
  }
  if (peer_) {
    peer_->stop();
  }
  if (sim_) {
    sim_->stop();
  }
}

std::string CameraCell::spgd_config(int sim_port) const {
  const fs::path d = dir_.path();
  std::string y = SimCell::config(d, sim_port, options_.extra_yaml);
  std::ostringstream camera;
  camera << "  kind: hardware\n"
         << "  camera.device: http://127.0.0.1:" << peer_port_ << "/stream.mjpg\n"
         << "  camera.calibration: " << (d / "stereo.yml").string() << "\n"
         << "  camera.frame_timeout_ms: " << options_.frame_timeout_ms << "\n"
         << options_.camera_yaml;
  y = replace_once(y, "  kind: hardware\n", camera.str());
  if (!options_.dds_config.empty()) {
    y = replace_once(y, "telemetry:\n  enabled: false\n",
                     "gripper_id: " + options_.gripper_id +
                         "\ntelemetry:\n  enabled: true\n  domain_id: 0\n  config: " +
                         options_.dds_config.string() + "\n  state_rate_hz: 50\n");
  }
  return y;
}

void CameraCell::start_peer() {
  const fs::path d = dir_.path();
  if (peer_ && peer_->running()) {
    return;
  }
  fs::remove(d / "peer.address");
  std::vector<std::string> argv{SPG_TEST_CAMERA_PEER,
                                "--state",
                                (d / "state.json").string(),
                                "--address-file",
                                (d / "peer.address").string(),
                                "--port",
                                std::to_string(peer_port_),
                                "--calibration-out",
                                (d / "stereo.yml").string(),
                                "--truth",
                                (d / "truth.csv").string(),
                                "--control",
                                (d / "peer-control.json").string()};
  argv.insert(argv.end(), options_.peer_args.begin(), options_.peer_args.end());
  peer_ = std::make_unique<Process>(argv, SpawnOptions{d / "peer.log", {}, {}});
  const std::string a = wait_for_address(d / "peer.address", *peer_, std::chrono::seconds(60));
  if (a.empty()) {
    throw std::runtime_error("camera peer did not serve:\n" + peer_log());
  }
  peer_port_ = std::stoi(a.substr(a.rfind(':') + 1));
}

void CameraCell::stop_peer() {
  if (peer_) {
    peer_->stop();
  }
}

SimState CameraCell::sim_state() const {
  return parse_sim_state(read_file_if_present(dir_.path() / "state.json"));
}

void CameraCell::sim_control(const std::string& json) {
  write_atomically(dir_.path() / "control.json", json);
}

void CameraCell::peer_control(const std::string& json) {
  write_atomically(dir_.path() / "peer-control.json", json);
}

std::vector<PeerTruth> CameraCell::truth() const {
  std::vector<PeerTruth> out;
  std::istringstream in(read_file_if_present(dir_.path() / "truth.csv"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] < '0' || line[0] > '9') {
      continue;  // header, a torn last line
    }
    std::vector<double> v;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      v.push_back(std::stod(cell));
    }
    if (v.size() != 12) {
      continue;
    }
    PeerTruth t;
    t.seq = static_cast<long>(v[0]);
    t.render_ns = static_cast<std::int64_t>(v[1]);
    t.pressure_kpa = v[2];
    for (int s = 0; s < 2; ++s) {
      t.deflection_mm[s] = v[3 + s];
      t.force_n[s] = v[5 + s];
      t.deformation_mm[s] = v[7 + s];
      t.stiffness_n_per_mm[s] = v[9 + s];
    }
    t.touching = v[11] > 0.5;
    out.push_back(t);
  }
  return out;
}

std::string CameraCell::spgd_log() const { return read_file_if_present(dir_.path() / "spgd.log"); }
std::string CameraCell::peer_log() const { return read_file_if_present(dir_.path() / "peer.log"); }

Process CameraCell::spawn(const std::vector<std::string>& argv, const std::string& name) const {
  std::vector<std::string> env;
  if (!options_.dds_config.empty()) {
    env.push_back("CYCLONEDDS_URI=file://" + options_.dds_config.string());
  }
  return Process(argv,
                 SpawnOptions{dir_.path() / (name + ".out"), dir_.path() / (name + ".err"), env});
}

void fit_table_model(client::Client& c) {
  v1::FitSPAModelRequest fit;
  fit.set_table_csv(read_data("spa_calibration_srt_m3064.csv"));
  fit.set_activate(true);
  c.fit_model(fit);
}

InterruptedSweep sweep_interrupted_at_third_step(client::Client& c,
                                                 const std::function<void()>& interrupt) {
  using namespace std::chrono_literals;
  v1::SenseStiffnessRequest sweep;
  for (double p : {0.0, 20.0, 40.0, 60.0, 80.0, 100.0}) {
    sweep.add_pressures_kpa(p);
  }
  sweep.set_hold_between_steps(true);
  std::atomic<bool> third{false}, done{false};
  InterruptedSweep end;
  std::thread sense([&] {
    try {
      c.sense(sweep, [&](const v1::OperationProgress& p) {
        if (p.step() >= 3 && p.phase() == "settle") {
          third = true;
        }
      });
    } catch (const client::RpcError& e) {
      end.reason = e.reason();
      end.code = e.code();
    }
    done = true;
  });
  eventually([&] { return third.load() || done.load(); }, 60s);
  interrupt();
  eventually([&] { return done.load(); }, 60s);
  sense.join();
  end.reached_third_step = third.load();
  return end;
}

}  // namespace spg::test
