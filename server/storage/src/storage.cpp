#include "spg/storage/storage.hpp"

#include <spdlog/spdlog.h>
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <utility>

#include "operation_queue.hpp"
#include "spg/core/error.hpp"
#include "spg/wire/convert.hpp"
#include "spg/wire/convert_camera.hpp"

namespace spg::storage {
namespace {

/// 1: models, profiles, templates, operations. 2: + camera calibrations (migrated from 1).
/// 3: an active model per finger, meta keys 'active_model_id_left' / '_right' (migrated from 1
/// and 2: the one 'active_model_id' becomes both fingers').
constexpr int kSchemaVersion = 3;

/// Migration of the active model to per-finger keys (versions 1 and 2 -> 3); the old key goes
/// once its value is copied. Nothing else changes.
const char* const kMigrateActiveModelV3 = R"sql(
INSERT OR REPLACE INTO meta(key, value)
  SELECT 'active_model_id_left', value FROM meta WHERE key='active_model_id';
INSERT OR REPLACE INTO meta(key, value)
  SELECT 'active_model_id_right', value FROM meta WHERE key='active_model_id';
DELETE FROM meta WHERE key='active_model_id';
)sql";

const char* const kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS models(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, source TEXT NOT NULL,
  created_ms INTEGER NOT NULL, body BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS profiles(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, model_id TEXT NOT NULL,
  created_ms INTEGER NOT NULL, body BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS templates(
  label TEXT PRIMARY KEY, source TEXT NOT NULL, created_ms INTEGER NOT NULL, body BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS operations(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, start_ms INTEGER NOT NULL,
  end_ms INTEGER, status_code TEXT, reason TEXT, message TEXT, result_id TEXT);
)sql";

/// Schema 2 (also the migration from 1): stereo camera calibrations; the active one's id is the
/// meta key 'active_calibration_id'.
const char* const kSchemaV2 = R"sql(
CREATE TABLE IF NOT EXISTS calibrations(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, source TEXT NOT NULL,
  created_ms INTEGER NOT NULL, body BLOB NOT NULL);
)sql";

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw Error("STORAGE_ERROR", what + ": " + (db ? sqlite3_errmsg(db) : "no database"));
}

/// One prepared statement: its own (finalized at the end) or a reused one (reset at the end).
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail(db, "prepare");
  }
  Stmt(sqlite3* db, sqlite3_stmt* reused) : db_(db), stmt_(reused), owned_(false) {}
  ~Stmt() {
    if (owned_) {
      sqlite3_finalize(stmt_);
    } else {
      sqlite3_reset(stmt_);
      sqlite3_clear_bindings(stmt_);
    }
  }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind_blob(int i, const std::string& v) {
    check(sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind(int i, std::int64_t v) {
    check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  /// true: a row is available.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, "step");
  }
  void run() { (void)step(); }
  std::int64_t int64(int col) const { return sqlite3_column_int64(stmt_, col); }
  bool is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::string text(int col) const {
    const auto* p = sqlite3_column_blob(stmt_, col);
    const int n = sqlite3_column_bytes(stmt_, col);
    return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n))
             : std::string();
  }

 private:
  void check(int rc) const {
    if (rc != SQLITE_OK) fail(db_, "bind");
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  bool owned_ = true;
};

void exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown";
    sqlite3_free(err);
    throw Error("STORAGE_ERROR", std::string("exec: ") + msg);
  }
}

template <typename Msg>
Msg parse(const std::string& blob, const char* what) {
  Msg m;
  if (!m.ParseFromString(blob))
    throw Error("STORAGE_CORRUPT", std::string("cannot decode ") + what);
  return m;
}

