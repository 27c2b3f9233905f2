#include "spg/server/service.hpp"

#include <chrono>

#include "spg/server/status.hpp"

namespace spg::server {

CallContext call_context(grpc::ServerContext* ctx) {
  CallContext c;
  c.deadline_passed = [ctx] { return deadline_passed(ctx); };
  c.cancelled = [ctx] { return ctx->IsCancelled() || deadline_passed(ctx); };
  c.peer = ctx->peer();
  return c;
}

using grpc::Status;

Status GripperService::FitSPAModel(Ctx* c, const v1::FitSPAModelRequest* q,
                                   v1::FitSPAModelResponse* r) {
  return run_rpc(c, [&] { *r = ctl_.fit_model(*q, call_context(c)); });
}

Status GripperService::SenseStiffness(Ctx* c, const v1::SenseStiffnessRequest* q,
                                      v1::SenseStiffnessResponse* r) {
  return run_rpc(c, [&] { *r = ctl_.sense(*q, call_context(c)); });
}

Status GripperService::Grasp(Ctx* c, const v1::GraspRequest* q, v1::GraspResponse* r) {
  return run_rpc(c, [&] { *r = ctl_.grasp(*q, call_context(c)); });
}

Status GripperService::Release(Ctx* c, const v1::ReleaseRequest*, v1::ReleaseResponse* r) {
  return run_rpc(c, [&] { *r = ctl_.release(call_context(c)); });
}

Status GripperService::Stop(Ctx* c, const v1::StopRequest*, v1::StopResponse* r) {
  return run_rpc(c, [&] { *r = ctl_.stop(call_context(c)); });
}

Status GripperService::GetState(Ctx* c, const v1::GetStateRequest*, v1::GetStateResponse* r) {
  return run_rpc(c, [&] { *r->mutable_state() = ctl_.state(); });
}

Status GripperService::GetInfo(Ctx* c, const v1::GetInfoRequest*, v1::GetInfoResponse* r) {
  return run_rpc(c, [&] { *r = ctl_.info(); });
}

Status GripperService::ListModels(Ctx* c, const v1::ListModelsRequest*, v1::ListModelsResponse* r) {
  return run_rpc(c, [&] {
    for (auto& m : ctl_.storage().list_models()) *r->add_models() = std::move(m);
  });
}

Status GripperService::GetModel(Ctx* c, const v1::GetModelRequest* q, v1::SpaModel* r) {
  return run_rpc(c, [&] {
    *r = q->id().empty() ? ctl_.storage().active_model() : ctl_.storage().get_model(q->id());
  });
}

Status GripperService::SetActiveModel(Ctx* c, const v1::SetActiveModelRequest* q, v1::SpaModel* r) {
  return run_rpc(c, [&] { *r = ctl_.set_active_model(q->id(), call_context(c)); });
}

Status GripperService::ListProfiles(Ctx* c, const v1::ListProfilesRequest* q,
                                    v1::ListProfilesResponse* r) {
  return run_rpc(c, [&] {
    for (auto& p : ctl_.storage().list_profiles(q->limit())) *r->add_profiles() = std::move(p);
  });
}

Status GripperService::GetProfile(Ctx* c, const v1::GetProfileRequest* q, v1::StiffnessProfile* r) {
  return run_rpc(c, [&] {
    *r = q->id().empty() ? ctl_.storage().latest_profile() : ctl_.storage().get_profile(q->id());
  });
}

Status GripperService::ListTemplates(Ctx* c, const v1::ListTemplatesRequest*,
                                     v1::ListTemplatesResponse* r) {
  return run_rpc(c, [&] {
    for (auto& t : ctl_.storage().list_templates()) *r->add_templates() = std::move(t);
  });
}

Status GripperService::GetTemplate(Ctx* c, const v1::GetTemplateRequest* q,
                                   v1::StiffnessTemplate* r) {
  return run_rpc(c, [&] { *r = ctl_.storage().get_template(q->label()); });
}

Status GripperService::ImportTemplate(Ctx* c, const v1::ImportTemplateRequest* q,
                                      v1::ImportTemplateResponse* r) {
  return run_rpc(c, [&] { *r = ctl_.import_templates(*q, call_context(c)); });
}

Status GripperService::ListOperations(Ctx* c, const v1::ListOperationsRequest* q,
                                      v1::ListOperationsResponse* r) {
  return run_rpc(c, [&] {
    for (auto& o : ctl_.storage().list_operations(q->limit())) *r->add_operations() = std::move(o);
  });
}

}  // namespace spg::server
