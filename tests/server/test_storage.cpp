#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "spg/core/error.hpp"
#include "spg/storage/storage.hpp"
#include "spg/wire/convert.hpp"

namespace spg::storage {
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
  m.rejected.push_back({{4.8, 50, 0.61}, "OUTLIER", "t = 203"});
  return m;
}

StoredTemplate tmpl(const std::string& label, double f) {
  StoredTemplate t;
  t.tmpl.label = label;
  t.tmpl.points = {{1.0, f}};
  t.source = "import";
  return t;
}

StoredProfile profile(double gap_mm) {
  StoredProfile p;
  p.profile.gap_mm = gap_mm;
  ProfileStep st;
  st.pressure_kpa = 10;
  p.profile.steps.push_back(st);
  p.classification.label = "thin";
  return p;
}

TEST_F(TempDb, ModelRoundTripAndActivation) {
  Storage s(path());
  EXPECT_THROW(s.active_model(), FailedPrecondition);
  const auto a = s.add_model(model("a", -0.03), true);
  const auto b = s.add_model(model("b", -0.04), false);
  EXPECT_EQ(a.id, "model-1");
  EXPECT_EQ(b.id, "model-2");
  EXPECT_TRUE(a.active);
  EXPECT_EQ(s.active_model().id, a.id);
  EXPECT_EQ(s.active_model_id(), a.id);
  const auto got = s.get_model(b.id);
  EXPECT_EQ(got.name, "b");
  EXPECT_DOUBLE_EQ(got.model.lines().at(0).slope_n_per_mm, -0.04);
  ASSERT_EQ(got.rejected.size(), 1u);
  EXPECT_EQ(got.rejected[0].reason, "OUTLIER");
  EXPECT_DOUBLE_EQ(got.rejected[0].point.force_n, 0.61);
  EXPECT_FALSE(got.active);
  EXPECT_GT(got.created_unix_ms, 0);
  EXPECT_TRUE(s.set_active_model(b.id).active);
  EXPECT_EQ(s.active_model().id, b.id);
  const auto all = s.list_models({});
  ASSERT_EQ(all.items.size(), 2u);
  EXPECT_EQ(all.items[0].id, b.id);  // newest first
  EXPECT_TRUE(all.items[0].active);
  EXPECT_TRUE(all.items[0].rejected.empty());
  EXPECT_TRUE(all.next_page_token.empty());
}

// The active model is kept in memory once read: every change of a finger's active model (and a
// model added in the place of a deleted one) must show in the next read.
TEST_F(TempDb, ActiveModelReadsFollowEveryChange) {
  Storage s(path());
  const auto a = s.add_model(model("a", -0.03), true);
  EXPECT_EQ(s.active_model(FingerSide::kLeft).name, "a");
  EXPECT_EQ(s.active_model(FingerSide::kRight).name, "a");
  const auto b = s.add_model(model("b", -0.04), true, {}, FingerSide::kLeft);
  EXPECT_EQ(s.active_model(FingerSide::kLeft).name, "b");
  EXPECT_DOUBLE_EQ(s.active_model(FingerSide::kLeft).model.lines().at(0).slope_n_per_mm, -0.04);
  EXPECT_EQ(s.active_model(FingerSide::kRight).name, "a");
  s.set_active_model(a.id, FingerSide::kLeft);
  EXPECT_EQ(s.active_model(FingerSide::kLeft).id, a.id);
  s.delete_model(b.id);
  const auto c = s.add_model(model("c", -0.05), true, {}, FingerSide::kRight);
  const auto right = s.active_model(FingerSide::kRight);
  EXPECT_EQ(right.id, c.id);
  EXPECT_EQ(right.name, "c");
  EXPECT_DOUBLE_EQ(right.model.lines().at(0).slope_n_per_mm, -0.05);
  EXPECT_TRUE(right.active);
  EXPECT_EQ(s.active_model(FingerSide::kLeft).name, "a");
}

TEST_F(TempDb, UnknownIdsAreNotFoundAndChangeNothing) {
  Storage s(path());
  const auto a = s.add_model(model("a", -0.03), true);
  EXPECT_THROW(s.get_model("model-99"), NotFound);
  EXPECT_THROW(s.get_model("garbage"), NotFound);
  EXPECT_THROW(s.set_active_model("model-99"), NotFound);
  EXPECT_EQ(s.active_model().id, a.id);
  EXPECT_THROW(s.get_profile("profile-1"), NotFound);
  EXPECT_THROW(s.latest_profile(), FailedPrecondition);
  EXPECT_THROW(s.get_template("thin"), NotFound);
}

