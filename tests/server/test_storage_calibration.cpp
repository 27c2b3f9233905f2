// Camera calibrations in the storage (schema 2) and the migration of a schema-1 database.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "spg/core/error.hpp"
#include "spg/storage/storage.hpp"

namespace spg::storage {
namespace {

namespace fs = std::filesystem;

class CalibrationDb : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("spg_storage_cal_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path() const { return (dir_ / "spgd.db").string(); }
  /// Runs SQL on the file behind the storage's back.
  void sql(const std::string& text) const {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path().c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    const int rc = sqlite3_exec(db, text.c_str(), nullptr, nullptr, &err);
    EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
    sqlite3_free(err);
    sqlite3_close(db);
  }
  fs::path dir_;
};

StoredCalibration calibration(const std::string& name, double fx) {
  StoredCalibration c;
  c.name = name;
  c.source = "images";
  c.image_width = 1280;
  c.image_height = 720;
  c.k1 = {fx, 0, 640, 0, fx, 360, 0, 0, 1};
  c.k2 = c.k1;
  c.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.d1 = {0.1, 0, 0, 0, 0};
  c.d2 = {0, 0, 0, 0, 0};
  c.t_mm = {-60, 0, 0};
  c.baseline_mm = 60;
  c.rms_px = 0.12;
  c.board = {9, 6, 10.0};
  c.views = {{0, "a.png", true, 0.1, ""}, {1, "b.png", false, 0.0, "BOARD_NOT_FOUND"}};
  c.calibration_yaml = "%YAML:1.0\n";
  c.file_path = "/tmp/x.yml";
  return c;
}

TEST_F(CalibrationDb, RoundTripActivationAndReopen) {
  {
    Storage s(path());
    EXPECT_FALSE(s.active_calibration().has_value());
    const std::string op = s.begin_operation("CalibrateCamera");
    const StoredCalibration a = s.add_calibration(calibration("first", 1000), true, op);
    EXPECT_EQ(a.id, "calibration-1");
    EXPECT_TRUE(a.active);
    const StoredCalibration b = s.add_calibration(calibration("second", 990), false);
    EXPECT_FALSE(b.active);
    EXPECT_EQ(s.active_calibration()->id, "calibration-1");
    EXPECT_EQ(s.list_operations({}).items[0].result_id, "calibration-1");
    EXPECT_EQ(s.list_operations({}).items[0].status_code, "OK");
    EXPECT_THROW(s.get_calibration("calibration-3"), NotFound);
    EXPECT_THROW(s.get_calibration("calibration-01"), NotFound);
  }
  Storage s(path());
  const auto active = s.active_calibration();
  ASSERT_TRUE(active.has_value());
  EXPECT_EQ(active->name, "first");
  EXPECT_DOUBLE_EQ(active->k1[0], 1000);
  EXPECT_EQ(active->d1, (std::vector<double>{0.1, 0, 0, 0, 0}));
  EXPECT_EQ(active->views.size(), 2u);
  EXPECT_EQ(active->views[1].reason, "BOARD_NOT_FOUND");
  EXPECT_EQ(active->board.inner_cols, 9);
  EXPECT_EQ(active->calibration_yaml, "%YAML:1.0\n");
  const StoredCalibration second = s.get_calibration("calibration-2");
  EXPECT_FALSE(second.active);
  EXPECT_DOUBLE_EQ(second.k1[0], 990);
  EXPECT_EQ(s.calibration_count(), 2u);
}

TEST_F(CalibrationDb, ASchemaOneDatabaseIsMigratedAndKeepsItsData) {
  {
    Storage s(path());
    StoredModel m;
    m.name = "kept";
    m.source = "table";
    SpaLine l;
    l.pressure_kpa = 50;
    l.slope_n_per_mm = 0.2;
    l.points_used = 3;
    m.model = SpaModel({l});
    s.add_model(m, true);
  }
  // What a schema-1 spgd left: no calibrations table, version 1.
  sql("DROP TABLE calibrations; UPDATE meta SET value='1' WHERE key='schema_version';"
      "UPDATE meta SET key='active_model_id' WHERE key='active_model_id_left';"
      "DELETE FROM meta WHERE key='active_model_id_right';");
  {
    Storage s(path());
    EXPECT_EQ(s.active_model().name, "kept");
    EXPECT_EQ(s.active_model(FingerSide::kRight).name, "kept");
    EXPECT_EQ(s.calibration_count(), 0u);
    s.add_calibration(calibration("after migration", 1000), true);
  }
  Storage s(path());
  EXPECT_EQ(s.active_calibration()->name, "after migration");
  // A newer schema than this spgd knows is refused, not used.
  sql("UPDATE meta SET value='4' WHERE key='schema_version';");
  try {
    Storage newer(path());
    ADD_FAILURE() << "opened a schema-4 database";
  } catch (const Unavailable& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spg::storage
