#pragma once
// Persistent store of spgd: SQLite (WAL) with models, profiles, templates, camera calibrations
// and the operation log (schema version 3; a version-1 or -2 database is migrated on open: its one
// active model becomes the active model of both fingers).
// Items are kept as serialised spg.v1 messages plus indexed columns, but the API speaks the
// domain's records (spg/domain/records.hpp). Every write is one transaction: a failed write leaves
// the stored data as it was. Thread safe (one connection, serialised by a mutex). The active model
// ids, the latest profile (id and record) and the last operation row are kept in memory by the
// writers, so state reads and plans never query; each finger's active model record is kept once
// read (until its finger's active model changes); statements are prepared once and reused.
// The rows of operations that store nothing (record_operation: dry-run plans) are written behind
// the call by one writer thread, in batches (docs/daemon.md, "Operation log").
//
// Ids are canonical: "model-<n>", "profile-<n>", "op-<n>" with n a decimal without leading zeros;
// any other spelling is not found. Listings are newest first (templates by label) and paged:
// page tokens are opaque strings handed back by the previous page.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "spg/domain/camera.hpp"
#include "spg/domain/records.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace spg::storage {

using domain::FingerSide;
using domain::OperationRecord;
using domain::Page;
using domain::PageRequest;
using domain::StoredCalibration;
using domain::StoredModel;
using domain::StoredProfile;
using domain::StoredTemplate;

class OperationQueue;
struct QueuedOperation;

/// How the rows of record_operation are written behind the call.
struct StorageOptions {
  /// Rows waiting for the writer; when full, record_operation writes them and its own row itself.
  std::size_t operation_queue_capacity = 4096;
  /// How long the writer lets rows gather after the first before one transaction writes them all
  /// (less once half the queue is used).
  std::chrono::milliseconds operation_gather{20};
  /// false (tests): no writer thread; the rows wait for a read, flush_operations or a full queue.
  bool operation_writer = true;
};

/// Page sizes: 0 asks for the default; more than the maximum is cut to the maximum.
inline constexpr std::uint32_t kDefaultPageSize = 100;
inline constexpr std::uint32_t kMaxPageSize = 1000;

class Storage {
 public:
  /// Opens (creating if needed) the database at path (":memory:" for tests).
  /// Throws spg::Unavailable("STORAGE_UNAVAILABLE") when it cannot be opened or is not ours.
  explicit Storage(const std::string& path, StorageOptions options = {});
  /// Writes the rows still queued (a clean stop loses no operation row).
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;

  /// On the first start only (nothing seeded yet): stores this model as active and these
  /// templates, in one transaction. Returns true if it seeded.
  bool seed_if_new(StoredModel model, const std::vector<StoredTemplate>& templates);

  // Models. get/set_active/delete throw spg::NotFound("MODEL_NOT_FOUND").
  /// With `operation_id`, that operation is closed OK with the new model's id in the same
  /// transaction: a daemon killed at any moment leaves either both or neither. `activate` makes
  /// it the active model of `side` (kBoth: of both fingers).
  StoredModel add_model(StoredModel model, bool activate, const std::string& operation_id = {},
                        FingerSide side = FingerSide::kBoth);
  StoredModel get_model(const std::string& id) const;
  Page<StoredModel> list_models(const PageRequest& page) const;  ///< without rejected points
  /// The active model of a finger (each finger has one; kBoth reads the left finger's), from
  /// memory after the first read. Throws spg::FailedPrecondition("NO_ACTIVE_MODEL").
  StoredModel active_model(FingerSide side = FingerSide::kLeft) const;
  std::optional<std::string> active_model_id(FingerSide side = FingerSide::kLeft) const;
  /// Makes the model the active one of `side` only; kBoth: of both fingers.
  StoredModel set_active_model(const std::string& id, FingerSide side = FingerSide::kBoth);
  /// Refuses a model active on either finger: FailedPrecondition("MODEL_ACTIVE").
  void delete_model(const std::string& id);

  // Profiles. get/delete throw NotFound("PROFILE_NOT_FOUND"); latest throws
  // FailedPrecondition("NO_PROFILE").
  /// `operation_id` as for add_model.
  StoredProfile add_profile(StoredProfile profile, const std::string& operation_id = {});
  StoredProfile get_profile(const std::string& id) const;
  StoredProfile latest_profile() const;  ///< from memory
  std::optional<std::string> latest_profile_id() const;
  Page<StoredProfile> list_profiles(const PageRequest& page) const;
  void delete_profile(const std::string& id);