TEST_F(TempDb, OnlyCanonicalIdsAreFound) {
  Storage s(path());
  s.add_model(model("a", -0.03), true);
  const auto b = s.add_model(model("b", -0.04), false);
  for (const char* alias : {"model-02", "model-0002", "model-+2", "model- 2", "model-2 "}) {
    EXPECT_THROW(s.get_model(alias), NotFound) << alias;
    EXPECT_THROW(s.set_active_model(alias), NotFound) << alias;
  }
  EXPECT_EQ(s.active_model().id, "model-1");  // no alias activated anything
  EXPECT_EQ(s.get_model(b.id).name, "b");
}

TEST_F(TempDb, ProfilesNewestFirstAndPaged) {
  Storage s(path());
  const auto first = s.add_profile(profile(1.3));
  const auto second = s.add_profile(profile(1.4));
  const auto third = s.add_profile(profile(1.5));
  EXPECT_EQ(first.id, "profile-1");
  EXPECT_EQ(s.latest_profile().id, third.id);
  EXPECT_EQ(s.latest_profile_id(), third.id);
  EXPECT_DOUBLE_EQ(s.get_profile(first.id).profile.gap_mm, 1.3);
  EXPECT_EQ(s.get_profile(first.id).profile.steps.size(), 1u);
  EXPECT_EQ(s.get_profile(first.id).classification.label, "thin");
  const auto p1 = s.list_profiles({2, ""});
  ASSERT_EQ(p1.items.size(), 2u);
  EXPECT_EQ(p1.items[0].id, third.id);
  EXPECT_EQ(p1.items[1].id, second.id);
  ASSERT_FALSE(p1.next_page_token.empty());
  const auto p2 = s.list_profiles({2, p1.next_page_token});
  ASSERT_EQ(p2.items.size(), 1u);
  EXPECT_EQ(p2.items[0].id, first.id);
  EXPECT_TRUE(p2.next_page_token.empty());
  EXPECT_EQ(s.list_profiles({}).items.size(), 3u);
  EXPECT_THROW(s.list_profiles({2, "not-a-token"}), InvalidArgument);
}

TEST_F(TempDb, PageSizeIsCappedAtTheMaximum) {
  Storage s(path());
  for (std::uint32_t i = 0; i < kMaxPageSize + 5; ++i) s.begin_operation("GetState");
  const auto page = s.list_operations({kMaxPageSize * 10, ""});
  EXPECT_EQ(page.items.size(), kMaxPageSize);
  EXPECT_FALSE(page.next_page_token.empty());
  EXPECT_EQ(s.list_operations({}).items.size(), kDefaultPageSize);
  EXPECT_EQ(s.list_operations({0, page.next_page_token}).items.size(), 5u);
}

TEST_F(TempDb, DeleteRefusesTheActiveModelAndRemovesOthers) {
  Storage s(path());
  const auto a = s.add_model(model("a", -0.03), true);
  const auto b = s.add_model(model("b", -0.04), false);
  try {
    s.delete_model(a.id);
    ADD_FAILURE() << "the active model was deleted";
  } catch (const FailedPrecondition& e) {
    EXPECT_EQ(e.reason(), "MODEL_ACTIVE");
  }
  EXPECT_EQ(s.get_model(a.id).name, "a");
  s.delete_model(b.id);
  EXPECT_THROW(s.get_model(b.id), NotFound);
  EXPECT_THROW(s.delete_model(b.id), NotFound);
  const auto p1 = s.add_profile(profile(1.0));
  const auto p2 = s.add_profile(profile(2.0));
  s.delete_profile(p2.id);
  EXPECT_EQ(s.latest_profile_id(), p1.id);  // the cache follows the delete
  s.put_templates({tmpl("thin", 0.1)}, false);
  s.delete_template("thin");
  EXPECT_EQ(s.template_count(), 0u);
  EXPECT_THROW(s.delete_template("thin"), NotFound);
}

