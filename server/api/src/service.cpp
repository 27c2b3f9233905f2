#include "spg/api/service.hpp"

#include "spg/api/requests.hpp"
#include "spg/api/status.hpp"
#include "spg/wire/convert.hpp"

namespace spg::api {

domain::CallContext call_context(grpc::ServerContext* ctx,
                                 std::function<void(const domain::Progress&)> progress) {
  domain::CallContext c;
  c.progress = std::move(progress);
  c.deadline_passed = [ctx] { return deadline_passed(ctx); };
  c.cancelled = [ctx] { return ctx->IsCancelled() || deadline_passed(ctx); };
  c.peer = ctx->peer();
  return c;
}

using grpc::Status;

void throw_malformed(const std::string& type_name) {
  throw InvalidArgument("MALFORMED_REQUEST",
                        "the request is not a valid " + type_name +
                            " (bytes that do not parse, or a string field that is not UTF-8)");
}

namespace {

/// Appends a page of records to a repeated field and sets the next page token.
template <class Record, class Response, class Field>
void fill(const domain::Page<Record>& page, Response* r, Field* field) {
  field->Reserve(static_cast<int>(page.items.size()));
  for (const auto& item : page.items) *field->Add() = wire::to_proto(item);
  r->set_next_page_token(page.next_page_token);
}

}  // namespace

void GripperService::handle(Ctx* c, const v1::FitSPAModelRequest& q, v1::FitSPAModelResponse* r,
                            const ProgressFn& progress) {
  *r = to_response(ctl_.fit_model(to_command(q), call_context(c, progress)));
}

void GripperService::handle(Ctx* c, const v1::SenseStiffnessRequest& q,
                            v1::SenseStiffnessResponse* r, const ProgressFn& progress) {
  *r = to_response(ctl_.sense(to_command(q), call_context(c, progress)));
}

void GripperService::handle(Ctx* c, const v1::GraspRequest& q, v1::GraspResponse* r,
                            const ProgressFn& progress) {
  *r = to_response(ctl_.grasp(to_command(q), call_context(c, progress)));
}

void GripperService::handle(Ctx* c, const v1::ReleaseRequest&, v1::ReleaseResponse* r) {
  *r = to_response(ctl_.release(call_context(c)));
}

void GripperService::handle(Ctx* c, const v1::StopRequest&, v1::StopResponse* r) {
  *r = to_response(ctl_.stop(call_context(c)));
}

void GripperService::handle(Ctx*, const v1::GetStateRequest&, v1::GetStateResponse* r) {
  v1::GripperState state = to_proto(ctl_.state());
  *state.mutable_lease() = access_.lease_state();
  r->mutable_state()->Swap(&state);
}

void GripperService::handle(Ctx*, const v1::GetInfoRequest&, v1::GetInfoResponse* r) {
  *r = to_proto(ctl_.info());
  r->set_grpc_version(grpc::Version());
  r->set_protobuf_version(google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION));
}

void GripperService::handle(Ctx*, const v1::ListModelsRequest& q, v1::ListModelsResponse* r) {
  fill(ctl_.list_models(page_of(q.page_size(), q.page_token())), r, r->mutable_models());
}

void GripperService::handle(Ctx*, const v1::GetModelRequest& q, v1::SpaModel* r) {
  *r = wire::to_proto(ctl_.get_model(bounded("id", q.id())));
}

void GripperService::handle(Ctx* c, const v1::SetActiveModelRequest& q, v1::SpaModel* r) {
  *r = wire::to_proto(ctl_.set_active_model(
      bounded("id", q.id()), wire::finger_side_from_proto(q.side()), call_context(c)));
}

void GripperService::handle(Ctx*, const v1::ListProfilesRequest& q, v1::ListProfilesResponse* r) {
  fill(ctl_.list_profiles(page_of(q.page_size(), q.page_token(), q.limit())), r,
       r->mutable_profiles());
}

void GripperService::handle(Ctx*, const v1::GetProfileRequest& q, v1::StiffnessProfile* r) {
  *r = wire::to_proto(ctl_.get_profile(bounded("id", q.id())));
}

void GripperService::handle(Ctx*, const v1::ListTemplatesRequest& q, v1::ListTemplatesResponse* r) {
  fill(ctl_.list_templates(page_of(q.page_size(), q.page_token())), r, r->mutable_templates());
}

void GripperService::handle(Ctx*, const v1::GetTemplateRequest& q, v1::StiffnessTemplate* r) {
  *r = wire::to_proto(ctl_.get_template(bounded("label", q.label())));
}

void GripperService::handle(Ctx* c, const v1::ImportTemplateRequest& q,
                            v1::ImportTemplateResponse* r) {
  for (const auto& t : ctl_.import_templates(templates_of(q), q.replace(), call_context(c)))
    *r->add_templates() = wire::to_proto(t);
}

void GripperService::handle(Ctx*, const v1::ListOperationsRequest& q,
                            v1::ListOperationsResponse* r) {
  fill(ctl_.list_operations(page_of(q.page_size(), q.page_token(), q.limit())), r,
       r->mutable_operations());
}

void GripperService::handle(Ctx* c, const v1::DeleteModelRequest& q, Empty*) {
  ctl_.delete_model(bounded("id", q.id()), call_context(c));
}

void GripperService::handle(Ctx* c, const v1::DeleteProfileRequest& q, Empty*) {
  ctl_.delete_profile(bounded("id", q.id()), call_context(c));
}

void GripperService::handle(Ctx* c, const v1::DeleteTemplateRequest& q, Empty*) {
  ctl_.delete_template(bounded("label", q.label()), call_context(c));
}

void GripperService::handle(Ctx* c, const v1::CalibrateCameraRequest& q,
                            v1::CalibrateCameraResponse* r) {
  *r = to_response(ctl_.calibrate_camera(to_command(q), call_context(c)));
}

void GripperService::handle(Ctx* c, const v1::AcquireLeaseRequest&, v1::AcquireLeaseResponse* r) {
  *r->mutable_lease() = to_proto(access_.leases().acquire(access_.identify(c).name));
}

void GripperService::handle(Ctx* c, const v1::RetainLeaseRequest& q, v1::RetainLeaseResponse* r) {
  *r->mutable_lease() = to_proto(
      access_.leases().retain(access_.identify(c).name, bounded("lease_id", q.lease_id())));
}

void GripperService::handle(Ctx* c, const v1::ReturnLeaseRequest& q, v1::ReturnLeaseResponse*) {
  access_.leases().give_back(access_.identify(c).name, bounded("lease_id", q.lease_id()));
}

void GripperService::handle(Ctx* c, const v1::TakeLeaseRequest&, v1::TakeLeaseResponse* r) {
  std::string previous;
  *r->mutable_lease() = to_proto(access_.leases().take(access_.identify(c).name, &previous));
  r->set_previous_holder(previous);
}

}  // namespace spg::api
