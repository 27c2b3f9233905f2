// libFuzzer target: one gRPC request straight into the Gripper service's handlers (server/api).
// Input: byte 0 picks the RPC (its index in the spg.v1.Gripper service descriptor, modulo the
// method count), byte 1 the access set-up (kLeases, kHoldLease, kExpire below), the rest is the
// serialized request (the bytes a client would send). Every RPC of the descriptor is reachable:
// rpcs() aborts when one has no entry in kRpcs (or an entry's types differ from the
// descriptor's), so a new RPC fails fuzz_inputs.requests until it is added here and given seeds
// (make_corpus.cpp). A fresh Controller per input (mock driver with a stepped clock and a large
// time scale, SQLite ":memory:" seeded as the daemon seeds it, a lease manager on a fixed
// clock), so every input reproduces on its own. SPG_FUZZ_VERBOSE=1 prints each status.
// Properties: no crash, hang or leak (libFuzzer and the sanitizers); every failure is a status
// whose message starts with "[REASON] " (UPPER_SNAKE) and is not INTERNAL (a bug); an OK unary
// call wrote a serializable response; an OK stream ended with exactly one result, a failed one
// wrote none.
#include "fuzz_requests.hpp"

#include <grpcpp/test/server_context_test_spouse.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "spg/api/service.hpp"
#include "spg/core/classify.hpp"
#include "spg/core/spa_model.hpp"
#include "spg/core/study_tables.hpp"
#include "spg/domain/controller.hpp"
#include "spg/drivers/mock.hpp"
#include "spg/storage/storage.hpp"

namespace {

using namespace spg;
using spg::fuzz_requests::kExpire;
using spg::fuzz_requests::kHeldLeasePlaceholder;
using spg::fuzz_requests::kHoldLease;
using spg::fuzz_requests::kLeases;

[[noreturn]] void fail(const char* what, const grpc::Status& s) {
  std::fprintf(stderr, "fuzz property violated: %s: code %d message \"%s\"\n", what,
               static_cast<int>(s.error_code()), s.error_message().c_str());
  std::abort();
}

/// "[UPPER_SNAKE] text".
bool has_reason(const std::string& m) {
  const std::size_t close = m.find("] ");
  if (m.empty() || m[0] != '[' || close == std::string::npos || close < 2) {
    return false;
  }
  for (std::size_t i = 1; i < close; ++i) {
    const char c = m[i];
    if (!(std::isupper(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c)) || c == '_')) {
      return false;
    }
  }
  return true;
}

/// A string field `lease_id` equal to kHeldLeasePlaceholder becomes the fixture's held lease (a
/// fuzzer cannot guess 128 random bits; RetainLease and ReturnLease would never succeed).
void substitute_lease(google::protobuf::Message* q, const std::string& held) {
  const auto* field = q->GetDescriptor()->FindFieldByName("lease_id");
  if (held.empty() || field == nullptr || field->is_repeated() ||
      field->type() != google::protobuf::FieldDescriptor::TYPE_STRING) {
    return;
  }
  const auto* reflection = q->GetReflection();
  if (reflection->GetString(*q, field) == kHeldLeasePlaceholder) {
    reflection->SetString(q, field, held);
  }
}

/// Stream events (a oneof of progress and result) have event_case().
template <class T, class = void>
struct IsEvent : std::false_type {};
template <class T>
struct IsEvent<T, std::void_t<decltype(std::declval<const T&>().event_case())>> : std::true_type {};

/// The request as gRPC would hand it over: Read parses the bytes (false if they do not parse).
/// Records what the handler wrote.
template <class Req, class Resp>
struct BytesStream {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  const std::string* held_lease = nullptr;
  std::size_t writes = 0;
  std::size_t results = 0;  ///< streams: events carrying the result
  bool last_is_result = false;
  bool serializable = true;
  bool Read(Req* q) {
    if (!q->ParseFromArray(data, static_cast<int>(size))) {
      return false;
    }
    substitute_lease(q, *held_lease);
    return true;
  }
  bool Write(const Resp& r) {
    ++writes;
    serializable = serializable && r.ByteSizeLong() < (std::size_t{1} << 31);
    if constexpr (IsEvent<Resp>::value) {
      last_is_result = r.event_case() == Resp::kResult;
      results += last_is_result ? 1 : 0;
    }
    return true;
  }
};

struct Fixture {
  std::chrono::steady_clock::time_point now{std::chrono::hours(1)};
  drivers::MockDriver driver;
  storage::Storage storage{":memory:"};
  access::LeaseManager leases{std::chrono::milliseconds(5000), [this] { return now; }};
  api::AccessControl access;
  std::unique_ptr<domain::Controller> controller;
  std::unique_ptr<api::GripperService> service;
  std::string held;  ///< the lease the caller holds ("" none)

