#include "spg/server/storage.hpp"

#include <sqlite3.h>

#include <chrono>

#include "spg/core/error.hpp"

namespace spg::server {
namespace {

constexpr int kSchemaVersion = 1;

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

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw Error("STORAGE_ERROR", what + ": " + (db ? sqlite3_errmsg(db) : "no database"));
}

/// One prepared statement.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail(db, "prepare");
  }
  ~Stmt() { sqlite3_finalize(stmt_); }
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
    return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n)) : std::string();
  }

 private:
  void check(int rc) const {
    if (rc != SQLITE_OK) fail(db_, "bind");
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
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
  if (!m.ParseFromString(blob)) throw Error("STORAGE_CORRUPT", std::string("cannot decode ") + what);
  return m;
}

std::int64_t parse_id(const std::string& id, const std::string& prefix) {
  if (id.size() <= prefix.size() || id.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = id.substr(prefix.size());
  if (digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoll(digits);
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

void set_time(google::protobuf::Timestamp* t, std::int64_t unix_ms) {
  t->set_seconds(unix_ms / 1000);
  t->set_nanos(static_cast<std::int32_t>((unix_ms % 1000) * 1000000));
}

Storage::Storage(const std::string& path) {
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
    Stmt get(db_, "SELECT value FROM meta WHERE key='schema_version'");
    if (get.step()) {
      if (get.text(0) != std::to_string(kSchemaVersion))
        throw Error("STORAGE_ERROR", "schema version " + get.text(0) + " is not supported");
    } else {
      Stmt put(db_, "INSERT INTO meta(key, value) VALUES('schema_version', ?)");
      put.bind(1, std::to_string(kSchemaVersion)).run();
    }
    tx.commit();
  } catch (const Error& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw Unavailable("STORAGE_UNAVAILABLE", "cannot use '" + path + "': " + e.what());
  }
}

Storage::~Storage() { sqlite3_close(db_); }

bool Storage::seed_if_new(v1::SpaModel model, const std::vector<v1::StiffnessTemplate>& templates) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  Stmt seeded(db_, "SELECT value FROM meta WHERE key='seeded'");
  if (seeded.step()) return false;
  const std::int64_t now = now_unix_ms();
  Stmt ins(db_, "INSERT INTO models(name, source, created_ms, body) VALUES(?, ?, ?, x'')");
  ins.bind(1, model.name()).bind(2, model.source()).bind(3, now).run();
  const std::string id = "model-" + std::to_string(sqlite3_last_insert_rowid(db_));
  model.set_id(id);
  model.set_active(false);
  set_time(model.mutable_create_time(), now);
  Stmt body(db_, "UPDATE models SET body=? WHERE id=?");
  body.bind_blob(1, model.SerializeAsString()).bind(2, sqlite3_last_insert_rowid(db_)).run();
  Stmt act(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES('active_model_id', ?)");
  act.bind(1, id).run();
  for (auto t : templates) {
    set_time(t.mutable_create_time(), now);
    Stmt put(db_, "INSERT OR REPLACE INTO templates(label, source, created_ms, body) VALUES(?,?,?,?)");
    put.bind(1, t.label()).bind(2, t.source()).bind(3, now).bind_blob(4, t.SerializeAsString()).run();
  }
  Stmt mark(db_, "INSERT INTO meta(key, value) VALUES('seeded', '1')");
  mark.run();
  tx.commit();
  return true;
}

std::optional<std::string> Storage::active_model_id_locked() const {
  Stmt get(db_, "SELECT value FROM meta WHERE key='active_model_id'");
  if (!get.step()) return std::nullopt;
  return get.text(0);
}

v1::SpaModel Storage::add_model(v1::SpaModel model, bool activate) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  const std::int64_t now = now_unix_ms();
  Stmt ins(db_, "INSERT INTO models(name, source, created_ms, body) VALUES(?, ?, ?, x'')");
  ins.bind(1, model.name()).bind(2, model.source()).bind(3, now).run();
  const std::int64_t row = sqlite3_last_insert_rowid(db_);
  model.set_id("model-" + std::to_string(row));
  model.set_active(false);
  set_time(model.mutable_create_time(), now);
  Stmt body(db_, "UPDATE models SET body=? WHERE id=?");
  body.bind_blob(1, model.SerializeAsString()).bind(2, row).run();
  if (activate) {
    Stmt act(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES('active_model_id', ?)");
    act.bind(1, model.id()).run();
  }
  tx.commit();
  model.set_active(activate);
  return model;
}

v1::SpaModel Storage::get_model(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt get(db_, "SELECT body FROM models WHERE id=?");
  get.bind(1, parse_id(id, "model-"));
  if (!get.step()) throw NotFound("MODEL_NOT_FOUND", "no model '" + id + "'");
  auto m = parse<v1::SpaModel>(get.text(0), "model");
  m.set_active(active_model_id_locked() == id);
  return m;
}

std::vector<v1::SpaModel> Storage::list_models() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto active = active_model_id_locked();
  Stmt all(db_, "SELECT body FROM models ORDER BY id DESC");
  std::vector<v1::SpaModel> out;
  while (all.step()) {
    auto m = parse<v1::SpaModel>(all.text(0), "model");
    m.set_active(active == m.id());
    m.clear_rejected_points();
    out.push_back(std::move(m));
  }
  return out;
}

v1::SpaModel Storage::active_model() const {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto active = active_model_id_locked();
    if (!active) throw FailedPrecondition("NO_ACTIVE_MODEL", "no SPA model is active");
    id = *active;
  }
  return get_model(id);
}

