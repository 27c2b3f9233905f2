#include "spg/access/roles.hpp"

namespace spg::access {

const char* role_name(Role role) noexcept {
  switch (role) {
    case Role::kNone:
      return "none";
    case Role::kObserver:
      return "observer";
    case Role::kOperator:
      return "operator";
    case Role::kAdmin:
      return "admin";
  }
  return "none";
}

std::optional<Role> parse_role(const std::string& name) {
  for (Role r : {Role::kNone, Role::kObserver, Role::kOperator, Role::kAdmin})
    if (name == role_name(r)) return r;
  return std::nullopt;
}

}  // namespace spg::access
