// spgd: the soft-gripper daemon. `spgd --config FILE [--address-file FILE]`.
// Every asynchronous signal whose default action would end the process (SIGTERM, SIGINT, SIGHUP,
// SIGQUIT, SIGUSR1/2, SIGALRM, ...) vents the gripper and exits cleanly: they are blocked in every
// thread and taken by sigwait on the main thread. SIGPIPE is ignored. SIGKILL cannot be caught:
// the regulator must then vent on its own (docs/daemon.md, "Signals"); the next start vents.
#include <pthread.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "spg/core/error.hpp"
#include "spg/server/config.hpp"
#include "spg/server/daemon.hpp"

namespace {

/// The asynchronous signals whose default action terminates the process.
sigset_t terminating_signals() {
  sigset_t s;
  sigemptyset(&s);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF,
                  SIGXCPU, SIGXFSZ, SIGIO, SIGPWR, SIGSTKFLT})
    sigaddset(&s, sig);
  for (int sig = SIGRTMIN; sig <= SIGRTMAX; ++sig) sigaddset(&s, sig);
  return s;
}

/// Removes the address file when spgd exits (a stale file would name a dead daemon).
struct AddressFile {
  std::string path;
  ~AddressFile() {
    if (!path.empty()) ::unlink(path.c_str());
  }
};

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"spgd: stiffness-aware soft pneumatic gripper daemon (gRPC spg.v1.Gripper)"};
  std::string config_path;
  std::string address_file;
  app.add_option("--config", config_path, "YAML configuration file")->required();
  app.add_option("--address-file", address_file,
                 "write the bound address (HOST:PORT) to this file once serving; removed at exit");
  CLI11_PARSE(app, argc, argv);

  spg::server::DaemonConfig config;
  try {
    config = spg::server::load_config(config_path);
  } catch (const spg::server::ConfigError& e) {
    std::cerr << "spgd: bad configuration " << config_path << ": " << e.what() << "\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(config.log_level));

  // Block the terminating signals in every thread (gRPC's and DDS's threads inherit the mask) and
  // wait for them here.
  const sigset_t signals = terminating_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  try {
    spg::server::Daemon daemon(std::move(config));
    AddressFile published;
    if (!address_file.empty()) {
      spg::server::write_file_atomically(address_file, daemon.address() + "\n");
      published.path = address_file;
    }
    int sig = 0;
    while (sigwait(&signals, &sig) != 0) {
    }
    spdlog::info("received signal {} ({}): venting and stopping", sig, strsignal(sig));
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

// Anything run() did not turn into an exit status (e.g. std::bad_alloc while parsing the command
// line) ends spgd with status 1 and a line on stderr, never through std::terminate.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fputs("spgd: ", stderr);
    std::fputs(e.what(), stderr);
    std::fputs("\n", stderr);
  } catch (...) {
    std::fputs("spgd: unknown exception\n", stderr);
  }
  return 1;
}