TEST_F(TempDb, TemplateImportIsAllOrNothing) {
  Storage s(path());
  s.put_templates({tmpl("thin", 0.1)}, false);
  // "slim" is new but "thin" exists: nothing of this import may be stored.
  EXPECT_THROW(s.put_templates({tmpl("slim", 0.3), tmpl("thin", 9.0)}, false), FailedPrecondition);
  ASSERT_EQ(s.all_templates().size(), 1u);
  EXPECT_DOUBLE_EQ(s.get_template("thin").tmpl.points.at(0).force_n, 0.1);
  s.put_templates({tmpl("thin", 0.2)}, true);
  EXPECT_DOUBLE_EQ(s.get_template("thin").tmpl.points.at(0).force_n, 0.2);
  s.put_templates({tmpl("a", 0.2), tmpl("b", 0.2)}, false);
  const auto page = s.list_templates({2, ""});
  ASSERT_EQ(page.items.size(), 2u);
  EXPECT_EQ(page.items[0].tmpl.label, "a");
  const auto rest = s.list_templates({2, page.next_page_token});
  ASSERT_EQ(rest.items.size(), 1u);
  EXPECT_EQ(rest.items[0].tmpl.label, "thin");
}

TEST_F(TempDb, SeedsOnlyOnce) {
  Storage s(path());
  EXPECT_TRUE(s.seed_if_new(model("builtin", -0.03), {tmpl("thin", 0.1), tmpl("thick", 1.0)}));
  EXPECT_EQ(s.active_model().name, "builtin");
  EXPECT_EQ(s.all_templates().size(), 2u);
  s.put_templates({tmpl("thin", 0.5)}, true);
  EXPECT_FALSE(s.seed_if_new(model("again", -0.01), {tmpl("thin", 0.1)}));
  EXPECT_EQ(s.list_models({}).items.size(), 1u);
  EXPECT_DOUBLE_EQ(s.get_template("thin").tmpl.points.at(0).force_n, 0.5);
}

TEST_F(TempDb, EverythingSurvivesReopen) {
  std::string op;
  {
    Storage s(path());
    s.seed_if_new(model("builtin", -0.03), {tmpl("thin", 0.1)});
    s.add_model(model("fit", -0.02), true);
    StoredProfile p = profile(1.0);
    p.profile.object_width_mm = 20.9;
    s.add_profile(p);
    op = s.begin_operation("SenseStiffness");
    s.finish_operation(op, "OK", "", "done", "profile-1");
  }
  Storage s(path());
  EXPECT_EQ(s.active_model().name, "fit");
  EXPECT_EQ(s.list_models({}).items.size(), 2u);
  EXPECT_DOUBLE_EQ(s.latest_profile().profile.object_width_mm, 20.9);
  EXPECT_EQ(s.get_template("thin").tmpl.label, "thin");
  EXPECT_FALSE(s.seed_if_new(model("builtin", -0.03), {}));
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), 1u);
  EXPECT_EQ(ops[0].id, op);
  EXPECT_EQ(ops[0].name, "SenseStiffness");
  EXPECT_EQ(ops[0].status_code, "OK");
  EXPECT_EQ(ops[0].result_id, "profile-1");
  EXPECT_TRUE(ops[0].end_unix_ms.has_value());
}

TEST_F(TempDb, OperationsLeftOpenAreClosedAsInterrupted) {
  std::string done, open;
  {
    Storage s(path());
    done = s.begin_operation("Grasp");
    s.finish_operation(done, "OK", "", "", "");
    open = s.begin_operation("SenseStiffness");  // the daemon "dies" here
  }
  Storage s(path());
  EXPECT_EQ(s.close_interrupted_operations(), 1);
  EXPECT_EQ(s.close_interrupted_operations(), 0);
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), 2u);
  EXPECT_EQ(ops[0].id, open);
  EXPECT_EQ(ops[0].status_code, "INTERRUPTED");
  EXPECT_EQ(ops[0].reason, "DAEMON_DIED");
  EXPECT_TRUE(ops[0].end_unix_ms.has_value());
  EXPECT_EQ(ops[1].status_code, "OK");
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

