#pragma once
// The gRPC adapter. gRPC serves every method "streamed unary" (generated StreamedUnaryService:
// same service, methods and messages for clients, still the sync server's threads) so that the
// handler parses the request itself: bytes that are not a valid message (or a string field that
// is not UTF-8) are INVALID_ARGUMENT MALFORMED_REQUEST with the ErrorDetail trailer, not gRPC's
// bare INTERNAL. serve() reads, calls the typed handle() overload (converts the request with
// requests.hpp, calls the domain, converts the result) and writes the response, inside run_rpc()
// (status.hpp), which maps every failure. The *Stream methods (split streamed) do the same for
// the three long operations, writing each domain::Progress as it happens, then the result.
// Before reading, serve() runs the one access check (access.hpp: identity, the method's role, the
// lease) on the method's name.
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <type_traits>

#include "spg/api/access.hpp"
#include "spg/api/requests.hpp"
#include "spg/api/status.hpp"
#include "spg/domain/controller.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace spg::api {

/// Thrown when a request's bytes do not parse as `type_name`: INVALID_ARGUMENT MALFORMED_REQUEST.
[[noreturn]] void throw_malformed(const std::string& type_name);

class GripperService final : public v1::Gripper::StreamedService {
 public:
  /// Open access (every caller the anonymous admin, no leases): in-process tests, the fuzzer.
  explicit GripperService(domain::Controller& controller) : ctl_(controller), access_(open_) {}
  /// access must outlive the service.
  GripperService(domain::Controller& controller, const AccessControl& access)
      : ctl_(controller), access_(access) {}

  template <class Req, class Resp>
  using Stream = grpc::ServerUnaryStreamer<Req, Resp>;
  using Ctx = grpc::ServerContext;
  using Empty = google::protobuf::Empty;
  // What gRPC calls: check access, read, handle, write (serve below); method_of() names the
  // method of each request type for the access check.
#define SPG_API_UNARY(Method, Req, Resp)                                                       \
  grpc::Status Streamed##Method(Ctx* c, Stream<Req, Resp>* s) override { return serve(c, s); } \
  static constexpr const char* method_of(const Req*) { return #Method; }
  SPG_API_UNARY(FitSPAModel, v1::FitSPAModelRequest, v1::FitSPAModelResponse)
  SPG_API_UNARY(SenseStiffness, v1::SenseStiffnessRequest, v1::SenseStiffnessResponse)
  SPG_API_UNARY(Grasp, v1::GraspRequest, v1::GraspResponse)
  SPG_API_UNARY(Release, v1::ReleaseRequest, v1::ReleaseResponse)
  SPG_API_UNARY(Stop, v1::StopRequest, v1::StopResponse)
  SPG_API_UNARY(GetState, v1::GetStateRequest, v1::GetStateResponse)
  SPG_API_UNARY(GetInfo, v1::GetInfoRequest, v1::GetInfoResponse)
  SPG_API_UNARY(ListModels, v1::ListModelsRequest, v1::ListModelsResponse)
  SPG_API_UNARY(GetModel, v1::GetModelRequest, v1::SpaModel)
  SPG_API_UNARY(SetActiveModel, v1::SetActiveModelRequest, v1::SpaModel)
  SPG_API_UNARY(ListProfiles, v1::ListProfilesRequest, v1::ListProfilesResponse)
  SPG_API_UNARY(GetProfile, v1::GetProfileRequest, v1::StiffnessProfile)
  SPG_API_UNARY(ListTemplates, v1::ListTemplatesRequest, v1::ListTemplatesResponse)
  SPG_API_UNARY(GetTemplate, v1::GetTemplateRequest, v1::StiffnessTemplate)
  SPG_API_UNARY(ImportTemplate, v1::ImportTemplateRequest, v1::ImportTemplateResponse)
  SPG_API_UNARY(ListOperations, v1::ListOperationsRequest, v1::ListOperationsResponse)
  SPG_API_UNARY(DeleteModel, v1::DeleteModelRequest, Empty)
  SPG_API_UNARY(DeleteProfile, v1::DeleteProfileRequest, Empty)
  SPG_API_UNARY(DeleteTemplate, v1::DeleteTemplateRequest, Empty)
  SPG_API_UNARY(CalibrateCamera, v1::CalibrateCameraRequest, v1::CalibrateCameraResponse)
  SPG_API_UNARY(AcquireLease, v1::AcquireLeaseRequest, v1::AcquireLeaseResponse)
  SPG_API_UNARY(RetainLease, v1::RetainLeaseRequest, v1::RetainLeaseResponse)
  SPG_API_UNARY(ReturnLease, v1::ReturnLeaseRequest, v1::ReturnLeaseResponse)
  SPG_API_UNARY(TakeLease, v1::TakeLeaseRequest, v1::TakeLeaseResponse)
#undef SPG_API_UNARY
  template <class Req, class Event>
  using Split = grpc::ServerSplitStreamer<Req, Event>;
#define SPG_API_STREAM(Method, Req, Event)                                       \
  grpc::Status Streamed##Method##Stream(Ctx* c, Split<Req, Event>* s) override { \
    return serve_stream<Req, Event>(c, s, #Method "Stream");                     \
  }
  SPG_API_STREAM(FitSPAModel, v1::FitSPAModelRequest, v1::FitSPAModelEvent)
  SPG_API_STREAM(SenseStiffness, v1::SenseStiffnessRequest, v1::SenseStiffnessEvent)
  SPG_API_STREAM(Grasp, v1::GraspRequest, v1::GraspEvent)
#undef SPG_API_STREAM

  /// One unary call on any stream with `bool Read(Req*)` (false: the bytes do not parse) and
  /// `bool Write(const Resp&)`: gRPC's ServerUnaryStreamer, or the request fuzzer's bytes.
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
  template <class Req, class Resp>
  grpc::Status serve(Ctx* ctx, Stream<Req, Resp>* stream) noexcept {
    return serve<Req, Resp, Stream<Req, Resp>>(ctx, stream);
  }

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
  if (status.ok()) {  // false: the client has gone; nothing to do
    if constexpr (std::is_same_v<S, Stream<Req, Resp>>)
      stream->WriteLast(response, grpc::WriteOptions());  // sent with the status, as unary is
    else
      stream->Write(response);
  }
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
