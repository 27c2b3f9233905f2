#pragma once
// The gRPC adapter. The unary methods are plain sync unary methods whose request and response are
// gRPC's raw grpc::ByteBuffer (the same paths, messages and sync threads for clients; the request
// arrives with the call and the response goes out with the status in one batch) so that the
// handler parses the request itself: bytes that are not a valid message (or a string field that
// is not UTF-8) are INVALID_ARGUMENT MALFORMED_REQUEST with the ErrorDetail trailer, not gRPC's
// bare INTERNAL. serve() runs the one access check (access.hpp: identity, the method's role, the
// lease) on the method's name, then parses (RawUnary::Read), calls the typed handle() overload
// (converts the request with requests.hpp, calls the domain, converts the result) and serializes
// the response (RawUnary::Write), inside run_rpc() (status.hpp), which maps every failure. The
// *Stream methods (split streamed, as the generated SplitStreamedService serves them) do the same
// for the three long operations, writing each domain::Progress as it happens, then the result.
// The service registers its methods itself (grpc::Service::AddMethod, the generated method
// handlers' types); the constructor checks them against spg.v1.Gripper's descriptor.
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <cstddef>
#include <functional>

#include "spg/api/access.hpp"
#include "spg/api/requests.hpp"
#include "spg/api/status.hpp"
#include "spg/domain/controller.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace spg::api {

/// Thrown when a request's bytes do not parse as `type_name`: INVALID_ARGUMENT MALFORMED_REQUEST.
[[noreturn]] void throw_malformed(const std::string& type_name);

// Every unary method: its name, request and response.
#define SPG_API_UNARY_METHODS(X)                                              \
  X(FitSPAModel, v1::FitSPAModelRequest, v1::FitSPAModelResponse)             \
  X(SenseStiffness, v1::SenseStiffnessRequest, v1::SenseStiffnessResponse)    \
  X(Grasp, v1::GraspRequest, v1::GraspResponse)                               \
  X(Release, v1::ReleaseRequest, v1::ReleaseResponse)                         \
  X(Stop, v1::StopRequest, v1::StopResponse)                                  \
  X(GetState, v1::GetStateRequest, v1::GetStateResponse)                      \
  X(GetInfo, v1::GetInfoRequest, v1::GetInfoResponse)                         \
  X(ListModels, v1::ListModelsRequest, v1::ListModelsResponse)                \
  X(GetModel, v1::GetModelRequest, v1::SpaModel)                              \
  X(SetActiveModel, v1::SetActiveModelRequest, v1::SpaModel)                  \
  X(ListProfiles, v1::ListProfilesRequest, v1::ListProfilesResponse)          \
  X(GetProfile, v1::GetProfileRequest, v1::StiffnessProfile)                  \
  X(ListTemplates, v1::ListTemplatesRequest, v1::ListTemplatesResponse)       \
  X(GetTemplate, v1::GetTemplateRequest, v1::StiffnessTemplate)               \
  X(ImportTemplate, v1::ImportTemplateRequest, v1::ImportTemplateResponse)    \
  X(ListOperations, v1::ListOperationsRequest, v1::ListOperationsResponse)    \
  X(DeleteModel, v1::DeleteModelRequest, google::protobuf::Empty)             \
  X(DeleteProfile, v1::DeleteProfileRequest, google::protobuf::Empty)         \
  X(DeleteTemplate, v1::DeleteTemplateRequest, google::protobuf::Empty)       \
  X(CalibrateCamera, v1::CalibrateCameraRequest, v1::CalibrateCameraResponse) \
  X(AcquireLease, v1::AcquireLeaseRequest, v1::AcquireLeaseResponse)          \
  X(RetainLease, v1::RetainLeaseRequest, v1::RetainLeaseResponse)             \
  X(ReturnLease, v1::ReturnLeaseRequest, v1::ReturnLeaseResponse)             \
  X(TakeLease, v1::TakeLeaseRequest, v1::TakeLeaseResponse)
