#pragma once
// Persistent store of spgd: SQLite (WAL) with models, profiles, templates and the operation log.
// Items are stored as serialized spg.v1 messages plus indexed columns. Every write is one
// transaction: a failed write leaves the stored data as it was. Thread safe (one connection,
// serialised by a mutex).
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "spg/v1/model.pb.h"
#include "spg/v1/profile.pb.h"

struct sqlite3;

namespace spg::server {

class Storage {
 public:
  /// Opens (creating if needed) the database at path (":memory:" for tests).
  /// Throws spg::Unavailable("STORAGE_UNAVAILABLE") when it cannot be opened or is not ours.
  explicit Storage(const std::string& path);
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;

  /// On the first start only (nothing seeded yet): stores this model as active and these
  /// templates, in one transaction. Returns true if it seeded.
  bool seed_if_new(v1::SpaModel model, const std::vector<v1::StiffnessTemplate>& templates);

  // Models. Ids are "model-<n>". get/set_active throw spg::NotFound("MODEL_NOT_FOUND").
  v1::SpaModel add_model(v1::SpaModel model, bool activate);
  v1::SpaModel get_model(const std::string& id) const;
  std::vector<v1::SpaModel> list_models() const;  ///< newest first, without rejected points
  /// Throws spg::FailedPrecondition("NO_ACTIVE_MODEL").
  v1::SpaModel active_model() const;
  v1::SpaModel set_active_model(const std::string& id);

  // Profiles. Ids are "profile-<n>". get throws NotFound("PROFILE_NOT_FOUND"); latest throws
  // FailedPrecondition("NO_PROFILE").
  v1::StiffnessProfile add_profile(v1::StiffnessProfile profile);
  v1::StiffnessProfile get_profile(const std::string& id) const;
  v1::StiffnessProfile latest_profile() const;
  std::optional<std::string> latest_profile_id() const;
  std::vector<v1::StiffnessProfile> list_profiles(std::uint32_t limit) const;  ///< newest first

  // Templates, keyed by label. put refuses existing labels unless replace:
  // FailedPrecondition("TEMPLATE_EXISTS"), nothing stored. get throws NotFound("TEMPLATE_NOT_FOUND").
  std::vector<v1::StiffnessTemplate> put_templates(std::vector<v1::StiffnessTemplate> templates,
                                                   bool replace);
  v1::StiffnessTemplate get_template(const std::string& label) const;
  std::vector<v1::StiffnessTemplate> list_templates() const;  ///< by label

  // Operation log. Ids are "op-<n>".
  std::string begin_operation(const std::string& name);
  void finish_operation(const std::string& id, const std::string& status_code,
                        const std::string& reason, const std::string& message,
                        const std::string& result_id);
  std::vector<v1::Operation> list_operations(std::uint32_t limit) const;  ///< newest first

 private:
  class Tx;
  std::optional<std::string> active_model_id_locked() const;

  mutable std::mutex mutex_;
  sqlite3* db_ = nullptr;
};

/// Milliseconds since the Unix epoch, now.
std::int64_t now_unix_ms();
/// Sets a Timestamp from Unix milliseconds.
void set_time(google::protobuf::Timestamp* t, std::int64_t unix_ms);

}  // namespace spg::server
