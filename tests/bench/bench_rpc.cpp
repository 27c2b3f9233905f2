// spg-bench-rpc [--quick] [--work DIR] [--row latency|throughput|grasp|all]: spgd (mock driver,
// idle, telemetry off) against the bare gRPC sync echo server (spg-bench-echo), both as their
// own processes, run alternately in rounds in this one invocation; the echo answers with the
// same request and reply sizes as the spg call it stands for. Rows (issue 15):
//   latency     GetState p50 (and p99, mean), one client thread
//   throughput  GetState calls/s at 1, 4, 16 client threads (a channel each), and the server's
//               CPU per call (utime + stime of the process over the window / calls)
//   grasp       dry-run Grasp p50 (force target, planned on the latest profile)
// Each figure is the median over the rounds; the ratio is spg / echo. Full run: no --quick.
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <cstdio>
#include <functional>
#include <thread>

#include "bench_common.hpp"
#include "daemon.hpp"
#include "echo.grpc.pb.h"
#include "spg/test/temp_dir.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace {

using namespace spg::bench;
namespace v1 = spg::v1;

struct Plan {
  int rounds = 6;
  int calls = 3000;      ///< per latency round
  double seconds = 2.0;  ///< per throughput window
};

std::shared_ptr<grpc::Channel> channel(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);  // a connection of its own
  auto ch = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
  ch->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(10));
  return ch;
}

/// One call of a kind on its own channel; false on a failed call.
using Call = std::function<bool()>;
using CallFactory = std::function<Call(const std::shared_ptr<grpc::Channel>&)>;

CallFactory echo_call(std::size_t request_bytes, std::size_t reply_bytes) {
  return [=](const std::shared_ptr<grpc::Channel>& ch) -> Call {
    auto stub = std::shared_ptr<spg::bench::Echo::Stub>(spg::bench::Echo::NewStub(ch));
    spg::bench::EchoRequest req;
    req.set_payload(std::string(request_bytes, 'r'));
    req.set_reply_bytes(static_cast<std::uint32_t>(reply_bytes));
    return [stub, req] {
      grpc::ClientContext ctx;
      spg::bench::EchoReply reply;
      return stub->Echo(&ctx, req, &reply).ok();
    };
  };
}

template <typename Request, typename Reply, typename Method>
CallFactory spg_call(Request req, Method method) {
  return [=](const std::shared_ptr<grpc::Channel>& ch) -> Call {
    auto stub = std::shared_ptr<v1::Gripper::Stub>(v1::Gripper::NewStub(ch));
    return [stub, req, method] {
      grpc::ClientContext ctx;
      Reply reply;
      return ((*stub).*method)(&ctx, req, &reply).ok();
    };
  };
}

struct Latency {
  double p50 = NAN, p99 = NAN;
  double mean = NAN;  ///< what the throughput row sees: rare long calls weigh here, not in p50
};

/// p50, p99 and mean of `calls` sequential calls (after a warm-up), in microseconds.
Latency latency(const Call& call, int calls, Table& t) {
  for (int i = 0; i < 50; ++i) call();
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(calls));
  for (int i = 0; i < calls; ++i) {
    const auto a = Clock::now();
    if (!call()) {
      t.fail("a call failed");
      break;
    }
    us.push_back(us_between(a, Clock::now()));
  }
  double sum = 0.0;
  for (double v : us) sum += v;
  return {quantile(us, 0.5), quantile(us, 0.99),
          us.empty() ? NAN : sum / static_cast<double>(us.size())};
}

struct Throughput {
  double calls_per_s = NAN;
  double cpu_us_per_call = NAN;
};

Throughput throughput(const CallFactory& make, const std::string& address, pid_t server,
                      int threads, double seconds, Table& t) {
  std::vector<Call> calls;
  for (int i = 0; i < threads; ++i) calls.push_back(make(channel(address)));
  for (auto& c : calls) c();
  std::atomic<bool> go{false}, stop{false}, failed{false};
  std::atomic<long> total{0};
  std::vector<std::thread> pool;
  for (auto& c : calls) {
    pool.emplace_back([&, call = c] {
      while (!go.load()) std::this_thread::yield();
      long n = 0;
      while (!stop.load()) {
        if (!call()) failed = true;
        ++n;
      }
      total += n;
    });
  }
  const double cpu0 = process_cpu_s(server);
  const auto a = Clock::now();
  go = true;
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop = true;
  for (auto& th : pool) th.join();
  const double wall = us_between(a, Clock::now()) * 1e-6;
  const double cpu = process_cpu_s(server) - cpu0;
  if (failed) t.fail("a call failed under load");
  Throughput r;
  r.calls_per_s = static_cast<double>(total.load()) / wall;
  r.cpu_us_per_call = total.load() > 0 ? cpu * 1e6 / static_cast<double>(total.load()) : NAN;
  return r;
}

struct Pair {
  std::vector<double> spg, echo;
  double ratio() const { return median(spg) / median(echo); }
};

