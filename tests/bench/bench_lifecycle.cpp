// spg-bench-lifecycle [--quick] [--work DIR]: start-up and shutdown of spgd (mock driver,
// telemetry off, an existing storage) against the bare gRPC echo server (spg-bench-echo), each
// measured in turn in this one invocation (median of the runs, ratio spg / echo):
//   --help            exec to exit of `spgd --help` (echo: its usage message): the loader's cost
//   first served RPC  exec to the first answered call (GetState / Echo), polling from the spawn
//   SIGTERM to exit   with one client connected (idle channel after a call) and without
#include <grpcpp/grpcpp.h>
#include <signal.h>

#include <cstdio>
#include <thread>

#include "bench_common.hpp"
#include "daemon.hpp"
#include "echo.grpc.pb.h"
#include "spg/test/files.hpp"
#include "spg/test/temp_dir.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace {

using namespace spg::bench;
using spg::test::Process;
using spg::test::SpawnOptions;
namespace fs = std::filesystem;

struct Server {
  std::vector<std::string> argv;  ///< serving command; the address file is its last argument
  fs::path address_file, log;
  bool spg = false;
};

bool call_once(const std::shared_ptr<grpc::Channel>& ch, bool spg, int timeout_ms) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(timeout_ms));
  ctx.set_wait_for_ready(true);
  if (spg) {
    spg::v1::GetStateResponse r;
    return spg::v1::Gripper::NewStub(ch)->GetState(&ctx, {}, &r).ok();
  }
  spg::bench::EchoReply r;
  return spg::bench::Echo::NewStub(ch)->Echo(&ctx, {}, &r).ok();
}

/// Exec to the first answered call, in ms; the process keeps running (returned through `out`).
double first_served_ms(const Server& s, std::unique_ptr<Process>& out,
                       std::shared_ptr<grpc::Channel>& ch) {
  fs::remove(s.address_file);
  const auto a = Clock::now();
  out = std::make_unique<Process>(s.argv, SpawnOptions{s.log, {}, {}});
  std::string address;
  for (int i = 0; i < 30000 && address.empty(); ++i) {  // <= 30 s
    address = spg::test::read_file_if_present(s.address_file);
    if (address.empty() || address.back() != '\n') {
      address.clear();
      if (!out->running()) return NAN;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  address.pop_back();
  ch = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  if (!call_once(ch, s.spg, 10000)) return NAN;
  return us_between(a, Clock::now()) * 1e-3;
}

/// SIGTERM to exit, in ms, with or without the channel still open.
double sigterm_ms(Process& p, std::shared_ptr<grpc::Channel> ch, bool keep_client) {
  if (!keep_client) {
    ch.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const auto a = Clock::now();
  ::kill(p.pid(), SIGTERM);
  const auto st = p.wait(std::chrono::seconds(30));
  const double ms = us_between(a, Clock::now()) * 1e-3;
  return st.ok() ? ms : NAN;
}

double help_ms(const std::vector<std::string>& argv, const fs::path& dir) {
  const auto a = Clock::now();
  spg::test::run_process(argv, dir, std::chrono::seconds(30));
  return us_between(a, Clock::now()) * 1e-3;
}

}  // namespace

int main(int argc, char** argv) try {
  const CommonArgs args = parse_common(argc, argv);
  const int runs = args.quick ? 1 : 6;
  std::printf("[bench] lifecycle: %d runs each%s\n", runs,
              args.quick ? " (quick: figures not meaningful)" : "");
  spg::test::TempDir dir(args.work, "bench-lifecycle");
  const fs::path& d = dir.path();
  spg::test::write_file(d / "spgd.yaml",
                        spg::test::Daemon::config_yaml(d, spg::test::DaemonOptions{}));
  Server spg{{spg::test::spgd_path(), "--config", (d / "spgd.yaml").string(), "--address-file",
              (d / "spgd.address").string()},
             d / "spgd.address",
             d / "spgd.log",
             true};
  Server echo{{echo_server_path(), "--address-file", (d / "echo.address").string()},
              d / "echo.address",
              d / "echo.log",
              false};
  Table t;
  {  // the first start seeds the storage: not measured
    std::unique_ptr<Process> p;
    std::shared_ptr<grpc::Channel> ch;
    if (std::isnan(first_served_ms(spg, p, ch))) t.fail("spgd did not serve");
    p->stop();
  }
  std::vector<double> help[2], first[2], term_client[2], term_idle[2];
  const Server* servers[2] = {&spg, &echo};
  for (int r = 0; r < runs; ++r) {
    for (int k = 0; k < 2; ++k) {
      const Server& s = *servers[k];
      help[k].push_back(help_ms({s.argv[0], "--help"}, d));
      for (bool keep : {true, false}) {
        std::unique_ptr<Process> p;
        std::shared_ptr<grpc::Channel> ch;
        const double ms = first_served_ms(s, p, ch);
        if (std::isnan(ms)) t.fail(s.argv[0] + " did not serve");
        first[k].push_back(ms);
        const double term = sigterm_ms(*p, std::move(ch), keep);
        if (std::isnan(term)) t.fail(s.argv[0] + " did not exit cleanly on SIGTERM");
        (keep ? term_client : term_idle)[k].push_back(term);
      }
    }
  }
  auto row = [&](const char* work, std::vector<double>* v, const char* goal) {
    t.row(work, fmt("%.1f ms", median(v[0])), fmt("echo %.1f ms", median(v[1])),
          median(v[0]) / median(v[1]), goal);
  };
  row("`--help`, exec to exit", help, "");
  row("exec to first served RPC", first, "<= 60 ms");
  row("SIGTERM to exit, a client connected (vent included)", term_client, "<= 100 ms");
  row("SIGTERM to exit, no client", term_idle, "");
  t.print();
  return t.exit_code();
} catch (const std::exception& e) {
  std::fprintf(stderr, "spg-bench-lifecycle: %s\n", e.what());
  return 1;
}