/// The row of a canonical id ("model-12"); -1 for any other spelling ("model-012", "model-+1").
std::int64_t parse_id(const std::string& id, const std::string& prefix) {
  if (id.size() <= prefix.size() || id.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = id.substr(prefix.size());
  if (digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  if (digits[0] == '0') return -1;
  return std::stoll(digits);
}

std::int64_t page_limit(const PageRequest& page) {
  return page.page_size == 0 ? kDefaultPageSize : std::min(page.page_size, kMaxPageSize);
}

/// Rows below the token's (newest first); the token is the last row returned.
std::int64_t row_token(const PageRequest& page) {
  if (page.page_token.empty()) return INT64_MAX;
  const std::int64_t row = parse_id("p-" + page.page_token, "p-");
  if (row < 0)
    throw InvalidField("page_token", "INVALID_PAGE_TOKEN",
                       "page_token is not one this "
                       "listing handed out");
  return row;
}

template <class T>
void finish_page(Page<T>& page, std::int64_t limit, std::int64_t last_row) {
  if (static_cast<std::int64_t>(page.items.size()) == limit && last_row > 1)
    page.next_page_token = std::to_string(last_row);
}

}  // namespace

/// BEGIN IMMEDIATE .. COMMIT, rolled back unless committed.
class Storage::Tx {
 public:
  explicit Tx(sqlite3* db) : db_(db) { exec(db_, "BEGIN IMMEDIATE"); }
  ~Tx() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Tx(const Tx&) = delete;
  Tx& operator=(const Tx&) = delete;
  void commit() {
    exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

std::int64_t now_unix_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

Storage::Storage(const std::string& path, StorageOptions options)
    : options_(options),
      queue_(std::make_unique<OperationQueue>(options.operation_queue_capacity)) {
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw Unavailable("STORAGE_UNAVAILABLE", "cannot open '" + path + "': " + msg);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    exec(db_, "PRAGMA journal_mode=WAL");
    exec(db_, "PRAGMA synchronous=NORMAL");
    exec(db_, "PRAGMA foreign_keys=ON");
    Tx tx(db_);
    exec(db_, kSchema);
    exec(db_, kSchemaV2);
    Stmt get(db_, "SELECT value FROM meta WHERE key='schema_version'");
    if (get.step()) {
      const std::string version = get.text(0);
      if (version == "1" || version == "2") {
        // 1 -> 2: the calibrations table (created above); 2 -> 3: per-finger active models.
        exec(db_, kMigrateActiveModelV3);
        Stmt up(db_, "UPDATE meta SET value=? WHERE key='schema_version'");
        up.bind(1, std::to_string(kSchemaVersion)).run();
      } else if (version != std::to_string(kSchemaVersion)) {
        throw Error("STORAGE_ERROR", "schema version " + version + " is not supported");
      }
    } else {
      Stmt put(db_, "INSERT INTO meta(key, value) VALUES('schema_version', ?)");
      put.bind(1, std::to_string(kSchemaVersion)).run();
    }
    tx.commit();
    load_cache_locked();
  } catch (const Error& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw Unavailable("STORAGE_UNAVAILABLE", "cannot use '" + path + "': " + e.what());
  }
  if (options_.operation_writer) writer_ = std::thread([this] { writer_loop(); });
}

Storage::~Storage() {
  queue_->stop();
  if (writer_.joinable()) writer_.join();
  try {
    flush_operations();  // what the writer had not taken yet
  } catch (const std::exception& e) {
    spdlog::error("operation log: cannot write the queued rows at close: {}", e.what());
  }
  for (auto& kv : statements_) sqlite3_finalize(kv.second);
  sqlite3_close(db_);
}

sqlite3_stmt* Storage::prepared(const char* sql) const {
  auto& s = statements_[sql];
  if (!s && sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK) {
    statements_.erase(sql);
    fail(db_, "prepare");
  }
  return s;
}

void Storage::load_cache_locked() {
  active_left_model_.reset();
  active_right_model_.reset();
  Stmt left(db_, "SELECT value FROM meta WHERE key='active_model_id_left'");
  active_left_id_.reset();
  if (left.step()) active_left_id_ = left.text(0);
  Stmt right(db_, "SELECT value FROM meta WHERE key='active_model_id_right'");
  active_right_id_.reset();
  if (right.step()) active_right_id_ = right.text(0);
  Stmt cal(db_, "SELECT value FROM meta WHERE key='active_calibration_id'");
  active_calibration_id_.reset();
  if (cal.step()) active_calibration_id_ = cal.text(0);
  Stmt last(db_, "SELECT id, body FROM profiles ORDER BY id DESC LIMIT 1");
  latest_profile_id_.reset();
  latest_profile_.reset();
  if (last.step()) {
    latest_profile_id_ = "profile-" + std::to_string(last.int64(0));
    latest_profile_ = std::make_shared<const StoredProfile>(
        wire::stored_profile_from_proto(parse<v1::StiffnessProfile>(last.text(1), "profile")));
  }
  // AUTOINCREMENT: rows are never reused, also those of deleted operations; nor is a reserved
  // row not yet recorded (hence the max with the counter).
  Stmt ops(db_,
           "SELECT MAX(COALESCE((SELECT seq FROM sqlite_sequence WHERE name='operations'), 0), "
           "COALESCE((SELECT MAX(id) FROM operations), 0))");
  if (ops.step()) last_operation_row_ = std::max(last_operation_row_, ops.int64(0));
}

namespace {

/// Inserts a model row and its body; returns the stored record (not yet active).
StoredModel insert_model(sqlite3* db, StoredModel model, std::int64_t now) {
  Stmt ins(db, "INSERT INTO models(name, source, created_ms, body) VALUES(?, ?, ?, x'')");
  ins.bind(1, model.name).bind(2, model.source).bind(3, now).run();
  const std::int64_t row = sqlite3_last_insert_rowid(db);
  model.id = "model-" + std::to_string(row);
  model.active = false;
  model.created_unix_ms = now;
  Stmt body(db, "UPDATE models SET body=? WHERE id=?");
  body.bind_blob(1, wire::to_proto(model).SerializeAsString()).bind(2, row).run();
  return model;
}

void put_template(sqlite3* db, const StoredTemplate& t) {
  Stmt put(db, "INSERT OR REPLACE INTO templates(label, source, created_ms, body) VALUES(?,?,?,?)");
  put.bind(1, t.tmpl.label).bind(2, t.source).bind(3, t.created_unix_ms);
  put.bind_blob(4, wire::to_proto(t).SerializeAsString()).run();
}

/// Closes an operation OK with its result (inside the caller's transaction).
void close_ok(sqlite3* db, const std::string& operation_id, const std::string& result_id) {
  if (operation_id.empty()) return;
  Stmt up(db,
          "UPDATE operations SET end_ms=?, status_code='OK', reason='', message='', "
          "result_id=? WHERE id=?");
  up.bind(1, now_unix_ms()).bind(2, result_id).bind(3, parse_id(operation_id, "op-")).run();
}

void set_active(sqlite3* db, const std::string& id, FingerSide side) {
  if (side != FingerSide::kRight) {
    Stmt act(db, "INSERT OR REPLACE INTO meta(key, value) VALUES('active_model_id_left', ?)");
    act.bind(1, id).run();
  }
  if (side != FingerSide::kLeft) {
    Stmt act(db, "INSERT OR REPLACE INTO meta(key, value) VALUES('active_model_id_right', ?)");
    act.bind(1, id).run();
  }
}

StoredModel decode_model(const std::string& blob) {
  return wire::stored_model_from_proto(parse<v1::SpaModel>(blob, "model"));
}

}  // namespace

bool Storage::seed_if_new(StoredModel model, const std::vector<StoredTemplate>& templates) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  Stmt seeded(db_, "SELECT value FROM meta WHERE key='seeded'");
  if (seeded.step()) return false;
  const std::int64_t now = now_unix_ms();
  const StoredModel stored = insert_model(db_, std::move(model), now);
  set_active(db_, stored.id, FingerSide::kBoth);
  for (auto t : templates) {
    t.created_unix_ms = now;
    put_template(db_, t);
  }
  Stmt mark(db_, "INSERT INTO meta(key, value) VALUES('seeded', '1')");
  mark.run();
  tx.commit();
  set_active_cache_locked(stored.id, FingerSide::kBoth);
  return true;
}

bool Storage::is_active_locked(const std::string& id) const {
  return active_left_id_ == id || active_right_id_ == id;
}

void Storage::set_active_cache_locked(const std::string& id, FingerSide side) {
  if (side != FingerSide::kRight) {
    active_left_id_ = id;
    active_left_model_.reset();
  }
  if (side != FingerSide::kLeft) {
    active_right_id_ = id;
    active_right_model_.reset();
  }
}

StoredModel Storage::add_model(StoredModel model, bool activate, const std::string& operation_id,
                               FingerSide side) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  StoredModel stored = insert_model(db_, std::move(model), now_unix_ms());
  if (activate) set_active(db_, stored.id, side);
  close_ok(db_, operation_id, stored.id);
  tx.commit();
  if (activate) set_active_cache_locked(stored.id, side);
  stored.active = activate;
  return stored;
}