void latency_row(const std::string& work, const CallFactory& spg, const CallFactory& echo,
                 const std::string& spg_addr, const std::string& echo_addr, const Plan& p,
                 const std::string& goal, Table& t) {
  const Call s = spg(channel(spg_addr)), e = echo(channel(echo_addr));
  Pair p50, p99, mean;
  for (int r = 0; r < p.rounds; ++r) {
    const Latency es = latency(e, p.calls, t), ss = latency(s, p.calls, t);
    p50.echo.push_back(es.p50);
    p50.spg.push_back(ss.p50);
    p99.echo.push_back(es.p99);
    p99.spg.push_back(ss.p99);
    mean.echo.push_back(es.mean);
    mean.spg.push_back(ss.mean);
  }
  t.row(work + " p50", fmt("%.0f us", median(p50.spg)), fmt("echo %.0f us", median(p50.echo)),
        p50.ratio(), goal);
  t.row(work + " p99", fmt("%.0f us", median(p99.spg)), fmt("echo %.0f us", median(p99.echo)),
        p99.ratio(), "");
  t.row(work + " mean", fmt("%.0f us", median(mean.spg)), fmt("echo %.0f us", median(mean.echo)),
        mean.ratio(), "");
}

}  // namespace

int main(int argc, char** argv) try {
  const CommonArgs args = parse_common(argc, argv);
  std::string row = "all";
  for (std::size_t i = 0; i + 1 < args.rest.size(); ++i)
    if (args.rest[i] == "--row") row = args.rest[i + 1];
  Plan p;
  if (args.quick) p = Plan{1, 30, 0.1};
  std::printf(
      "[bench] rpc: %d rounds, %d calls per latency round, %.1f s per throughput window%s\n",
      p.rounds, p.calls, p.seconds, args.quick ? " (quick: figures not meaningful)" : "");

  spg::test::TempDir dir(args.work, "bench-rpc");
  spg::bench::EchoServer echo(dir.path(), echo_server_path());
  std::filesystem::create_directories(dir.path() / "spgd");
  spg::test::Daemon spgd(dir.path() / "spgd",
                         spg::test::DaemonOptions::for_object("medium", 200.0));
  Table t;

  // The reply sizes the echo stands in for.
  v1::GetStateResponse state;
  {
    grpc::ClientContext ctx;
    if (!v1::Gripper::NewStub(channel(spgd.address()))->GetState(&ctx, {}, &state).ok())
      t.fail("GetState failed");
  }
  const CallFactory get_state =
      spg_call<v1::GetStateRequest, v1::GetStateResponse>({}, &v1::Gripper::Stub::GetState);
  const CallFactory echo_state = echo_call(0, state.ByteSizeLong());

  if (row == "all" || row == "latency")
    latency_row("GetState", get_state, echo_state, spgd.address(), echo.address(), p, "<= 1.2x", t);
  if (row == "all" || row == "throughput") {
    for (int threads : {1, 4, 16}) {
      Pair calls, cpu;
      for (int r = 0; r < p.rounds; ++r) {
        const Throughput e =
            throughput(echo_state, echo.address(), echo.pid(), threads, p.seconds, t);
        const Throughput s =
            throughput(get_state, spgd.address(), spgd.pid(), threads, p.seconds, t);
        calls.echo.push_back(e.calls_per_s);
        calls.spg.push_back(s.calls_per_s);
        cpu.echo.push_back(e.cpu_us_per_call);
        cpu.spg.push_back(s.cpu_us_per_call);
      }
      t.row(fmt("GetState throughput, %d client threads", threads),
            fmt("%.0f calls/s", median(calls.spg)), fmt("echo %.0f calls/s", median(calls.echo)),
            calls.ratio(), ">= 0.8x");
      t.row(fmt("server CPU per GetState, %d client threads", threads),
            fmt("%.0f us", median(cpu.spg)), fmt("echo %.0f us", median(cpu.echo)), cpu.ratio(),
            "<= 1.5x");
    }
  }
  if (row == "all" || row == "grasp") {
    v1::SenseStiffnessResponse sensed;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    if (!v1::Gripper::NewStub(channel(spgd.address()))->SenseStiffness(&ctx, {}, &sensed).ok())
      t.fail("SenseStiffness (the profile the plan uses) failed");
    v1::GraspRequest req;
    req.set_target_force_n(1.0);
    req.set_dry_run(true);
    v1::GraspResponse planned;
    grpc::ClientContext gctx;
    const grpc::Status gs =
        v1::Gripper::NewStub(channel(spgd.address()))->Grasp(&gctx, req, &planned);
    if (!gs.ok()) t.fail("dry-run Grasp failed: " + gs.error_message());
    latency_row("dry-run Grasp",
                spg_call<v1::GraspRequest, v1::GraspResponse>(req, &v1::Gripper::Stub::Grasp),
                echo_call(req.ByteSizeLong(), planned.ByteSizeLong()), spgd.address(),
                echo.address(), p, "<= 2x", t);
  }
  t.print();
  if (spgd.stop() != 0) t.fail("spgd did not exit cleanly");
  return t.exit_code();
} catch (const std::exception& e) {
  std::fprintf(stderr, "spg-bench-rpc: %s\n", e.what());
  return 1;
}
