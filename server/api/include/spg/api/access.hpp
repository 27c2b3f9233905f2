#pragma once
// Who may call what: the one rule table of spg.v1.Gripper (method -> role needed, lease needed)
// and the one check that GripperService::serve() runs before any handler. Identities come from
// a bearer token (metadata `authorization: Bearer <token>`, looked up hashed in the token file)
// or from a verified client certificate (CN, then each SAN, looked up in auth.identities); a
// caller with neither gets the anonymous role (admin when nothing is configured, the loopback
// Quick start; none otherwise). docs/security.md.
#include <grpcpp/grpcpp.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "spg/access/lease.hpp"
#include "spg/access/roles.hpp"
#include "spg/access/tokens.hpp"
#include "spg/v1/lease.pb.h"

namespace spg::api {

inline constexpr char kLeaseMetadataKey[] = "spg-lease";
inline constexpr char kAuthorizationKey[] = "authorization";

struct MethodRule {
  std::string_view method;  ///< as in the service ("Grasp")
  access::Role role;        ///< the least role that may call it
  bool needs_lease;         ///< when leases are enabled
};

/// Every method of spg.v1.Gripper. A method missing here is refused to everyone.
const std::vector<MethodRule>& method_rules();
/// The rule of a method; nullptr when there is none.
const MethodRule* find_rule(std::string_view method);

struct AccessSettings {
  bool tokens_enabled = false;  ///< a token file is configured
  access::TokenStore tokens;
  std::map<std::string, access::Role> identities;  ///< certificate CN/SAN -> role
  access::Role anonymous = access::Role::kAdmin;   ///< role of a caller without identity
};

class AccessControl {
 public:
  /// Open: every caller is the anonymous admin, no leases (in-process tests, the fuzzer).
  AccessControl() = default;
  /// leases: null when leases are disabled; else it must outlive this.
  AccessControl(AccessSettings settings, access::LeaseManager* leases);

  /// The caller of this call. Throws Unauthenticated (a wrong token, or no identity while the
  /// anonymous role is none).
  access::Caller identify(const grpc::ServerContext* ctx) const;
  /// identify(), then the method's rule: PermissionDenied naming the role needed, then (when
  /// leases are enabled and the method needs it) the lease in metadata `spg-lease`.
  access::Caller authorize(const grpc::ServerContext* ctx, std::string_view method) const;

  bool leases_enabled() const noexcept { return leases_ != nullptr; }
  /// The lease manager; throws FailedPrecondition LEASES_DISABLED when leases are off.
  access::LeaseManager& leases() const;
  /// For GetState.
  v1::LeaseState lease_state() const;

 private:
  AccessSettings settings_;
  access::LeaseManager* leases_ = nullptr;
};

v1::Lease to_proto(const access::Lease& lease);

}  // namespace spg::api