// Every streamed operation: the unary method's name (the stream is Method "Stream"), request
// and event.
#define SPG_API_STREAM_METHODS(X)                                       \
  X(FitSPAModel, v1::FitSPAModelRequest, v1::FitSPAModelEvent)          \
  X(SenseStiffness, v1::SenseStiffnessRequest, v1::SenseStiffnessEvent) \
  X(Grasp, v1::GraspRequest, v1::GraspEvent)

class GripperService final : public grpc::Service {
 public:
  /// Open access (every caller the anonymous admin, no leases): in-process tests, the fuzzer.
  explicit GripperService(domain::Controller& controller);
  /// access must outlive the service.
  GripperService(domain::Controller& controller, const AccessControl& access);

  using Ctx = grpc::ServerContext;
  using Empty = google::protobuf::Empty;
  template <class Req, class Event>
  using Split = grpc::ServerSplitStreamer<Req, Event>;

  /// A unary call's request and response as gRPC's raw unary handler hands them over. Read
  /// parses the request bytes (false: they do not parse, or there are none); Write serializes
  /// the response (false: it cannot be serialized).
  class RawUnary {
   public:
    RawUnary(const grpc::ByteBuffer* request, grpc::ByteBuffer* response)
        : request_(request), response_(response) {}
    bool Read(google::protobuf::MessageLite* message) const;
    bool Write(const google::protobuf::MessageLite& message);

   private:
    const grpc::ByteBuffer* request_;
    grpc::ByteBuffer* response_;
  };

