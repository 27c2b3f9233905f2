// A model per finger (issue 11): the wire's FingerSide, the per-finger active model in the
// storage, and the migration of a schema-2 database (one active model) to schema 3.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "spg/api/requests.hpp"
#include "spg/core/error.hpp"
#include "spg/storage/storage.hpp"
#include "spg/wire/convert.hpp"

namespace spg::storage {
namespace {

namespace fs = std::filesystem;
using domain::FingerSide;

TEST(WireFingerSide, EveryValueConvertsAndAnOutOfRangeOneIsInvalidSide) {
  EXPECT_EQ(wire::finger_side_from_proto(v1::FINGER_SIDE_UNSPECIFIED), FingerSide::kBoth);
  EXPECT_EQ(wire::finger_side_from_proto(v1::FINGER_SIDE_LEFT), FingerSide::kLeft);
  EXPECT_EQ(wire::finger_side_from_proto(v1::FINGER_SIDE_RIGHT), FingerSide::kRight);
  EXPECT_EQ(wire::to_proto(FingerSide::kBoth), v1::FINGER_SIDE_UNSPECIFIED);
  EXPECT_EQ(wire::to_proto(FingerSide::kLeft), v1::FINGER_SIDE_LEFT);
  EXPECT_EQ(wire::to_proto(FingerSide::kRight), v1::FINGER_SIDE_RIGHT);
  for (int bad : {3, -1, 1000}) {
    try {
      wire::finger_side_from_proto(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const InvalidField& e) {
      EXPECT_EQ(e.reason(), "INVALID_SIDE");
      EXPECT_EQ(e.field(), "side");
      EXPECT_NE(std::string(e.what()).find(std::to_string(bad)), std::string::npos) << e.what();
    }
  }
}

TEST(WireFingerSide, AFitRequestCarriesItsSideAndRefusesAnUnknownOne) {
  v1::FitSPAModelRequest r;
  r.set_table_csv("delta_s_mm,pressure_kpa,force_n\n1,10,0.1\n");
  EXPECT_EQ(api::to_command(r).side, FingerSide::kBoth);  // an old client's request
  r.set_side(v1::FINGER_SIDE_RIGHT);
  EXPECT_EQ(api::to_command(r).side, FingerSide::kRight);
  // An enum number this server does not know arrives as is (proto3 open enums).
  r.set_side(static_cast<v1::FingerSide>(7));
  try {
    api::to_command(r);
    ADD_FAILURE() << "side 7 accepted";
  } catch (const InvalidField& e) {
    EXPECT_EQ(e.reason(), "INVALID_SIDE");
  }
}

class FingerDb : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("spg_storage_fingers_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path() const { return (dir_ / "spgd.db").string(); }
  /// Runs SQL on the file behind the storage's back; returns the first column of the last row.
  std::string sql(const std::string& text) const {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(path().c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    std::string value;
    const int rc = sqlite3_exec(
        db, text.c_str(),
        [](void* out, int n, char** cols, char**) {
          if (n > 0 && cols[0]) *static_cast<std::string*>(out) = cols[0];
          return 0;
        },
        &value, &err);
    EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "") << " in " << text;
    sqlite3_free(err);
    sqlite3_close(db);
    return value;
  }
  fs::path dir_;
};

StoredModel model(const std::string& name, double slope) {
  StoredModel m;
  m.name = name;
  m.source = "table";
  SpaLine l;
  l.pressure_kpa = 50;
  l.slope_n_per_mm = slope;
  l.intercept_n = 1.25;
  l.points_used = 41;
  m.model = SpaModel({l});
  return m;
}

/// The schema-2 DDL exactly as spgd 2 created it (server/storage before issue 11).
const char* const kSchemaTwo = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE models(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, source TEXT NOT NULL,
  created_ms INTEGER NOT NULL, body BLOB NOT NULL);
CREATE TABLE profiles(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, model_id TEXT NOT NULL,
  created_ms INTEGER NOT NULL, body BLOB NOT NULL);
CREATE TABLE templates(
  label TEXT PRIMARY KEY, source TEXT NOT NULL, created_ms INTEGER NOT NULL, body BLOB NOT NULL);
CREATE TABLE operations(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, start_ms INTEGER NOT NULL,
  end_ms INTEGER, status_code TEXT, reason TEXT, message TEXT, result_id TEXT);
CREATE TABLE calibrations(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, source TEXT NOT NULL,
  created_ms INTEGER NOT NULL, body BLOB NOT NULL);
INSERT INTO meta(key, value) VALUES('schema_version', '2');
INSERT INTO meta(key, value) VALUES('seeded', '1');
)sql";

std::string hex(const std::string& bytes) {
  static const char* d = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += d[c >> 4];
    out += d[c & 15];
  }
  return out;
}

/// A model row as spgd 2 wrote it (its body: the serialised spg.v1.SpaModel).
std::string insert_model_sql(int row, const std::string& name, double slope) {
  StoredModel m = model(name, slope);
  m.id = "model-" + std::to_string(row);
  m.created_unix_ms = 1000 + row;
  return "INSERT INTO models(id, name, source, created_ms, body) VALUES(" + std::to_string(row) +
         ", '" + name + "', 'table', " + std::to_string(1000 + row) + ", x'" +
         hex(wire::to_proto(m).SerializeAsString()) + "');";
}

TEST_F(FingerDb, ASchemaTwoDatabaseIsMigratedItsActiveModelServesBothFingersAndNothingIsLost) {
  sql(kSchemaTwo);
  sql(insert_model_sql(1, "builtin", 0.1) + insert_model_sql(2, "rig day 1", 0.2) +
      insert_model_sql(3, "rig day 2", 0.3) +
      "INSERT INTO meta(key, value) VALUES('active_model_id', 'model-2');"
      "INSERT INTO templates(label, source, created_ms, body) VALUES('thin', 'import', 5, x'');"
      "INSERT INTO operations(name, start_ms, end_ms, status_code, reason, message, result_id) "
      "VALUES('FitSPAModel', 10, 20, 'OK', '', '', 'model-2');");
  {
    Storage s(path());
    EXPECT_EQ(s.active_model_id(FingerSide::kLeft), "model-2");
    EXPECT_EQ(s.active_model_id(FingerSide::kRight), "model-2");
    EXPECT_EQ(s.active_model(FingerSide::kRight).name, "rig day 1");
    EXPECT_DOUBLE_EQ(s.active_model(FingerSide::kLeft).model.lines()[0].slope_n_per_mm, 0.2);
    // Nothing lost: every model with its lines, the template, the operation.
    const auto models = s.list_models({}).items;
    ASSERT_EQ(models.size(), 3u);
    EXPECT_EQ(models[0].name, "rig day 2");
    EXPECT_DOUBLE_EQ(models[0].model.lines()[0].slope_n_per_mm, 0.3);
    EXPECT_FALSE(models[0].active);
    EXPECT_TRUE(models[1].active);
    EXPECT_EQ(models[2].name, "builtin");
    EXPECT_EQ(s.template_count(), 1u);
    const auto ops = s.list_operations({}).items;
    ASSERT_EQ(ops.size(), 1u);
    EXPECT_EQ(ops[0].result_id, "model-2");
    // Already seeded: the migration seeds nothing again.
    EXPECT_FALSE(s.seed_if_new(model("again", 9), {}));
  }
  EXPECT_EQ(sql("SELECT value FROM meta WHERE key='schema_version'"), "3");
  EXPECT_EQ(sql("SELECT value FROM meta WHERE key='active_model_id_left'"), "model-2");
  EXPECT_EQ(sql("SELECT value FROM meta WHERE key='active_model_id_right'"), "model-2");
  EXPECT_EQ(sql("SELECT COUNT(*) FROM meta WHERE key='active_model_id'"), "0");
  // The migrated database is used as a schema-3 one: per-finger changes persist.
  {
    Storage s(path());
    s.set_active_model("model-3", FingerSide::kRight);
  }
  Storage s(path());
  EXPECT_EQ(s.active_model_id(FingerSide::kLeft), "model-2");
  EXPECT_EQ(s.active_model_id(FingerSide::kRight), "model-3");
}

TEST_F(FingerDb, ASchemaTwoDatabaseWithoutAnActiveModelStaysWithout) {
  sql(kSchemaTwo);
  sql(insert_model_sql(1, "only", 0.1));
  Storage s(path());
  EXPECT_FALSE(s.active_model_id(FingerSide::kLeft));
  EXPECT_FALSE(s.active_model_id(FingerSide::kRight));
  EXPECT_THROW(s.active_model(FingerSide::kRight), FailedPrecondition);
  EXPECT_EQ(s.list_models({}).items.size(), 1u);
}

TEST_F(FingerDb, SetActiveModelPerSideAndAddModelForOneSide) {
  Storage s(path());
  const StoredModel a = s.add_model(model("a", 0.1), true);  // both fingers
  const StoredModel b = s.add_model(model("b", 0.2), true, {}, FingerSide::kRight);
  EXPECT_EQ(s.active_model_id(FingerSide::kLeft), a.id);
  EXPECT_EQ(s.active_model_id(FingerSide::kRight), b.id);
  EXPECT_EQ(s.active_model_id(), a.id) << "no side: the left finger's";
  EXPECT_TRUE(s.get_model(a.id).active);
  EXPECT_TRUE(s.get_model(b.id).active);
  EXPECT_THROW(s.delete_model(b.id), FailedPrecondition);  // active on the right

  s.set_active_model(b.id, FingerSide::kLeft);
  EXPECT_EQ(s.active_model_id(FingerSide::kLeft), b.id);
  EXPECT_EQ(s.active_model_id(FingerSide::kRight), b.id);
  EXPECT_FALSE(s.get_model(a.id).active);
  s.set_active_model(a.id, FingerSide::kBoth);
  EXPECT_EQ(s.active_model_id(FingerSide::kLeft), a.id);
  EXPECT_EQ(s.active_model_id(FingerSide::kRight), a.id);
  s.set_active_model(b.id, FingerSide::kRight);
  EXPECT_THROW(s.set_active_model("model-99", FingerSide::kLeft), NotFound);
  EXPECT_EQ(s.active_model_id(FingerSide::kLeft), a.id) << "a failed call changes nothing";
}

TEST_F(FingerDb, ThePerFingerChoiceSurvivesAReopen) {
  std::string a, b;
  {
    Storage s(path());
    a = s.add_model(model("a", 0.1), true).id;
    b = s.add_model(model("b", 0.2), true, {}, FingerSide::kLeft).id;
  }
  Storage s(path());
  EXPECT_EQ(s.active_model_id(FingerSide::kLeft), b);
  EXPECT_EQ(s.active_model_id(FingerSide::kRight), a);
}

}  // namespace
}  // namespace spg::storage