StoredModel Storage::get_model_locked(const std::string& id) const {
  Stmt get(db_, prepared("SELECT body FROM models WHERE id=?"));
  get.bind(1, parse_id(id, "model-"));
  if (!get.step()) throw NotFound("MODEL_NOT_FOUND", "no model '" + id + "'");
  StoredModel m = decode_model(get.text(0));
  m.active = is_active_locked(m.id);
  return m;
}

StoredModel Storage::get_model(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return get_model_locked(id);
}

Page<StoredModel> Storage::list_models(const PageRequest& page) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t limit = page_limit(page);
  Stmt all(db_, "SELECT id, body FROM models WHERE id < ? ORDER BY id DESC LIMIT ?");
  all.bind(1, row_token(page)).bind(2, limit);
  Page<StoredModel> out;
  std::int64_t last = 0;
  while (all.step()) {
    last = all.int64(0);
    StoredModel m = decode_model(all.text(1));
    m.active = is_active_locked(m.id);
    m.rejected.clear();
    out.items.push_back(std::move(m));
  }
  finish_page(out, limit, last);
  return out;
}

std::optional<std::string> Storage::active_model_id(FingerSide side) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return side == FingerSide::kRight ? active_right_id_ : active_left_id_;
}

StoredModel Storage::active_model(FingerSide side) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& id = side == FingerSide::kRight ? active_right_id_ : active_left_id_;
  if (!id)
    throw FailedPrecondition(
        "NO_ACTIVE_MODEL",
        std::string("no SPA model is active for the ") +
            domain::to_string(side == FingerSide::kRight ? FingerSide::kRight : FingerSide::kLeft) +
            " finger");
  // A model's record never changes and an active model cannot be deleted; the cache is reset
  // whenever the finger's active model changes (set_active_cache_locked, load_cache_locked).
  auto& cached = side == FingerSide::kRight ? active_right_model_ : active_left_model_;
  if (!cached) cached = std::make_shared<const StoredModel>(get_model_locked(*id));
  return *cached;
}

