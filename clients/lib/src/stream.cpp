// The *Stream calls: progress to the caller's function as it arrives, then the result.
#include "client_impl.hpp"

namespace spg::client {
namespace {

template <class Response, class Event, class Request, class Method>
Response follow(v1::Gripper::Stub& stub, Method method, const Request& request,
                std::chrono::milliseconds timeout, const ProgressFn& progress) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  auto reader = (stub.*method)(&context, request);
  Event event;
  Response result;
  bool have_result = false;
  while (reader->Read(&event)) {
    if (event.has_progress() && progress) progress(event.progress());
    if (event.has_result()) {
      result = event.result();
      have_result = true;
    }
  }
  const grpc::Status status = reader->Finish();
  if (!status.ok()) throw error_of(status, context);
  if (!have_result)
    throw RpcError(grpc::StatusCode::INTERNAL, "[NO_RESULT] the stream ended without a result",
                   v1::ErrorDetail{});
  return result;
}

}  // namespace

v1::FitSPAModelResponse Client::fit_model(const v1::FitSPAModelRequest& request,
                                          const ProgressFn& progress) const {
  return follow<v1::FitSPAModelResponse, v1::FitSPAModelEvent>(
      *impl_->stub, &v1::Gripper::Stub::FitSPAModelStream, request, options_.timeout, progress);
}

v1::SenseStiffnessResponse Client::sense(const v1::SenseStiffnessRequest& request,
                                         const ProgressFn& progress) const {
  return follow<v1::SenseStiffnessResponse, v1::SenseStiffnessEvent>(
      *impl_->stub, &v1::Gripper::Stub::SenseStiffnessStream, request, options_.timeout, progress);
}

v1::GraspResponse Client::grasp(const v1::GraspRequest& request, const ProgressFn& progress) const {
  return follow<v1::GraspResponse, v1::GraspEvent>(*impl_->stub, &v1::Gripper::Stub::GraspStream,
                                                   request, options_.timeout, progress);
}

}  // namespace spg::client