  static drivers::MockConfig mock() {
    drivers::MockConfig c;
    c.clock = drivers::MockClockMode::kStepped;
    c.time_scale = 1e6;  // simulated seconds per real second of sleep
    c.seed = 3;
    return c;
  }
  static const std::vector<domain::StoredTemplate>& templates() {
    static const std::vector<domain::StoredTemplate> t = [] {
      std::vector<domain::StoredTemplate> v;
      for (auto& x : parse_compression_csv(study_compression_tests_csv())) {
        v.push_back({std::move(x), "builtin", 0});
      }
      return v;
    }();
    return t;
  }

  explicit Fixture(std::uint8_t mode)
      : driver(mock()), access(api::AccessSettings{}, (mode & kLeases) ? &leases : nullptr) {
    if (!driver.configure().ok || !driver.activate().ok) {
      std::abort();
    }
    domain::StoredModel builtin;
    builtin.model = default_srt_m3064_model();
    builtin.name = "builtin";
    builtin.source = "builtin";
    storage.seed_if_new(builtin, templates());
    controller = std::make_unique<domain::Controller>(domain::Settings{}, storage, driver, nullptr);
    service = std::make_unique<api::GripperService>(*controller, access);
    if ((mode & kLeases) && (mode & kHoldLease)) {
      held = leases.acquire("anonymous").id;  // the open caller's name (AccessSettings{})
      if (mode & kExpire) {
        now += leases.timeout() + std::chrono::milliseconds(1);
      }
    }
  }
};

using Call = grpc::Status (*)(Fixture&, grpc::ServerContext*, const char* method,
                              const std::uint8_t*, std::size_t);

template <class Req, class Resp>
grpc::Status unary(Fixture& f, grpc::ServerContext* ctx, const char*, const std::uint8_t* data,
                   std::size_t size) {
  BytesStream<Req, Resp> stream{data, size, &f.held};
  const grpc::Status s = f.service->serve<Req, Resp>(ctx, &stream);
  if (s.ok() && (stream.writes != 1 || !stream.serializable)) {
    fail("OK without one (serializable) response", s);
  }
  if (!s.ok() && stream.writes != 0) {
    fail("a response written with a failure", s);
  }
  return s;
}

template <class Req, class Event>
grpc::Status streamed(Fixture& f, grpc::ServerContext* ctx, const char* method,
                      const std::uint8_t* data, std::size_t size) {
  static_assert(IsEvent<Event>::value, "a stream's messages are events (progress or result)");
  BytesStream<Req, Event> stream{data, size, &f.held};
  const grpc::Status s = f.service->serve_stream<Req, Event>(ctx, &stream, method);
  if (s.ok() && (stream.results != 1 || !stream.last_is_result || !stream.serializable)) {
    fail("an OK stream that did not end with its one (serializable) result", s);
  }
  if (!s.ok() && stream.results != 0) {
    fail("a result written in a failed stream", s);
  }
  return s;
}

/// One RPC of the service: its name, the handler call and the message types it was written for
/// (compared with the descriptor's in rpcs()).
struct Rpc {
  const char* name = nullptr;
  Call call = nullptr;
  const google::protobuf::Descriptor* input = nullptr;
  const google::protobuf::Descriptor* output = nullptr;
  bool server_streaming = false;
};

template <class Req, class Resp>
Rpc unary_rpc(const char* name) {
  return {name, unary<Req, Resp>, Req::descriptor(), Resp::descriptor(), false};
}
template <class Req, class Event>
Rpc stream_rpc(const char* name) {
  return {name, streamed<Req, Event>, Req::descriptor(), Event::descriptor(), true};
}

