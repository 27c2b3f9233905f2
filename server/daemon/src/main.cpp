// spgd: the soft-gripper daemon. `spgd --config FILE [--address-file FILE]`.
// SIGINT/SIGTERM vent the gripper and exit cleanly (sigwait on the main thread).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstring>
#include <iostream>
#include <pthread.h>

#include "spg/core/error.hpp"
#include "spg/server/config.hpp"
#include "spg/server/daemon.hpp"

int main(int argc, char** argv) {
  CLI::App app{"spgd: stiffness-aware soft pneumatic gripper daemon (gRPC spg.v1.Gripper)"};
  std::string config_path;
  std::string address_file;
  app.add_option("--config", config_path, "YAML configuration file")->required();
  app.add_option("--address-file", address_file,
                 "write the bound address (HOST:PORT) to this file once serving");
  CLI11_PARSE(app, argc, argv);

  spg::server::DaemonConfig config;
  try {
    config = spg::server::load_config(config_path);
  } catch (const spg::server::ConfigError& e) {
    std::cerr << "spgd: bad configuration " << config_path << ": " << e.what() << "\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(config.log_level));

  // Block the termination signals in every thread (gRPC's threads inherit the mask) and wait for
  // them here.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  try {
    spg::server::Daemon daemon(std::move(config));
    if (!address_file.empty()) spg::server::write_file_atomically(address_file, daemon.address() + "\n");
    int sig = 0;
    while (sigwait(&signals, &sig) != 0) {
    }
    spdlog::info("received {}", sig == SIGTERM ? "SIGTERM" : "SIGINT");
    daemon.shutdown();
  } catch (const spg::server::ConfigError& e) {
    spdlog::critical("bad configuration: {}", e.what());
    std::cerr << "spgd: bad configuration " << config_path << ": " << e.what() << "\n";
    return 2;
  } catch (const spg::Error& e) {
    spdlog::critical("spgd cannot start: [{}] {}", e.reason(), e.what());
    std::cerr << "spgd: cannot start: [" << e.reason() << "] " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    spdlog::critical("spgd failed: {}", e.what());
    std::cerr << "spgd: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