v1::SpaModel Storage::set_active_model(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Tx tx(db_);
    Stmt get(db_, "SELECT 1 FROM models WHERE id=?");
    get.bind(1, parse_id(id, "model-"));
    if (!get.step()) throw NotFound("MODEL_NOT_FOUND", "no model '" + id + "'");
    Stmt act(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES('active_model_id', ?)");
    act.bind(1, id).run();
    tx.commit();
  }
  return get_model(id);
}

v1::StiffnessProfile Storage::add_profile(v1::StiffnessProfile profile) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  const std::int64_t now = now_unix_ms();
  Stmt ins(db_, "INSERT INTO profiles(name, model_id, created_ms, body) VALUES(?, ?, ?, x'')");
  ins.bind(1, profile.name()).bind(2, profile.model_id()).bind(3, now).run();
  const std::int64_t row = sqlite3_last_insert_rowid(db_);
  profile.set_id("profile-" + std::to_string(row));
  set_time(profile.mutable_create_time(), now);
  Stmt body(db_, "UPDATE profiles SET body=? WHERE id=?");
  body.bind_blob(1, profile.SerializeAsString()).bind(2, row).run();
  tx.commit();
  return profile;
}

v1::StiffnessProfile Storage::get_profile(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt get(db_, "SELECT body FROM profiles WHERE id=?");
  get.bind(1, parse_id(id, "profile-"));
  if (!get.step()) throw NotFound("PROFILE_NOT_FOUND", "no profile '" + id + "'");
  return parse<v1::StiffnessProfile>(get.text(0), "profile");
}

std::optional<std::string> Storage::latest_profile_id() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt get(db_, "SELECT id FROM profiles ORDER BY id DESC LIMIT 1");
  if (!get.step()) return std::nullopt;
  return "profile-" + std::to_string(get.int64(0));
}

v1::StiffnessProfile Storage::latest_profile() const {
  const auto id = latest_profile_id();
  if (!id) throw FailedPrecondition("NO_PROFILE", "no stiffness profile yet: run SenseStiffness");
  return get_profile(*id);
}

std::vector<v1::StiffnessProfile> Storage::list_profiles(std::uint32_t limit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt all(db_, "SELECT body FROM profiles ORDER BY id DESC LIMIT ?");
  all.bind(1, limit == 0 ? std::int64_t{-1} : std::int64_t{limit});
  std::vector<v1::StiffnessProfile> out;
  while (all.step()) out.push_back(parse<v1::StiffnessProfile>(all.text(0), "profile"));
  return out;
}

std::vector<v1::StiffnessTemplate> Storage::put_templates(
    std::vector<v1::StiffnessTemplate> templates, bool replace) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tx tx(db_);
  const std::int64_t now = now_unix_ms();
  for (auto& t : templates) {
    if (!replace) {
      Stmt get(db_, "SELECT 1 FROM templates WHERE label=?");
      get.bind(1, t.label());
      if (get.step())
        throw FailedPrecondition("TEMPLATE_EXISTS",
                                 "template '" + t.label() + "' exists (set replace to overwrite)");
    }
    set_time(t.mutable_create_time(), now);
    Stmt put(db_, "INSERT OR REPLACE INTO templates(label, source, created_ms, body) VALUES(?,?,?,?)");
    put.bind(1, t.label()).bind(2, t.source()).bind(3, now).bind_blob(4, t.SerializeAsString()).run();
  }
  tx.commit();
  return templates;
}

v1::StiffnessTemplate Storage::get_template(const std::string& label) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt get(db_, "SELECT body FROM templates WHERE label=?");
  get.bind(1, label);
  if (!get.step()) throw NotFound("TEMPLATE_NOT_FOUND", "no template '" + label + "'");
  return parse<v1::StiffnessTemplate>(get.text(0), "template");
}

std::vector<v1::StiffnessTemplate> Storage::list_templates() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt all(db_, "SELECT body FROM templates ORDER BY label");
  std::vector<v1::StiffnessTemplate> out;
  while (all.step()) out.push_back(parse<v1::StiffnessTemplate>(all.text(0), "template"));
  return out;
}

std::string Storage::begin_operation(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt ins(db_, "INSERT INTO operations(name, start_ms) VALUES(?, ?)");
  ins.bind(1, name).bind(2, now_unix_ms()).run();
  return "op-" + std::to_string(sqlite3_last_insert_rowid(db_));
}

void Storage::finish_operation(const std::string& id, const std::string& status_code,
                               const std::string& reason, const std::string& message,
                               const std::string& result_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt up(db_,
          "UPDATE operations SET end_ms=?, status_code=?, reason=?, message=?, result_id=? "
          "WHERE id=?");
  up.bind(1, now_unix_ms()).bind(2, status_code).bind(3, reason).bind(4, message);
  up.bind(5, result_id).bind(6, parse_id(id, "op-")).run();
}

std::vector<v1::Operation> Storage::list_operations(std::uint32_t limit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt all(db_,
           "SELECT id, name, start_ms, end_ms, status_code, reason, message, result_id "
           "FROM operations ORDER BY id DESC LIMIT ?");
  all.bind(1, std::int64_t{limit == 0 ? 100u : limit});
  std::vector<v1::Operation> out;
  while (all.step()) {
    v1::Operation op;
    op.set_id("op-" + std::to_string(all.int64(0)));
    op.set_name(all.text(1));
    set_time(op.mutable_start_time(), all.int64(2));
    if (!all.is_null(3)) set_time(op.mutable_end_time(), all.int64(3));
    op.set_status_code(all.text(4));
    op.set_reason(all.text(5));
    op.set_message(all.text(6));
    op.set_result_id(all.text(7));
    out.push_back(std::move(op));
  }
  return out;
}

}  // namespace spg::server
