#include "spg/api/access.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "spg/core/error.hpp"
#include "spg/wire/convert.hpp"

namespace spg::api {
namespace {

using access::Role;

std::string metadata(const grpc::ServerContext* ctx, const char* key) {
  const auto& md = ctx->client_metadata();
  const auto it = md.find(key);
  return it == md.end() ? std::string() : std::string(it->second.data(), it->second.size());
}

std::int64_t unix_ms_in(std::chrono::milliseconds from_now) {
  const auto t = std::chrono::system_clock::now() + from_now;
  return std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
}

}  // namespace

const std::vector<MethodRule>& method_rules() {
  static const std::vector<MethodRule> rules{
      // reads
      {"GetState", Role::kObserver, false},
      {"GetInfo", Role::kObserver, false},
      {"ListModels", Role::kObserver, false},
      {"GetModel", Role::kObserver, false},
      {"ListProfiles", Role::kObserver, false},
      {"GetProfile", Role::kObserver, false},
      {"ListTemplates", Role::kObserver, false},
      {"GetTemplate", Role::kObserver, false},
      {"ListOperations", Role::kObserver, false},
      // motions and model changes
      {"FitSPAModel", Role::kOperator, true},
      {"SenseStiffness", Role::kOperator, true},
      {"Grasp", Role::kOperator, true},
      {"Release", Role::kOperator, true},
      {"SetActiveModel", Role::kOperator, true},
      {"ImportTemplate", Role::kOperator, true},
      {"CalibrateCamera", Role::kOperator, true},
      {"FitSPAModelStream", Role::kOperator, true},
      {"SenseStiffnessStream", Role::kOperator, true},
      {"GraspStream", Role::kOperator, true},
      // E-Stop semantics: any operator, never the lease
      {"Stop", Role::kOperator, false},
      {"AcquireLease", Role::kOperator, false},
      {"RetainLease", Role::kOperator, false},
      {"ReturnLease", Role::kOperator, false},
      // admin
      {"TakeLease", Role::kAdmin, false},
      {"DeleteModel", Role::kAdmin, true},
      {"DeleteProfile", Role::kAdmin, true},
      {"DeleteTemplate", Role::kAdmin, true},
  };
  return rules;
}

const MethodRule* find_rule(std::string_view method) {
  for (const auto& r : method_rules())
    if (r.method == method) return &r;
  return nullptr;
}

AccessControl::AccessControl(AccessSettings settings, access::LeaseManager* leases)
    : settings_(std::move(settings)), leases_(leases) {}

access::Caller AccessControl::identify(const grpc::ServerContext* ctx) const {
  const std::string auth = metadata(ctx, kAuthorizationKey);
  if (!auth.empty()) {
    static const std::string kBearer = "Bearer ";
    if (auth.compare(0, kBearer.size(), kBearer) != 0)
      throw Unauthenticated("TOKEN_INVALID", "the authorization metadata must be 'Bearer <token>'");
    if (!settings_.tokens_enabled)
      throw Unauthenticated("TOKEN_INVALID", "this daemon accepts no tokens (no auth.token_file)");
    if (auto caller = settings_.tokens.find(auth.substr(kBearer.size()))) return *caller;
    throw Unauthenticated("TOKEN_INVALID", "the bearer token is not valid");
  }
  if (!settings_.identities.empty()) {
    const auto auth_ctx = ctx->auth_context();
    if (auth_ctx && auth_ctx->IsPeerAuthenticated()) {
      std::string first;
      for (const char* property : {"x509_common_name", "x509_subject_alternative_name"}) {
        for (const auto& value : auth_ctx->FindPropertyValues(property)) {
          const std::string name(value.data(), value.size());
          if (first.empty()) first = name;
          const auto it = settings_.identities.find(name);
          if (it != settings_.identities.end()) return {name, it->second, "certificate"};
        }
      }
      return {first, Role::kNone, "certificate"};
    }
  }
  if (settings_.anonymous == Role::kNone)
    throw Unauthenticated("UNAUTHENTICATED",
                          "no identity: present a client certificate or a bearer token");
  return {"anonymous", settings_.anonymous, "anonymous"};
}

access::Caller AccessControl::authorize(const grpc::ServerContext* ctx,
                                        std::string_view method) const {
  access::Caller caller;
  try {
    caller = identify(ctx);
  } catch (const Unauthenticated& e) {
    spdlog::warn("refused {} from {}: {}", method, ctx->peer(), e.what());
    throw;
  }
  const MethodRule* rule = find_rule(method);
  const std::string m(method);
  if (rule == nullptr) {
    spdlog::error("refused {}: the method has no access rule", method);
    throw PermissionDenied("NO_ACCESS_RULE", m + " has no access rule: refused to everyone");
  }
  if (!access::allows(caller.role, rule->role)) {
    spdlog::warn("refused {} to '{}' ({}, role {}): needs {}", method, caller.name, caller.via,
                 access::role_name(caller.role), access::role_name(rule->role));
    throw PermissionDenied("ROLE_REQUIRED",
                           m + " needs the role '" + access::role_name(rule->role) + "'; '" +
                               caller.name + "' has '" + access::role_name(caller.role) + "'");
  }
  if (rule->needs_lease && leases_ != nullptr)
    leases_->require(caller.name, metadata(ctx, kLeaseMetadataKey));
  return caller;
}

access::LeaseManager& AccessControl::leases() const {
  if (leases_ == nullptr)
    throw FailedPrecondition("LEASES_DISABLED", "leases are not enabled (config leases.enabled)");
  return *leases_;
}

v1::LeaseState AccessControl::lease_state() const {
  v1::LeaseState s;
  s.set_enabled(leases_ != nullptr);
  if (leases_ == nullptr) return s;
  const access::LeaseStatus st = leases_->status();
  s.set_holder(st.holder);
  s.set_expired(st.expired);
  if (st.held) wire::set_time(s.mutable_expire_time(), unix_ms_in(st.remaining));
  return s;
}

v1::Lease to_proto(const access::Lease& lease) {
  v1::Lease l;
  l.set_id(lease.id);
  l.set_holder(lease.holder);
  wire::set_time(l.mutable_expire_time(), unix_ms_in(lease.remaining));
  l.set_timeout_ms(static_cast<std::uint32_t>(lease.remaining.count()));
  return l;
}

}  // namespace spg::api
