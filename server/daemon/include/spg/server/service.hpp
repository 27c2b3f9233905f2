#pragma once
// The gRPC adapter: each handler is one call through run_rpc() into the Controller.
#include <grpcpp/grpcpp.h>

#include "spg/server/controller.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace spg::server {

class GripperService final : public v1::Gripper::Service {
 public:
  explicit GripperService(Controller& controller) : ctl_(controller) {}

  using Ctx = grpc::ServerContext;
  grpc::Status FitSPAModel(Ctx* c, const v1::FitSPAModelRequest* q, v1::FitSPAModelResponse* r) override;
  grpc::Status SenseStiffness(Ctx* c, const v1::SenseStiffnessRequest* q,
                              v1::SenseStiffnessResponse* r) override;
  grpc::Status Grasp(Ctx* c, const v1::GraspRequest* q, v1::GraspResponse* r) override;
  grpc::Status Release(Ctx* c, const v1::ReleaseRequest* q, v1::ReleaseResponse* r) override;
  grpc::Status Stop(Ctx* c, const v1::StopRequest* q, v1::StopResponse* r) override;
  grpc::Status GetState(Ctx* c, const v1::GetStateRequest* q, v1::GetStateResponse* r) override;
  grpc::Status GetInfo(Ctx* c, const v1::GetInfoRequest* q, v1::GetInfoResponse* r) override;
  grpc::Status ListModels(Ctx* c, const v1::ListModelsRequest* q, v1::ListModelsResponse* r) override;
  grpc::Status GetModel(Ctx* c, const v1::GetModelRequest* q, v1::SpaModel* r) override;
  grpc::Status SetActiveModel(Ctx* c, const v1::SetActiveModelRequest* q, v1::SpaModel* r) override;
  grpc::Status ListProfiles(Ctx* c, const v1::ListProfilesRequest* q,
                            v1::ListProfilesResponse* r) override;
  grpc::Status GetProfile(Ctx* c, const v1::GetProfileRequest* q, v1::StiffnessProfile* r) override;
  grpc::Status ListTemplates(Ctx* c, const v1::ListTemplatesRequest* q,
                             v1::ListTemplatesResponse* r) override;
  grpc::Status GetTemplate(Ctx* c, const v1::GetTemplateRequest* q, v1::StiffnessTemplate* r) override;
  grpc::Status ImportTemplate(Ctx* c, const v1::ImportTemplateRequest* q,
                              v1::ImportTemplateResponse* r) override;
  grpc::Status ListOperations(Ctx* c, const v1::ListOperationsRequest* q,
                              v1::ListOperationsResponse* r) override;

 private:
  Controller& ctl_;
};

/// The call's cancellation (client cancel or deadline) and peer, for the controller.
CallContext call_context(grpc::ServerContext* ctx);

}  // namespace spg::server
