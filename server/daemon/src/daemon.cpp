#include "spg/server/daemon.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "security.hpp"
#include "spg/access/lease.hpp"
#include "spg/api/access.hpp"
#include "spg/api/service.hpp"
#include "spg/core/classify.hpp"
#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/core/study_tables.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/factory.hpp"
#include "spg/storage/storage.hpp"
#include "telemetry_sink.hpp"

namespace spg::server {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Unavailable("FILE_UNREADABLE", "cannot read '" + path + "'");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void seed(storage::Storage& storage, const DaemonConfig& cfg) {
  domain::StoredModel model;
  model.model = default_srt_m3064_model();
  model.name = "SRT M3064 (study, Table 4)";
  model.source = "builtin";
  const std::string csv =
      cfg.templates_path.empty() ? study_compression_tests_csv() : read_file(cfg.templates_path);
  std::vector<domain::StoredTemplate> templates;
  for (auto& t : parse_compression_csv(csv)) templates.push_back({std::move(t), "builtin", 0});
  if (storage.seed_if_new(std::move(model), templates))
    spdlog::info("first start: stored the SRT M3064 model (active) and {} templates",
                 templates.size());
}

drivers::DriverParams driver_params(const DaemonConfig& cfg) {
  drivers::DriverParams params;
  for (const auto& [key, value] : cfg.driver_params) {
    // The configuration's `driver.calibration` is the replay driver's `calibration_file`.
    if (key == "calibration" && cfg.driver_kind == "replay")
      params.set("calibration_file", value);
    else
      params.set(key, value);
  }
  return params;
}

void check(const drivers::Status& s, const std::string& what) {
  if (!s.ok) throw Unavailable(s.reason, "driver " + what + " failed: " + s.detail);
}

}  // namespace

struct Daemon::Impl {
  DaemonConfig config;
  std::unique_ptr<storage::Storage> storage;
  std::unique_ptr<drivers::Driver> driver;
  std::unique_ptr<telemetry::Publisher> publisher;
  std::unique_ptr<TelemetrySink> sink;
  std::unique_ptr<domain::Controller> controller;
  std::unique_ptr<access::LeaseManager> leases;
  std::unique_ptr<api::AccessControl> access;
  std::unique_ptr<api::GripperService> service;
  std::unique_ptr<grpc::Server> server;
  std::string address;
  int port = 0;
  std::once_flag shutdown_once;

  ~Impl() {
    if (publisher) publisher->stop();  // its thread reads the controller
  }
};

Daemon::Daemon(DaemonConfig config, DaemonHooks hooks) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.config = std::move(config);
  const DaemonConfig& cfg = d.config;
  try {  // parameters first: a bad configuration must not touch the storage
    d.driver = drivers::make_driver(cfg.driver_kind, driver_params(cfg));
  } catch (const InvalidArgument& e) {
    throw ConfigError(e.reason() == "UNKNOWN_DRIVER" ? "driver.kind" : "driver", e.what());
  }
  const auto credentials = server_credentials(cfg);
  api::AccessSettings access = access_settings(cfg);
  log_security(cfg, access);
  d.storage = std::make_unique<storage::Storage>(cfg.storage_path);
  seed(*d.storage, cfg);
  if (const int n = d.storage->close_interrupted_operations())
    spdlog::warn(
        "{} operation(s) of an earlier run never finished (spgd was killed): marked "
        "INTERRUPTED",
        n);
  check(d.driver->configure(), "configure");
  check(d.driver->narrow_pressure_limits(cfg.safety.min_pressure_kpa, cfg.safety.max_pressure_kpa),
        "pressure limits");
  check(d.driver->activate(), "activate");
  spdlog::info("driver {} active: {}", d.driver->kind(), d.driver->capabilities().description);

  if (cfg.telemetry.enabled) {
    telemetry::TelemetryConfig tc;
    tc.enabled = true;
    tc.domain_id = cfg.telemetry.domain_id;
    tc.cyclonedds_config_path = cfg.telemetry.cyclone_config;
    tc.state_rate_hz = cfg.telemetry.state_rate_hz;
    tc.ros2 = cfg.telemetry.ros2;
    tc.gripper_id = cfg.gripper_id;
    std::string error;
    // The state source reads the controller, which exists before start() below.
    d.publisher = telemetry::Publisher::create(
        tc, [this] { return state_sample(*impl_->controller); }, &error);
    if (d.publisher)
      d.sink = std::make_unique<TelemetrySink>(*d.publisher);
    else
      spdlog::error("telemetry disabled: {}", error);
  }
  domain::Settings settings{cfg.gripper_id, cfg.safety, cfg.sensing};
  d.controller = std::make_unique<domain::Controller>(std::move(settings), *d.storage, *d.driver,
                                                      d.sink.get());
  // Whatever an earlier run left (a killed daemon cannot vent): start from a vented gripper.
  d.controller->vent_now();
  if (d.publisher) d.publisher->start();

  if (cfg.leases.enabled)
    d.leases = std::make_unique<access::LeaseManager>(
        std::chrono::milliseconds(static_cast<std::int64_t>(cfg.leases.timeout_s * 1000.0)),
        std::move(hooks.lease_clock));
  d.access = std::make_unique<api::AccessControl>(std::move(access), d.leases.get());
  d.service = std::make_unique<api::GripperService>(*d.controller, *d.access);
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(cfg.listen, credentials, &d.port);
  builder.RegisterService(d.service.get());
  d.server = builder.BuildAndStart();
  if (!d.server || d.port == 0) {
    d.controller->vent_now();
    throw Unavailable("LISTEN_FAILED", "cannot listen on " + cfg.listen);
  }
  if (auto* health = d.server->GetHealthCheckService()) {
    health->SetServingStatus(true);
    health->SetServingStatus(v1::Gripper::service_full_name(), true);
  }
  d.address = cfg.listen.substr(0, cfg.listen.rfind(':')) + ":" + std::to_string(d.port);
  spdlog::info("spgd serving spg.v1.Gripper on {} (gripper {})", d.address, cfg.gripper_id);
}

Daemon::~Daemon() {
  try {
    shutdown();
  } catch (...) {
  }
}

const std::string& Daemon::address() const noexcept { return impl_->address; }
int Daemon::port() const noexcept { return impl_->port; }

void Daemon::shutdown(std::chrono::milliseconds grace) {
  Impl& d = *impl_;
  std::call_once(d.shutdown_once, [&] {
    spdlog::info("shutting down");
    if (auto* health = d.server->GetHealthCheckService()) health->SetServingStatus(false);
    d.controller->vent_now();  // interrupts a running motion at once
    // Let the calls that run finish (an interrupted motion returns within a poll); idle client
    // connections are not calls and are closed at once.
    const auto until = std::chrono::steady_clock::now() + grace;
    while (d.service->in_flight() > 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    d.server->Shutdown(std::chrono::system_clock::now());
    d.server->Wait();
    d.controller->vent_now();
    if (d.publisher) d.publisher->stop();
    const auto s = d.driver->deactivate();
    if (!s.ok) spdlog::error("driver deactivate: {} {}", s.reason, s.detail);
    spdlog::info("stopped: gripper vented");
  });
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw Unavailable("FILE_UNWRITABLE", "cannot write '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw Unavailable("FILE_UNWRITABLE", "cannot rename '" + tmp + "' to '" + path + "'");
}

}  // namespace spg::server
