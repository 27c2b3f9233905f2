#include "spg/client/client.hpp"

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "client_impl.hpp"
#include "status_names.hpp"

namespace spg::client {
namespace {

constexpr const char* kErrorTrailer = "spg-error-bin";

/// Reason in a "[REASON] text" message, empty if the message does not start that way.
std::string bracket_reason(const std::string& message) {
  if (message.size() < 3 || message[0] != '[') return {};
  const auto end = message.find(']');
  if (end == std::string::npos || end == 1) return {};
  return message.substr(1, end - 1);
}

v1::ErrorDetail detail_of(const grpc::Status& status, const grpc::ClientContext& context) {
  v1::ErrorDetail detail;
  const auto& trailers = context.GetServerTrailingMetadata();
  const auto it = trailers.find(kErrorTrailer);
  if (it != trailers.end()) {
    detail.ParseFromArray(it->second.data(), static_cast<int>(it->second.size()));
  }
  if (detail.reason().empty()) detail.set_reason(bracket_reason(status.error_message()));
  return detail;
}

}  // namespace

const char* status_code_name(grpc::StatusCode code) { return v1::status_code_name(code); }

RpcError::RpcError(grpc::StatusCode code, std::string status_message, v1::ErrorDetail detail,
                   std::string status_details)
    : std::runtime_error(std::string(status_code_name(code)) + ": " + status_message),
      code_(code),
      status_message_(std::move(status_message)),
      detail_(std::move(detail)),
      status_details_(std::move(status_details)) {}

RpcError error_of(const grpc::Status& status, const grpc::ClientContext& context) {
  return RpcError(status.error_code(), status.error_message(), detail_of(status, context),
                  status.error_details());
}

std::string describe(const RpcError& error) {
  std::string text = error.code_name();
  std::string message = error.status_message();
  const std::string prefix = bracket_reason(message);
  if (!prefix.empty()) {
    message.erase(0, prefix.size() + 2);
    if (!message.empty() && message[0] == ' ') message.erase(0, 1);
  }
  const std::string& reason = error.reason().empty() ? prefix : error.reason();
  if (!reason.empty()) text += ": " + reason;
  if (!message.empty()) text += ": " + message;
  const std::string& field = error.detail().field();
  if (!field.empty() && message.find(field) == std::string::npos) text += " (field " + field + ")";
  return text;
}

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::shared_ptr<grpc::ChannelCredentials> credentials(const ClientOptions& o) {
  if (!o.tls()) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions ssl;
  if (!o.ca_file.empty()) ssl.pem_root_certs = read_file(o.ca_file);
  if (o.cert_file.empty() != o.key_file.empty())
    throw std::runtime_error("a client certificate needs its key (--cert and --key together)");
  if (!o.cert_file.empty()) {
    ssl.pem_cert_chain = read_file(o.cert_file);
    ssl.pem_private_key = read_file(o.key_file);
  }
  return grpc::SslCredentials(ssl);
}

template <class Response, class Request, class Method>
Response invoke(v1::Gripper::Stub& stub, Method method, const Request& request,
                const ClientOptions& options) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + options.timeout);
  // Added by hand, not as call credentials: those are refused on a plaintext loopback channel.
  if (!options.token.empty()) context.AddMetadata("authorization", "Bearer " + options.token);
  if (!options.lease_id.empty()) context.AddMetadata("spg-lease", options.lease_id);
  Response response;
  const grpc::Status status = (stub.*method)(&context, request, &response);
  if (!status.ok()) throw error_of(status, context);
  return response;
}

}  // namespace

#define SPG_CALL(Response, Method, request) \
  invoke<v1::Response>(*impl_->stub, &v1::Gripper::Stub::Method, request, options_)

Client::Client(ClientOptions options)
    : options_(std::move(options)), impl_(std::make_shared<Impl>()) {
  impl_->channel = grpc::CreateChannel(options_.address, credentials(options_));
  impl_->stub = v1::Gripper::NewStub(impl_->channel);
}

Client::~Client() = default;
Client::Client(const Client&) = default;
Client& Client::operator=(const Client&) = default;
Client::Client(Client&&) noexcept = default;
Client& Client::operator=(Client&&) noexcept = default;

Client Client::with_timeout(std::chrono::milliseconds timeout) const {
  Client copy(*this);
  copy.options_.timeout = timeout;
  return copy;
}

Client Client::with_lease(std::string lease_id) const {
  Client copy(*this);
  copy.options_.lease_id = std::move(lease_id);
  return copy;
}

bool Client::wait_connected() const {
  return impl_->channel->WaitForConnected(std::chrono::system_clock::now() + options_.timeout);
}

