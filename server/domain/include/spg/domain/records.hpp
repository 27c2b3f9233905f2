#pragma once
// What the daemon stores and lists, as plain value types (the storage keeps them as serialised
// messages inside, but speaks these). Times are Unix milliseconds.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spg/core/classify.hpp"
#include "spg/core/sensing.hpp"
#include "spg/core/spa_model.hpp"

namespace spg::domain {

/// A finger of the gripper, or both (issue 11: a model per finger). kBoth is what a request
/// without a side means: both fingers, the behaviour from before per-finger models.
enum class FingerSide { kBoth, kLeft, kRight };

inline const char* to_string(FingerSide side) noexcept {
  switch (side) {
    case FingerSide::kLeft:
      return "left";
    case FingerSide::kRight:
      return "right";
    case FingerSide::kBoth:
      break;
  }
  return "both";
}

/// A stored model keeps at most this many rejected points (the rest are counted).
inline constexpr std::size_t kMaxStoredRejected = 1000;

struct StoredModel {
  std::string id;  ///< "model-<n>"
  std::string name;
  std::string source;  ///< "builtin", "table", "rig"
  SpaModel model;
  std::vector<RejectedPoint> rejected;  ///< points left out of the fit (at most kMaxStoredRejected)
  std::uint32_t rejected_omitted = 0;   ///< further rejected points, counted but not kept
  std::int64_t created_unix_ms = 0;
  bool active = false;  ///< active on at least one finger
};

struct StoredProfile {
  std::string id;  ///< "profile-<n>"
  std::string name;
  std::string model_id;  ///< the SPA model sensing used
  StiffnessProfile profile;
  Classification classification;
  std::int64_t created_unix_ms = 0;
  /// 0: as sensed; n: the n-th revision of `revised_from` by the online estimate of the
  /// closed-loop grasp `revised_by_operation` (docs/planning.md, "Online estimate").
  std::uint32_t revision = 0;
  std::string revised_from;
  std::string revised_by_operation;
  std::uint32_t estimator_updates = 0;
};

struct StoredTemplate {
  StiffnessTemplate tmpl;
  std::string source;  ///< "builtin", "import", "mock_compression_test"
  std::int64_t created_unix_ms = 0;
};

struct OperationRecord {
  std::string id;    ///< "op-<n>"
  std::string name;  ///< RPC name
  std::int64_t start_unix_ms = 0;
  std::optional<std::int64_t> end_unix_ms;
  std::string status_code;  ///< canonical code name, "INTERRUPTED" if the daemon died during it
  std::string reason;
  std::string message;
  std::string result_id;
};

/// One page of a listing (AIP-158): `next_page_token` is empty on the last page.
template <class T>
struct Page {
  std::vector<T> items;
  std::string next_page_token;
};

/// Where a listing starts and how much it returns.
struct PageRequest {
  std::uint32_t page_size = 0;  ///< 0: the listing's default
  std::string page_token;       ///< from a previous Page; empty: the first page
};

}  // namespace spg::domain