StoredModel Storage::set_active_model(const std::string& id, FingerSide side) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  StoredModel m = get_model_locked(id);  // NotFound for an unknown or non-canonical id
  set_active(db_, m.id, side);
  tx.commit();
  set_active_cache_locked(m.id, side);
  m.active = true;
  return m;
}

void Storage::delete_model(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  const StoredModel m = get_model_locked(id);
  if (m.active)
    throw FailedPrecondition("MODEL_ACTIVE",
                             "model '" + id + "' is active: activate another first");
  Stmt del(db_, "DELETE FROM models WHERE id=?");
  del.bind(1, parse_id(id, "model-")).run();
  tx.commit();
}

StoredProfile Storage::add_profile(StoredProfile profile, const std::string& operation_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  const std::int64_t now = now_unix_ms();
  Stmt ins(db_, "INSERT INTO profiles(name, model_id, created_ms, body) VALUES(?, ?, ?, x'')");
  ins.bind(1, profile.name).bind(2, profile.model_id).bind(3, now).run();
  const std::int64_t row = sqlite3_last_insert_rowid(db_);
  profile.id = "profile-" + std::to_string(row);
  profile.created_unix_ms = now;
  Stmt body(db_, "UPDATE profiles SET body=? WHERE id=?");
  body.bind_blob(1, wire::to_proto(profile).SerializeAsString()).bind(2, row).run();
  close_ok(db_, operation_id, profile.id);
  auto cached = std::make_shared<const StoredProfile>(profile);
  tx.commit();
  latest_profile_id_ = profile.id;
  latest_profile_ = std::move(cached);
  return profile;
}

