#pragma once
// The roles of spgd's callers, ordered: each one may do everything the ones below it may.
//   observer  reads: state, info, lists, gets
//   operator  motions and model changes (sense, grasp, release, fit, activate, import), Stop,
//             the lease RPCs
//   admin     everything, also deletes and taking the lease from its holder
#include <optional>
#include <string>

namespace spg::access {

enum class Role { kNone = 0, kObserver = 1, kOperator = 2, kAdmin = 3 };

/// "none", "observer", "operator", "admin".
const char* role_name(Role role) noexcept;
/// The role spelled as role_name() spells it; nullopt for anything else.
std::optional<Role> parse_role(const std::string& name);
/// True when a caller with `have` may do what needs `need`.
constexpr bool allows(Role have, Role need) noexcept {
  return static_cast<int>(have) >= static_cast<int>(need) && have != Role::kNone;
}

/// Who is calling, as the access check established it.
struct Caller {
  std::string name;  ///< certificate CN/SAN, token name, or "anonymous"
  Role role = Role::kNone;
  std::string via;  ///< "certificate", "token" or "anonymous"
};

}  // namespace spg::access