v1::FitSPAModelResponse Client::fit_model(const v1::FitSPAModelRequest& request) const {
  return SPG_CALL(FitSPAModelResponse, FitSPAModel, request);
}
v1::CalibrateCameraResponse Client::calibrate_camera(
    const v1::CalibrateCameraRequest& request) const {
  return SPG_CALL(CalibrateCameraResponse, CalibrateCamera, request);
}
v1::SenseStiffnessResponse Client::sense(const v1::SenseStiffnessRequest& request) const {
  return SPG_CALL(SenseStiffnessResponse, SenseStiffness, request);
}
v1::GraspResponse Client::grasp(const v1::GraspRequest& request) const {
  return SPG_CALL(GraspResponse, Grasp, request);
}
v1::ReleaseResponse Client::release() const {
  return SPG_CALL(ReleaseResponse, Release, v1::ReleaseRequest{});
}
v1::StopResponse Client::stop() const { return SPG_CALL(StopResponse, Stop, v1::StopRequest{}); }
v1::GetStateResponse Client::get_state() const {
  return SPG_CALL(GetStateResponse, GetState, v1::GetStateRequest{});
}
v1::GetInfoResponse Client::get_info() const {
  return SPG_CALL(GetInfoResponse, GetInfo, v1::GetInfoRequest{});
}
v1::ListModelsResponse Client::list_models() const {
  return SPG_CALL(ListModelsResponse, ListModels, v1::ListModelsRequest{});
}
v1::SpaModel Client::get_model(const std::string& id) const {
  v1::GetModelRequest request;
  request.set_id(id);
  return SPG_CALL(SpaModel, GetModel, request);
}
v1::SpaModel Client::set_active_model(const std::string& id, v1::FingerSide side) const {
  v1::SetActiveModelRequest request;
  request.set_id(id);
  request.set_side(side);
  return SPG_CALL(SpaModel, SetActiveModel, request);
}
v1::ListProfilesResponse Client::list_profiles(unsigned limit) const {
  v1::ListProfilesRequest request;
  request.set_limit(limit);
  return SPG_CALL(ListProfilesResponse, ListProfiles, request);
}
v1::StiffnessProfile Client::get_profile(const std::string& id) const {
  v1::GetProfileRequest request;
  request.set_id(id);
  return SPG_CALL(StiffnessProfile, GetProfile, request);
}
v1::ListTemplatesResponse Client::list_templates() const {
  return SPG_CALL(ListTemplatesResponse, ListTemplates, v1::ListTemplatesRequest{});
}
v1::StiffnessTemplate Client::get_template(const std::string& label) const {
  v1::GetTemplateRequest request;
  request.set_label(label);
  return SPG_CALL(StiffnessTemplate, GetTemplate, request);
}
v1::ImportTemplateResponse Client::import_template(const v1::ImportTemplateRequest& request) const {
  return SPG_CALL(ImportTemplateResponse, ImportTemplate, request);
}
v1::ListOperationsResponse Client::list_operations(unsigned limit) const {
  v1::ListOperationsRequest request;
  request.set_limit(limit);
  return SPG_CALL(ListOperationsResponse, ListOperations, request);
}

v1::Lease Client::acquire_lease() const {
  return SPG_CALL(AcquireLeaseResponse, AcquireLease, v1::AcquireLeaseRequest{}).lease();
}
v1::Lease Client::retain_lease(const std::string& lease_id) const {
  v1::RetainLeaseRequest request;
  request.set_lease_id(lease_id);
  return SPG_CALL(RetainLeaseResponse, RetainLease, request).lease();
}
void Client::return_lease(const std::string& lease_id) const {
  v1::ReturnLeaseRequest request;
  request.set_lease_id(lease_id);
  SPG_CALL(ReturnLeaseResponse, ReturnLease, request);
}
v1::TakeLeaseResponse Client::take_lease() const {
  return SPG_CALL(TakeLeaseResponse, TakeLease, v1::TakeLeaseRequest{});
}

#undef SPG_CALL

std::string read_token_file(const std::string& path) {
  std::string token = read_file(path);
  const auto first = token.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw std::runtime_error("the token file " + path + " is empty");
  token.erase(0, first);
  token.erase(token.find_last_not_of(" \t\r\n") + 1);
  return token;
}

struct LeaseKeeper::State {
  Client client;
  v1::Lease lease;
  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
  std::thread thread;
};

LeaseKeeper::LeaseKeeper(const Client& client) {
  const v1::Lease lease = client.acquire_lease();
  state_.reset(new State{client.with_lease(lease.id()), lease, {}, {}, false, {}});
  State* s = state_.get();
  const auto period = std::chrono::milliseconds(std::max<std::uint32_t>(lease.timeout_ms() / 3, 1));
  s->thread = std::thread([s, period] {
    std::unique_lock<std::mutex> lock(s->mutex);
    while (!s->wake.wait_for(lock, period, [s] { return s->stopping; })) {
      try {
        s->client.retain_lease(s->lease.id());
      } catch (const RpcError&) {  // lost (expired, taken): the next motion says so
        return;
      }
    }
  });
}

LeaseKeeper::~LeaseKeeper() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->stopping = true;
  }
  state_->wake.notify_all();
  state_->thread.join();
  try {
    state_->client.return_lease(state_->lease.id());
  } catch (const RpcError&) {  // already expired or taken: nothing to give back
  }
}

const Client& LeaseKeeper::client() const { return state_->client; }
const v1::Lease& LeaseKeeper::lease() const noexcept { return state_->lease; }

}  // namespace spg::client
