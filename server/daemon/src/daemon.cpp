#include "spg/server/daemon.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "health.hpp"
#include "reflection_v1.hpp"
#include "security.hpp"
#include "spg/access/lease.hpp"
#include "spg/api/access.hpp"
#include "spg/api/requests.hpp"
#include "spg/api/service.hpp"
#include "spg/core/classify.hpp"
#include "spg/core/error.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/core/study_tables.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/factory.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/server/supervisor.hpp"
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

void seed(storage::Storage& storage, const DaemonConfig& cfg) {
  domain::StoredModel model;
  model.model = default_srt_m3064_model();
  model.name = "SRT M3064 (study, Table 4)";
  model.source = "builtin";
  const std::vector<domain::StoredTemplate> templates = seed_templates(cfg);
  if (storage.seed_if_new(std::move(model), templates))
    spdlog::info("first start: stored the SRT M3064 model (active) and {} templates ({})",
                 templates.size(), templates.empty() ? "none" : templates.front().source);
}

void check(const drivers::Status& s, const std::string& what) {
  if (!s.ok) throw Unavailable(s.reason, "driver " + what + " failed: " + s.detail);
}

}  // namespace

std::vector<domain::StoredTemplate> seed_templates(const DaemonConfig& cfg) {
  std::vector<domain::StoredTemplate> out;
  if (!cfg.templates_path.empty()) {
    for (auto& t : parse_compression_csv(read_file(cfg.templates_path)))
      out.push_back({std::move(t), "builtin", 0});
  } else if (cfg.driver_kind == "mock") {
    // The mock's objects are defined by Table 18: measured by their own simulated compression
    // test, so that classification on the mock is not checked against its own definition.
    const auto config = drivers::MockConfig::from_params(driver_params(cfg));
    for (auto& t : drivers::mock_tube_templates(config))
      out.push_back({std::move(t), "mock_compression_test", 0});
  } else {
    for (auto& t : parse_compression_csv(study_compression_tests_csv()))
      out.push_back({std::move(t), "builtin", 0});
  }
  return out;
}

struct Daemon::Impl {
  DaemonConfig config;
  std::unique_ptr<storage::Storage> storage;
  std::unique_ptr<drivers::Driver> driver;
  std::unique_ptr<telemetry::Publisher> publisher;
  std::unique_ptr<TelemetrySink> sink;
  std::unique_ptr<domain::Controller> controller;
  std::unique_ptr<DriverSupervisor> supervisor;  ///< before the controller goes (declared after)
  std::unique_ptr<access::LeaseManager> leases;
  std::unique_ptr<api::AccessControl> access;
  std::unique_ptr<api::GripperService> service;
  std::unique_ptr<ReflectionV1> reflection_v1;
  std::unique_ptr<HealthService> health;
  std::unique_ptr<grpc::Server> server;
  std::string address;
  int port = 0;
  std::once_flag shutdown_once;

  ~Impl() {
    if (publisher) publisher->stop();  // its thread reads the controller
  }
};