const std::vector<Rpc>& known_rpcs() {
  using Empty = google::protobuf::Empty;
  static const std::vector<Rpc> rpcs{
      unary_rpc<v1::FitSPAModelRequest, v1::FitSPAModelResponse>("FitSPAModel"),
      unary_rpc<v1::SenseStiffnessRequest, v1::SenseStiffnessResponse>("SenseStiffness"),
      unary_rpc<v1::GraspRequest, v1::GraspResponse>("Grasp"),
      unary_rpc<v1::ReleaseRequest, v1::ReleaseResponse>("Release"),
      unary_rpc<v1::StopRequest, v1::StopResponse>("Stop"),
      unary_rpc<v1::GetStateRequest, v1::GetStateResponse>("GetState"),
      unary_rpc<v1::GetInfoRequest, v1::GetInfoResponse>("GetInfo"),
      unary_rpc<v1::ListModelsRequest, v1::ListModelsResponse>("ListModels"),
      unary_rpc<v1::GetModelRequest, v1::SpaModel>("GetModel"),
      unary_rpc<v1::SetActiveModelRequest, v1::SpaModel>("SetActiveModel"),
      unary_rpc<v1::ListProfilesRequest, v1::ListProfilesResponse>("ListProfiles"),
      unary_rpc<v1::GetProfileRequest, v1::StiffnessProfile>("GetProfile"),
      unary_rpc<v1::ListTemplatesRequest, v1::ListTemplatesResponse>("ListTemplates"),
      unary_rpc<v1::GetTemplateRequest, v1::StiffnessTemplate>("GetTemplate"),
      unary_rpc<v1::ImportTemplateRequest, v1::ImportTemplateResponse>("ImportTemplate"),
      unary_rpc<v1::ListOperationsRequest, v1::ListOperationsResponse>("ListOperations"),
      unary_rpc<v1::DeleteModelRequest, Empty>("DeleteModel"),
      unary_rpc<v1::DeleteProfileRequest, Empty>("DeleteProfile"),
      unary_rpc<v1::DeleteTemplateRequest, Empty>("DeleteTemplate"),
      unary_rpc<v1::CalibrateCameraRequest, v1::CalibrateCameraResponse>("CalibrateCamera"),
      unary_rpc<v1::AcquireLeaseRequest, v1::AcquireLeaseResponse>("AcquireLease"),
      unary_rpc<v1::RetainLeaseRequest, v1::RetainLeaseResponse>("RetainLease"),
      unary_rpc<v1::ReturnLeaseRequest, v1::ReturnLeaseResponse>("ReturnLease"),
      unary_rpc<v1::TakeLeaseRequest, v1::TakeLeaseResponse>("TakeLease"),
      stream_rpc<v1::FitSPAModelRequest, v1::FitSPAModelEvent>("FitSPAModelStream"),
      stream_rpc<v1::SenseStiffnessRequest, v1::SenseStiffnessEvent>("SenseStiffnessStream"),
      stream_rpc<v1::GraspRequest, v1::GraspEvent>("GraspStream"),
  };
  return rpcs;
}

/// The RPCs in the order of the service descriptor; aborts naming every method of the
/// descriptor without a matching entry in known_rpcs() and every entry the service lacks.
const std::vector<const Rpc*>& rpcs() {
  static const std::vector<const Rpc*> ordered = [] {
    const google::protobuf::ServiceDescriptor* service = fuzz_requests::gripper_service();
    std::vector<const Rpc*> v;
    bool ok = true;
    for (int i = 0; i < service->method_count(); ++i) {
      const google::protobuf::MethodDescriptor* m = service->method(i);
      const Rpc* found = nullptr;
      for (const Rpc& r : known_rpcs()) {
        if (m->name() == r.name) {
          found = &r;
        }
      }
      if (found == nullptr || found->input != m->input_type() ||
          found->output != m->output_type() || found->server_streaming != m->server_streaming() ||
          m->client_streaming()) {
        std::fprintf(stderr,
                     "fuzz_requests: RPC %s of %s is not reachable: add it (with its types) "
                     "to known_rpcs() in tests/fuzz_requests/fuzz_requests.cpp\n",
                     m->full_name().c_str(), service->full_name().c_str());
        ok = false;
      }
      v.push_back(found);
    }
    for (const Rpc& r : known_rpcs()) {
      if (service->FindMethodByName(r.name) == nullptr) {
        std::fprintf(stderr, "fuzz_requests: %s is not an RPC of %s\n", r.name,
                     service->full_name().c_str());
        ok = false;
      }
    }
    if (!ok) {
      std::abort();
    }
    return v;
  }();
  return ordered;
}

std::vector<fuzz_requests::RpcTally>& tallies() {
  static std::vector<fuzz_requests::RpcTally> t(rpcs().size());
  return t;
}

}  // namespace

namespace spg::fuzz_requests {

const std::vector<RpcTally>& rpc_tallies() { return tallies(); }

}  // namespace spg::fuzz_requests

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {
    spdlog::set_level(spdlog::level::off);
    google::protobuf::SetLogHandler(nullptr);  // "invalid UTF-8" on every such input
    return std::getenv("SPG_FUZZ_VERBOSE") == nullptr;
  }();
  const std::vector<const Rpc*>& all = rpcs();
  if (size < 2) {
    return 0;
  }
  const std::size_t index = data[0] % all.size();
  const Rpc& rpc = *all[index];
  Fixture f(data[1]);
  grpc::ServerContext ctx;  // no call: never cancelled, no deadline
  grpc::testing::ServerContextTestSpouse spouse(&ctx);
  if (!f.held.empty()) {
    spouse.AddClientMetadata(api::kLeaseMetadataKey, f.held);
  }
  const grpc::Status s = rpc.call(f, &ctx, rpc.name, data + 2, size - 2);
  fuzz_requests::RpcTally& tally = tallies()[index];
  ++tally.inputs;
  tally.ok += s.ok() ? 1 : 0;
  if (!quiet) {
    std::printf("  %s mode %u -> %d %s\n", rpc.name, static_cast<unsigned>(data[1]),
                static_cast<int>(s.error_code()), s.error_message().c_str());
  }
  if (!s.ok()) {
    if (!has_reason(s.error_message())) {
      fail("a failure without \"[REASON] \"", s);
    }
    if (s.error_code() == grpc::StatusCode::INTERNAL) {
      fail("INTERNAL (a bug)", s);
    }
  }
  return 0;
}