StoredProfile Storage::get_profile(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (latest_profile_ && latest_profile_->id == id) return *latest_profile_;
  Stmt get(db_, prepared("SELECT body FROM profiles WHERE id=?"));
  get.bind(1, parse_id(id, "profile-"));
  if (!get.step()) throw NotFound("PROFILE_NOT_FOUND", "no profile '" + id + "'");
  return wire::stored_profile_from_proto(parse<v1::StiffnessProfile>(get.text(0), "profile"));
}

std::optional<std::string> Storage::latest_profile_id() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_profile_id_;
}

StoredProfile Storage::latest_profile() const {
  std::shared_ptr<const StoredProfile> latest;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest = latest_profile_;
  }
  if (!latest)
    throw FailedPrecondition("NO_PROFILE", "no stiffness profile yet: run SenseStiffness");
  return *latest;
}

Page<StoredProfile> Storage::list_profiles(const PageRequest& page) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t limit = page_limit(page);
  Stmt all(db_, "SELECT id, body FROM profiles WHERE id < ? ORDER BY id DESC LIMIT ?");
  all.bind(1, row_token(page)).bind(2, limit);
  Page<StoredProfile> out;
  std::int64_t last = 0;
  while (all.step()) {
    last = all.int64(0);
    out.items.push_back(
        wire::stored_profile_from_proto(parse<v1::StiffnessProfile>(all.text(1), "profile")));
  }
  finish_page(out, limit, last);
  return out;
}

void Storage::delete_profile(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  Stmt del(db_, "DELETE FROM profiles WHERE id=?");
  del.bind(1, parse_id(id, "profile-")).run();
  if (sqlite3_changes(db_) == 0) throw NotFound("PROFILE_NOT_FOUND", "no profile '" + id + "'");
  tx.commit();
  load_cache_locked();
}

std::vector<StoredTemplate> Storage::put_templates(std::vector<StoredTemplate> templates,
                                                   bool replace) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  const std::int64_t now = now_unix_ms();
  for (auto& t : templates) {
    if (!replace) {
      Stmt get(db_, "SELECT 1 FROM templates WHERE label=?");
      get.bind(1, t.tmpl.label);
      if (get.step())
        throw FailedPrecondition(
            "TEMPLATE_EXISTS", "template '" + t.tmpl.label + "' exists (set replace to overwrite)");
    }
    t.created_unix_ms = now;
    put_template(db_, t);
  }
  tx.commit();
  return templates;
}

StoredTemplate Storage::get_template(const std::string& label) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt get(db_, "SELECT body FROM templates WHERE label=?");
  get.bind(1, label);
  if (!get.step()) throw NotFound("TEMPLATE_NOT_FOUND", "no template '" + label + "'");
  return wire::stored_template_from_proto(parse<v1::StiffnessTemplate>(get.text(0), "template"));
}

std::vector<StoredTemplate> Storage::all_templates() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt all(db_, "SELECT body FROM templates ORDER BY label");
  std::vector<StoredTemplate> out;
  while (all.step())
    out.push_back(
        wire::stored_template_from_proto(parse<v1::StiffnessTemplate>(all.text(0), "template")));
  return out;
}

Page<StoredTemplate> Storage::list_templates(const PageRequest& page) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t limit = page_limit(page);
  // Templates are keyed by label: the token is the last label returned.
  Stmt all(db_, "SELECT label, body FROM templates WHERE label > ? ORDER BY label LIMIT ?");
  all.bind(1, page.page_token).bind(2, limit);
  Page<StoredTemplate> out;
  std::string last;
  while (all.step()) {
    last = all.text(0);
    out.items.push_back(
        wire::stored_template_from_proto(parse<v1::StiffnessTemplate>(all.text(1), "template")));
  }
  if (static_cast<std::int64_t>(out.items.size()) == limit) out.next_page_token = last;
  return out;
}