namespace {

/// A duplicate gripper_id on DDS: log, GetState, and (if we keep publishing) an event.
void report_duplicate(Daemon::Impl& d, const telemetry::DuplicateReport& r) {
  const std::string who = "another DDS writer (GUID " + (r.writer.empty() ? "?" : r.writer) +
                          ", sequence " + std::to_string(r.foreign_sequence) +
                          ") publishes state as gripper '" + d.config.gripper_id +
                          "' (ours: " + std::to_string(r.own_sequence) + ")";
  const std::string text =
      "DUPLICATE_GRIPPER_ID: " + who +
      (r.yielded ? "; this daemon is the newer one and stopped publishing telemetry (gRPC serves)"
                 : "; this daemon keeps publishing: the newer one must stop");
  spdlog::error("telemetry: {}", text);
  if (d.controller) d.controller->set_telemetry_conflict(text);
  if (!r.yielded && d.publisher) {
    telemetry::OperationEvent e;
    e.kind = telemetry::EventKind::kFailed;
    e.operation_kind = "TelemetryConflict";
    e.reason = text;
    (void)d.publisher->publish_event(e);
  }
}

}  // namespace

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

  // Before telemetry: its state source reads the lease.
  if (cfg.leases.enabled)
    d.leases = std::make_unique<access::LeaseManager>(
        std::chrono::milliseconds(static_cast<std::int64_t>(cfg.leases.timeout_s * 1000.0)),
        std::move(hooks.lease_clock));
  if (cfg.telemetry.enabled) {
    telemetry::TelemetryConfig tc;
    tc.enabled = true;
    tc.domain_id = cfg.telemetry.domain_id;
    tc.cyclonedds_config_path = cfg.telemetry.cyclone_config;
    tc.state_rate_hz = cfg.telemetry.state_rate_hz;
    tc.ros2 = cfg.telemetry.ros2;
    tc.gripper_id = cfg.gripper_id;
    const auto& sec = cfg.telemetry.security;
    tc.security = {sec.identity_ca,    sec.identity_certificate, sec.private_key,
                   sec.permissions_ca, sec.governance,           sec.permissions};
    tc.on_duplicate = [this](const telemetry::DuplicateReport& r) { report_duplicate(*impl_, r); };
    std::string error;
    // The state source reads the controller, which exists before start() below.
    d.publisher = telemetry::Publisher::create(
        tc, [this] { return state_sample(*impl_->controller, impl_->leases.get()); }, &error);
    if (d.publisher) {
      d.sink = std::make_unique<TelemetrySink>(*d.publisher);
      const telemetry::Stats st = d.publisher->stats();
      if (!st.duplicate_detection) spdlog::warn("telemetry: {}", st.last_error);
      if (sec.enabled())
        spdlog::info("telemetry: DDS Security on (identity {}, permissions {})",
                     sec.identity_certificate, sec.permissions);
    } else {
      spdlog::error("telemetry disabled: {}", error);
    }
  }
  domain::Settings settings{cfg.gripper_id, cfg.safety, cfg.sensing, cfg.calibration_dir};
  if (settings.calibration_dir.empty() && cfg.storage_path != ":memory:")
    settings.calibration_dir =
        (std::filesystem::path(cfg.storage_path).parent_path() / "calibrations").string();
  d.controller = std::make_unique<domain::Controller>(std::move(settings), *d.storage, *d.driver,
                                                      d.sink.get());
  // Whatever an earlier run left (a killed daemon cannot vent): start from a vented gripper.
  d.controller->vent_now();
  d.supervisor =
      std::make_unique<DriverSupervisor>([this] { return impl_->controller->recover_driver(); });
  if (d.publisher) d.publisher->start();

  d.access = std::make_unique<api::AccessControl>(std::move(access), d.leases.get());
  d.service = std::make_unique<api::GripperService>(*d.controller, *d.access);
  // Our own sync health service (health.hpp), not gRPC's default callback one.
  grpc::EnableDefaultHealthCheckService(false);
  d.health = std::make_unique<HealthService>();
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // No SO_REUSEPORT: a second spgd on a taken port must fail, not share the connections.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddListeningPort(cfg.listen, credentials, &d.port);
  builder.RegisterService(d.service.get());
  // The services this server has, for reflection v1's list_services (v1alpha asks the server).
  d.reflection_v1 = std::make_unique<ReflectionV1>(
      std::vector<std::string>{v1::Gripper::service_full_name(), "grpc.health.v1.Health",
                               "grpc.reflection.v1alpha.ServerReflection",
                               grpc::reflection::v1::ServerReflection::service_full_name()});
  builder.RegisterService(d.reflection_v1.get());
  builder.RegisterService(d.health.get());
  // CalibrateCamera carries its image pairs (api/requests.hpp kMaxRequestBytes).
  builder.SetMaxReceiveMessageSize(static_cast<int>(api::kMaxRequestBytes));
  d.server = builder.BuildAndStart();
  if (!d.server || d.port == 0) {
    d.controller->vent_now();
    throw Unavailable("LISTEN_FAILED", "cannot listen on " + cfg.listen +
                                           " (address in use by another process, e.g. a second "
                                           "spgd, or not an address of this host)");
  }
  d.health->set_serving("", true);
  d.health->set_serving(v1::Gripper::service_full_name(), true);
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
    d.supervisor->stop();  // no reactivation from here on
    d.health->set_serving(false);
    d.controller->vent_now();  // interrupts a running motion at once
    // Let the calls that run finish (an interrupted motion returns within a poll); idle client
    // connections are not calls and are closed at once.
    const auto until = std::chrono::steady_clock::now() + grace;
    while (d.service->in_flight() > 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    d.health->shutdown();  // ends the Watch calls, which Shutdown would wait for
    d.server->Shutdown(std::chrono::system_clock::now());
    d.server->Wait();
    d.storage->flush_operations();  // the dry runs' rows still queued (no call adds more)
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