  // Templates, keyed by label. put refuses existing labels unless replace:
  // FailedPrecondition("TEMPLATE_EXISTS"), nothing stored. get/delete throw
  // NotFound("TEMPLATE_NOT_FOUND").
  std::vector<StoredTemplate> put_templates(std::vector<StoredTemplate> templates, bool replace);
  StoredTemplate get_template(const std::string& label) const;
  std::vector<StoredTemplate> all_templates() const;  ///< by label
  Page<StoredTemplate> list_templates(const PageRequest& page) const;
  void delete_template(const std::string& label);
  std::size_t template_count() const;

  // Stereo camera calibrations ("calibration-<n>"; schema 2). get throws
  // NotFound("CALIBRATION_NOT_FOUND").
  /// `operation_id` as for add_model; `activate` makes it the active calibration.
  StoredCalibration add_calibration(StoredCalibration calibration, bool activate,
                                    const std::string& operation_id = {});
  StoredCalibration get_calibration(const std::string& id) const;
  /// The active calibration, if one was ever activated.
  std::optional<StoredCalibration> active_calibration() const;
  std::size_t calibration_count() const;

  // Operation log.
  std::string begin_operation(const std::string& name);
  /// An operation id, not yet written: record_operation() writes the whole row later (for an
  /// operation that stores nothing, e.g. a dry-run plan; a daemon killed before it is recorded
  /// leaves no row, and an unused id is a gap in the ids).
  std::string reserve_operation();
  /// Queues the complete row of a reserved operation for the writer thread and returns; with the
  /// queue full, writes the queued rows and this one at once (in order; throws as a write does).
  /// Every read of the log (list_operations, close_interrupted_operations) and flush_operations
  /// write the queued rows first; a kill -9 loses the rows still queued.
  void record_operation(const std::string& id, const std::string& name, std::int64_t start_ms,
                        const std::string& status_code, const std::string& reason,
                        const std::string& message, const std::string& result_id);
  void finish_operation(const std::string& id, const std::string& status_code,
                        const std::string& reason, const std::string& message,
                        const std::string& result_id);
  Page<OperationRecord> list_operations(const PageRequest& page) const;
  /// Writes every queued row now (one transaction); rows that cannot be written are logged and
  /// counted, never thrown.
  void flush_operations() const;
  /// Queued rows that could not be written (logged with spdlog; the stored data is unchanged).
  std::uint64_t operation_write_failures() const noexcept;
  /// Closes every operation left open by a daemon that died (kill -9, power loss) as
  /// "INTERRUPTED". Returns how many. Call once at start, before any new operation.
  int close_interrupted_operations();

 private:
  class Tx;
  void load_cache_locked();
  StoredModel get_model_locked(const std::string& id) const;
  bool is_active_locked(const std::string& id) const;
  void set_active_cache_locked(const std::string& id, FingerSide side);
  /// The prepared statement of `sql` (a string literal: its address is the key), reused.
  sqlite3_stmt* prepared(const char* sql) const;
  /// Writes the queued rows (under mutex_, so that a row taken is written before a reader runs).
  void write_queued_locked() const;
  void insert_operation_locked(const QueuedOperation& op) const;
  void writer_loop();

  mutable std::mutex mutex_;
  sqlite3* db_ = nullptr;
  std::optional<std::string> active_left_id_;   ///< cache, written under mutex_
  std::optional<std::string> active_right_id_;  ///< cache, written under mutex_
  /// The records of active_left_id_ / active_right_id_ once read (reset when they change).
  mutable std::shared_ptr<const StoredModel> active_left_model_, active_right_model_;
  std::optional<std::string> latest_profile_id_;         ///< cache, written under mutex_
  std::shared_ptr<const StoredProfile> latest_profile_;  ///< cache of that record
  std::optional<std::string> active_calibration_id_;     ///< cache, written under mutex_
  std::int64_t last_operation_row_ = 0;                  ///< highest row handed out
  mutable std::unordered_map<const char*, sqlite3_stmt*> statements_;
  const StorageOptions options_;
  std::unique_ptr<OperationQueue> queue_;                 ///< rows of record_operation
  mutable std::atomic<std::uint64_t> write_failures_{0};  ///< queued rows not written
  std::thread writer_;                                    ///< last: started once all else is
};

/// Milliseconds since the Unix epoch, now.
std::int64_t now_unix_ms();

}  // namespace spg::storage