  // method_of() names the method of each request type for the access check.
#define SPG_API_METHOD_OF(Method, Req, Resp) \
  static constexpr const char* method_of(const Req*) { return #Method; }
  SPG_API_UNARY_METHODS(SPG_API_METHOD_OF)
#undef SPG_API_METHOD_OF

  /// One unary call on any stream with `bool Read(Req*)` (false: the bytes do not parse) and
  /// `bool Write(const Resp&)`: RawUnary (what gRPC calls), or the request fuzzer's bytes.
  /// The response is written only when the status is OK.
  template <class Req, class Resp, class S>
  grpc::Status serve(Ctx* ctx, S* stream) noexcept;
  /// One streamed operation: reads the request, writes an Event{progress} per domain step and
  /// then Event{result}; a failure ends the stream with the mapped status.
  template <class Req, class Event, class S>
  grpc::Status serve_stream(Ctx* ctx, S* stream, const char* method) noexcept;

  /// Calls of this service running now (the daemon's shutdown waits for them, not for idle
  /// connections).
  std::size_t in_flight() const noexcept { return in_flight_.load(); }

 private:
  /// Registers every method of spg.v1.Gripper; throws std::logic_error when the descriptor has
  /// a method this service does not serve (or serves with another kind).
  void add_methods();

  /// Counts a call in in_flight_ while it runs.
  struct Counted {
    std::atomic<std::size_t>& n;
    explicit Counted(std::atomic<std::size_t>& count) : n(count) { ++n; }
    ~Counted() { --n; }
    Counted(const Counted&) = delete;
    Counted& operator=(const Counted&) = delete;
  };
  using ProgressFn = std::function<void(const domain::Progress&)>;

  // The typed handlers: convert, call the domain, convert. They throw; serve() maps. The
  // operations also take a follower of their progress (the *Stream methods).
  void handle(Ctx* c, const v1::FitSPAModelRequest& q, v1::FitSPAModelResponse* r,
              const ProgressFn& progress = {});
  void handle(Ctx* c, const v1::SenseStiffnessRequest& q, v1::SenseStiffnessResponse* r,
              const ProgressFn& progress = {});
  void handle(Ctx* c, const v1::GraspRequest& q, v1::GraspResponse* r,
              const ProgressFn& progress = {});
  void handle(Ctx* c, const v1::ReleaseRequest& q, v1::ReleaseResponse* r);
  void handle(Ctx* c, const v1::StopRequest& q, v1::StopResponse* r);
  void handle(Ctx* c, const v1::GetStateRequest& q, v1::GetStateResponse* r);
  void handle(Ctx* c, const v1::GetInfoRequest& q, v1::GetInfoResponse* r);
  void handle(Ctx* c, const v1::ListModelsRequest& q, v1::ListModelsResponse* r);
  void handle(Ctx* c, const v1::GetModelRequest& q, v1::SpaModel* r);
  void handle(Ctx* c, const v1::SetActiveModelRequest& q, v1::SpaModel* r);
  void handle(Ctx* c, const v1::ListProfilesRequest& q, v1::ListProfilesResponse* r);
  void handle(Ctx* c, const v1::GetProfileRequest& q, v1::StiffnessProfile* r);
  void handle(Ctx* c, const v1::ListTemplatesRequest& q, v1::ListTemplatesResponse* r);
  void handle(Ctx* c, const v1::GetTemplateRequest& q, v1::StiffnessTemplate* r);
  void handle(Ctx* c, const v1::ImportTemplateRequest& q, v1::ImportTemplateResponse* r);
  void handle(Ctx* c, const v1::ListOperationsRequest& q, v1::ListOperationsResponse* r);
  void handle(Ctx* c, const v1::DeleteModelRequest& q, Empty* r);
  void handle(Ctx* c, const v1::DeleteProfileRequest& q, Empty* r);
  void handle(Ctx* c, const v1::DeleteTemplateRequest& q, Empty* r);
  void handle(Ctx* c, const v1::CalibrateCameraRequest& q, v1::CalibrateCameraResponse* r);
  void handle(Ctx* c, const v1::AcquireLeaseRequest& q, v1::AcquireLeaseResponse* r);
  void handle(Ctx* c, const v1::RetainLeaseRequest& q, v1::RetainLeaseResponse* r);
  void handle(Ctx* c, const v1::ReturnLeaseRequest& q, v1::ReturnLeaseResponse* r);
  void handle(Ctx* c, const v1::TakeLeaseRequest& q, v1::TakeLeaseResponse* r);

  domain::Controller& ctl_;
  AccessControl open_;
  const AccessControl& access_;
  std::atomic<std::size_t> in_flight_{0};
};

template <class Req, class Resp, class S>
grpc::Status GripperService::serve(Ctx* ctx, S* stream) noexcept {
  const Counted counted(in_flight_);
  Resp response;
  const grpc::Status status = run_rpc(ctx, [&] {
    access_.authorize(ctx, method_of(static_cast<const Req*>(nullptr)));
    Req request;
    if (!stream->Read(&request)) throw_malformed(Req::default_instance().GetTypeName());
    handle(ctx, request, &response);
  });
  // Sent with the status in one batch. A response that cannot be serialized (over 2 GiB) is not
  // sent: the client's call fails.
  if (status.ok()) stream->Write(response);
  return status;
}

template <class Req, class Event, class S>
grpc::Status GripperService::serve_stream(Ctx* ctx, S* stream, const char* method) noexcept {
  const Counted counted(in_flight_);
  return run_rpc(ctx, [&] {
    access_.authorize(ctx, method);  // the same one check as serve()
    Req request;
    if (!stream->Read(&request)) throw_malformed(Req::default_instance().GetTypeName());
    Event last;
    // The domain calls this on this thread while the motion runs; a failed write means the
    // client has gone, which the call's cancellation reports to the motion.
    handle(ctx, request, last.mutable_result(), [stream](const domain::Progress& p) {
      Event event;
      *event.mutable_progress() = to_proto(p);
      stream->Write(event);
    });
    stream->Write(last);
  });
}

/// The call's cancellation (client cancel or deadline) and peer, for the domain, and who follows
/// its progress (empty: nobody).
domain::CallContext call_context(grpc::ServerContext* ctx,
                                 std::function<void(const domain::Progress&)> progress = {});

}  // namespace spg::api