void Storage::delete_template(const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  Stmt del(db_, "DELETE FROM templates WHERE label=?");
  del.bind(1, label).run();
  if (sqlite3_changes(db_) == 0)
    throw NotFound("TEMPLATE_NOT_FOUND", "no template '" + label + "'");
  tx.commit();
}

std::size_t Storage::template_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt n(db_, "SELECT COUNT(*) FROM templates");
  n.step();
  return static_cast<std::size_t>(n.int64(0));
}

std::string Storage::begin_operation(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t row = last_operation_row_ + 1;
  Stmt ins(db_, prepared("INSERT INTO operations(id, name, start_ms) VALUES(?, ?, ?)"));
  ins.bind(1, row).bind(2, name).bind(3, now_unix_ms()).run();
  last_operation_row_ = row;
  return "op-" + std::to_string(row);
}

std::string Storage::reserve_operation() {
  std::lock_guard<std::mutex> lock(mutex_);
  return "op-" + std::to_string(++last_operation_row_);
}

namespace {
const char* const kInsertOperation =
    "INSERT INTO operations(id, name, start_ms, end_ms, status_code, reason, message, result_id) "
    "VALUES(?, ?, ?, ?, ?, ?, ?, ?)";
}  // namespace

void Storage::record_operation(const std::string& id, const std::string& name,
                               std::int64_t start_ms, const std::string& status_code,
                               const std::string& reason, const std::string& message,
                               const std::string& result_id) {
  QueuedOperation row{parse_id(id, "op-"), name,   start_ms, now_unix_ms(),
                      status_code,         reason, message,  result_id};
  const std::optional<QueuedOperation> refused = queue_->push(std::move(row));
  if (!refused) return;
  // Full: the queued rows first (order kept), then this one, on the caller's thread.
  std::lock_guard<std::mutex> lock(mutex_);
  write_queued_locked();
  insert_operation_locked(*refused);
}

void Storage::insert_operation_locked(const QueuedOperation& op) const {
  Stmt ins(db_, prepared(kInsertOperation));
  ins.bind(1, op.row).bind(2, op.name).bind(3, op.start_ms).bind(4, op.end_ms);
  ins.bind(5, op.status_code).bind(6, op.reason).bind(7, op.message).bind(8, op.result_id).run();
}

void Storage::write_queued_locked() const {
  const std::vector<QueuedOperation> rows = queue_->take();
  if (rows.empty()) return;
  try {
    Tx tx(db_);
    for (const auto& op : rows) insert_operation_locked(op);
    tx.commit();
    return;
  } catch (const std::exception& e) {
    if (rows.size() == 1) {
      ++write_failures_;
      spdlog::error("operation log: cannot write op-{} ({}): {}", rows[0].row, rows[0].name,
                    e.what());
      return;
    }
  }
  // A row failed the batch (rolled back): each on its own, so that only the failing ones are lost.
  for (const auto& op : rows) {
    try {
      insert_operation_locked(op);
    } catch (const std::exception& e) {
      ++write_failures_;
      spdlog::error("operation log: cannot write op-{} ({}): {}", op.row, op.name, e.what());
    }
  }
}

void Storage::writer_loop() {
  while (queue_->wait_for_rows(options_.operation_gather)) {
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      write_queued_locked();
    } catch (const std::exception& e) {  // write_queued_locked reports its rows; this is worse
      spdlog::error("operation log writer: {}", e.what());
    }
  }
}

void Storage::flush_operations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  write_queued_locked();
}

std::uint64_t Storage::operation_write_failures() const noexcept { return write_failures_.load(); }

