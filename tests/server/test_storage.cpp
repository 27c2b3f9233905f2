#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "spg/core/error.hpp"
#include "spg/server/storage.hpp"

namespace spg::server {
namespace {

namespace fs = std::filesystem;

class TempDb : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("spg_storage_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path() const { return (dir_ / "spgd.db").string(); }
  fs::path dir_;
};

v1::SpaModel model(const std::string& name, double slope) {
  v1::SpaModel m;
  m.set_name(name);
  m.set_source("table");
  auto* l = m.add_lines();
  l->set_pressure_kpa(50);
  l->set_slope_n_per_mm(slope);
  l->set_intercept_n(1.25);
  l->set_points_used(41);
  auto* r = m.add_rejected_points();
  r->set_deflection_mm(4.8);
  r->set_reason("OUTLIER");
  return m;
}

v1::StiffnessTemplate tmpl(const std::string& label, double f) {
  v1::StiffnessTemplate t;
  t.set_label(label);
  t.set_source("import");
  auto* p = t.add_points();
  p->set_deformation_mm(1.0);
  p->set_force_n(f);
  return t;
}

TEST_F(TempDb, ModelRoundTripAndActivation) {
  Storage s(path());
  EXPECT_THROW(s.active_model(), FailedPrecondition);
  const auto a = s.add_model(model("a", -0.03), true);
  const auto b = s.add_model(model("b", -0.04), false);
  EXPECT_EQ(a.id(), "model-1");
  EXPECT_EQ(b.id(), "model-2");
  EXPECT_TRUE(a.active());
  EXPECT_EQ(s.active_model().id(), a.id());
  const auto got = s.get_model(b.id());
  EXPECT_EQ(got.name(), "b");
  EXPECT_DOUBLE_EQ(got.lines(0).slope_n_per_mm(), -0.04);
  EXPECT_EQ(got.rejected_points(0).reason(), "OUTLIER");
  EXPECT_FALSE(got.active());
  EXPECT_TRUE(s.set_active_model(b.id()).active());
  EXPECT_EQ(s.active_model().id(), b.id());
  const auto all = s.list_models();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id(), b.id());  // newest first
  EXPECT_TRUE(all[0].active());
  EXPECT_EQ(all[0].rejected_points_size(), 0);
}

TEST_F(TempDb, UnknownIdsAreNotFoundAndChangeNothing) {
  Storage s(path());
  const auto a = s.add_model(model("a", -0.03), true);
  EXPECT_THROW(s.get_model("model-99"), NotFound);
  EXPECT_THROW(s.get_model("garbage"), NotFound);
  EXPECT_THROW(s.set_active_model("model-99"), NotFound);
  EXPECT_EQ(s.active_model().id(), a.id());
  EXPECT_THROW(s.get_profile("profile-1"), NotFound);
  EXPECT_THROW(s.latest_profile(), FailedPrecondition);
  EXPECT_THROW(s.get_template("thin"), NotFound);
}

TEST_F(TempDb, ProfilesNewestFirst) {
  Storage s(path());
  v1::StiffnessProfile p;
  p.set_gap_mm(1.3);
  p.add_steps()->set_pressure_kpa(10);
  const auto first = s.add_profile(p);
  p.set_gap_mm(1.4);
  const auto second = s.add_profile(p);
  EXPECT_EQ(first.id(), "profile-1");
  EXPECT_EQ(s.latest_profile().id(), second.id());
  EXPECT_DOUBLE_EQ(s.get_profile(first.id()).gap_mm(), 1.3);
  EXPECT_EQ(s.get_profile(first.id()).steps_size(), 1);
  EXPECT_EQ(s.list_profiles(1).size(), 1u);
  EXPECT_EQ(s.list_profiles(0).size(), 2u);
}

TEST_F(TempDb, TemplateImportIsAllOrNothing) {
  Storage s(path());
  s.put_templates({tmpl("thin", 0.1)}, false);
  // "slim" is new but "thin" exists: nothing of this import may be stored.
  EXPECT_THROW(s.put_templates({tmpl("slim", 0.3), tmpl("thin", 9.0)}, false), FailedPrecondition);
  ASSERT_EQ(s.list_templates().size(), 1u);
  EXPECT_DOUBLE_EQ(s.get_template("thin").points(0).force_n(), 0.1);
  s.put_templates({tmpl("thin", 0.2)}, true);
  EXPECT_DOUBLE_EQ(s.get_template("thin").points(0).force_n(), 0.2);
}

TEST_F(TempDb, SeedsOnlyOnce) {
  Storage s(path());
  EXPECT_TRUE(s.seed_if_new(model("builtin", -0.03), {tmpl("thin", 0.1), tmpl("thick", 1.0)}));
  EXPECT_EQ(s.active_model().name(), "builtin");
  EXPECT_EQ(s.list_templates().size(), 2u);
  s.put_templates({tmpl("thin", 0.5)}, true);
  EXPECT_FALSE(s.seed_if_new(model("again", -0.01), {tmpl("thin", 0.1)}));
  EXPECT_EQ(s.list_models().size(), 1u);
  EXPECT_DOUBLE_EQ(s.get_template("thin").points(0).force_n(), 0.5);
}

TEST_F(TempDb, EverythingSurvivesReopen) {
  std::string op;
  {
    Storage s(path());
    s.seed_if_new(model("builtin", -0.03), {tmpl("thin", 0.1)});
    s.add_model(model("fit", -0.02), true);
    v1::StiffnessProfile p;
    p.set_object_width_mm(20.9);
    s.add_profile(p);
    op = s.begin_operation("SenseStiffness");
    s.finish_operation(op, "OK", "", "done", "profile-1");
  }
  Storage s(path());
  EXPECT_EQ(s.active_model().name(), "fit");
  EXPECT_EQ(s.list_models().size(), 2u);
  EXPECT_DOUBLE_EQ(s.latest_profile().object_width_mm(), 20.9);
  EXPECT_EQ(s.get_template("thin").label(), "thin");
  EXPECT_FALSE(s.seed_if_new(model("builtin", -0.03), {}));
  const auto ops = s.list_operations(0);
  ASSERT_EQ(ops.size(), 1u);
  EXPECT_EQ(ops[0].id(), op);
  EXPECT_EQ(ops[0].name(), "SenseStiffness");
  EXPECT_EQ(ops[0].status_code(), "OK");
  EXPECT_EQ(ops[0].result_id(), "profile-1");
  EXPECT_TRUE(ops[0].has_end_time());
}

TEST_F(TempDb, ForeignFileIsUnavailable) {
  {
    std::FILE* f = std::fopen(path().c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("this is not a database, but it is long enough to look like a header......", f);
    std::fclose(f);
  }
  EXPECT_THROW(Storage s(path()), Unavailable);
}

TEST_F(TempDb, UnwritableFolderIsUnavailable) {
  EXPECT_THROW(Storage s((dir_ / "missing" / "x.db").string()), Unavailable);
}

}  // namespace
}  // namespace spg::server