// A reserved operation (a dry-run plan) is written once, complete, at its end; the ids of reserved
// and begun operations never collide, also across a reload of the caches and a reopen.
TEST_F(TempDb, ReservedOperationsAreRecordedWholeAndIdsNeverRepeat) {
  std::string reserved, begun, late;
  {
    Storage s(path());
    reserved = s.reserve_operation();
    begun = s.begin_operation("SenseStiffness");
    EXPECT_NE(reserved, begun);
    ASSERT_EQ(s.list_operations({}).items.size(), 1u);  // the reserved one is not written yet
    s.add_profile(profile(1.0));
    s.delete_profile("profile-1");  // reloads the caches
    late = s.begin_operation("Stop");
    EXPECT_NE(late, reserved);
    s.record_operation(reserved, "Grasp", 1234, "OK", "", "", "profile-7");
  }
  Storage s(path());
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), 3u);
  const auto it =
      std::find_if(ops.begin(), ops.end(), [&](const auto& o) { return o.id == reserved; });
  ASSERT_NE(it, ops.end());
  EXPECT_EQ(it->name, "Grasp");
  EXPECT_EQ(it->start_unix_ms, 1234);
  EXPECT_TRUE(it->end_unix_ms.has_value());
  EXPECT_EQ(it->status_code, "OK");
  EXPECT_EQ(it->result_id, "profile-7");
  EXPECT_EQ(s.close_interrupted_operations(), 2);  // begun and late were never finished
  const std::string next = s.begin_operation("Release");
  for (const auto& o : ops) EXPECT_NE(o.id, next);
}

// The latest profile is served from memory and stays what the database holds.
TEST_F(TempDb, LatestProfileFromMemoryFollowsAddsAndDeletes) {
  Storage s(path());
  StoredProfile a = profile(1.0), b = profile(2.0);
  a.profile.object_width_mm = 11.0;
  b.profile.object_width_mm = 22.0;
  const StoredProfile first = s.add_profile(a);
  const StoredProfile second = s.add_profile(b);
  EXPECT_EQ(s.latest_profile().id, second.id);
  EXPECT_DOUBLE_EQ(s.latest_profile().profile.object_width_mm, 22.0);
  EXPECT_DOUBLE_EQ(s.get_profile(first.id).profile.object_width_mm, 11.0);
  s.delete_profile(second.id);
  EXPECT_EQ(s.latest_profile().id, first.id);
  EXPECT_DOUBLE_EQ(s.latest_profile().profile.object_width_mm, 11.0);
  EXPECT_THROW(s.get_profile(second.id), NotFound);
  s.delete_profile(first.id);
  EXPECT_THROW(s.latest_profile(), FailedPrecondition);
}

// The classification's probabilities (issue 11) are new fields of the stored message: a profile
// stored before them reads NaN (unknown), not 0, and new ones round-trip.
TEST_F(TempDb, ClassificationProbabilitiesRoundTripAndOldProfilesReadUnknown) {
  v1::StiffnessProfile old;
  old.mutable_classification()->set_label("thin");
  auto* r = old.mutable_classification()->add_ranking();
  r->set_label("thin");
  r->set_score(0.8);
  r->set_distance(0.25);
  const auto read = wire::stored_profile_from_proto(old);
  EXPECT_TRUE(std::isnan(read.classification.probability));
  ASSERT_EQ(read.classification.ranking.size(), 1u);
  EXPECT_TRUE(std::isnan(read.classification.ranking[0].probability));
  EXPECT_TRUE(std::isnan(read.classification.ranking[0].rms_force_n));
  EXPECT_DOUBLE_EQ(read.classification.ranking[0].distance, 0.25);

  Storage s(path());
  StoredProfile p = profile(1.3);
  p.classification.probability = 0.75;
  p.classification.probability_steps = 7;
  p.classification.ranking = {{"thin", 0.8, 0.25, 0.04, 0.75}, {"slim", 0.6, 0.6, 0.1, 0.25}};
  const auto id = s.add_profile(p).id;
  Storage again(path());
  const auto back = again.get_profile(id).classification;
  EXPECT_DOUBLE_EQ(back.probability, 0.75);
  EXPECT_EQ(back.probability_steps, 7);
  ASSERT_EQ(back.ranking.size(), 2u);
  EXPECT_DOUBLE_EQ(back.ranking[1].probability, 0.25);
  EXPECT_DOUBLE_EQ(back.ranking[1].rms_force_n, 0.1);
}

}  // namespace
}  // namespace spg::storage