void Storage::finish_operation(const std::string& id, const std::string& status_code,
                               const std::string& reason, const std::string& message,
                               const std::string& result_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt up(db_, prepared("UPDATE operations SET end_ms=?, status_code=?, reason=?, message=?, "
                        "result_id=? WHERE id=?"));
  up.bind(1, now_unix_ms()).bind(2, status_code).bind(3, reason).bind(4, message);
  up.bind(5, result_id).bind(6, parse_id(id, "op-")).run();
}

Page<OperationRecord> Storage::list_operations(const PageRequest& page) const {
  std::lock_guard<std::mutex> lock(mutex_);
  write_queued_locked();  // a client sees its own dry runs
  const std::int64_t limit = page_limit(page);
  Stmt all(db_,
           "SELECT id, name, start_ms, end_ms, status_code, reason, message, result_id "
           "FROM operations WHERE id < ? ORDER BY id DESC LIMIT ?");
  all.bind(1, row_token(page)).bind(2, limit);
  Page<OperationRecord> out;
  std::int64_t last = 0;
  while (all.step()) {
    last = all.int64(0);
    OperationRecord op;
    op.id = "op-" + std::to_string(last);
    op.name = all.text(1);
    op.start_unix_ms = all.int64(2);
    if (!all.is_null(3)) op.end_unix_ms = all.int64(3);
    op.status_code = all.text(4);
    op.reason = all.text(5);
    op.message = all.text(6);
    op.result_id = all.text(7);
    out.items.push_back(std::move(op));
  }
  finish_page(out, limit, last);
  return out;
}

int Storage::close_interrupted_operations() {
  std::lock_guard<std::mutex> lock(mutex_);
  write_queued_locked();
  Stmt up(db_,
          "UPDATE operations SET end_ms=?, status_code='INTERRUPTED', reason='DAEMON_DIED', "
          "message='[DAEMON_DIED] spgd stopped during this operation (killed or power lost); "
          "nothing it would have stored was stored' WHERE end_ms IS NULL");
  up.bind(1, now_unix_ms()).run();
  return sqlite3_changes(db_);
}

namespace {

StoredCalibration get_calibration_row(sqlite3* db, const std::string& id) {
  Stmt get(db, "SELECT body FROM calibrations WHERE id=?");
  get.bind(1, parse_id(id, "calibration-"));
  if (!get.step()) throw NotFound("CALIBRATION_NOT_FOUND", "no camera calibration '" + id + "'");
  return wire::stored_calibration_from_proto(
      parse<v1::CameraCalibration>(get.text(0), "camera calibration"));
}

}  // namespace

StoredCalibration Storage::add_calibration(StoredCalibration c, bool activate,
                                           const std::string& operation_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  const std::int64_t now = now_unix_ms();
  Stmt ins(db_, "INSERT INTO calibrations(name, source, created_ms, body) VALUES(?, ?, ?, x'')");
  ins.bind(1, c.name).bind(2, c.source).bind(3, now).run();
  const std::int64_t row = sqlite3_last_insert_rowid(db_);
  c.id = "calibration-" + std::to_string(row);
  c.created_unix_ms = now;
  c.active = false;  // the stored body never says active: the meta key does
  Stmt body(db_, "UPDATE calibrations SET body=? WHERE id=?");
  body.bind_blob(1, wire::to_proto(c).SerializeAsString()).bind(2, row).run();
  if (activate) {
    Stmt act(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES('active_calibration_id', ?)");
    act.bind(1, c.id).run();
  }
  close_ok(db_, operation_id, c.id);
  tx.commit();
  if (activate) active_calibration_id_ = c.id;
  c.active = activate;
  return c;
}

StoredCalibration Storage::get_calibration(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  StoredCalibration c = get_calibration_row(db_, id);
  c.active = active_calibration_id_ == c.id;
  return c;
}

std::optional<StoredCalibration> Storage::active_calibration() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!active_calibration_id_) return std::nullopt;
  StoredCalibration c = get_calibration_row(db_, *active_calibration_id_);
  c.active = true;
  return c;
}

std::size_t Storage::calibration_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt n(db_, "SELECT COUNT(*) FROM calibrations");
  n.step();
  return static_cast<std::size_t>(n.int64(0));
}

}  // namespace spg::storage
