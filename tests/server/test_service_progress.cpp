// The *Stream RPCs in-process: progress as the operation runs, then exactly one result (the same
// as the unary call's); a refused request ends the stream with the unary call's status.
#include <cmath>
#include <vector>

#include "google/rpc/error_details.pb.h"
#include "service_fixture.hpp"

namespace spg::server::testing {
namespace {

using grpc::StatusCode;

template <class Event, class Reader>
std::vector<Event> read_all(Reader& reader) {
  std::vector<Event> events;
  Event e;
  for (int i = 0; i < 100000 && reader.Read(&e); ++i) events.push_back(e);
  return events;
}

TEST_F(ServiceTest, SenseStreamReportsEveryStepThenTheResult) {
  auto c = ctx();
  v1::SenseStiffnessRequest req;
  for (double p : {0.0, 20.0, 40.0, 60.0, 80.0}) req.add_pressures_kpa(p);
  auto reader = stub_->SenseStiffnessStream(c.get(), req);
  const auto events = read_all<v1::SenseStiffnessEvent>(*reader);
  const grpc::Status s = reader->Finish();
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_GE(events.size(), 2u);
  ASSERT_TRUE(events.back().has_result());
  const auto& result = events.back().result();
  const auto& profile = result.profile();
  ASSERT_EQ(profile.steps_size(), 5);

  std::vector<double> measured;
  std::string last_phase;
  for (size_t i = 0; i + 1 < events.size(); ++i) {
    ASSERT_TRUE(events[i].has_progress()) << i;
    const auto& p = events[i].progress();
    EXPECT_EQ(p.operation(), "SenseStiffness");
    EXPECT_EQ(p.operation_id(), result.operation_id());
    EXPECT_EQ(p.steps(), 5u);
    EXPECT_LE(p.step(), 5u);
    if (p.phase() == "measured") {
      EXPECT_EQ(p.step(), measured.size() + 1);
      measured.push_back(p.pressure_kpa());
      // The stored step's deflection is the one reported as it was measured.
      const auto& stored = profile.steps(static_cast<int>(measured.size() - 1));
      if (std::isfinite(p.deflection_mm())) {
        EXPECT_NEAR(p.deflection_mm(), stored.deflection_mm(), 1e-9);
      }
    }
    last_phase = p.phase();
  }
  EXPECT_EQ(measured, (std::vector<double>{0, 20, 40, 60, 80}));
  EXPECT_EQ(last_phase, "done");
  // Stored like the unary call's result.
  v1::StiffnessProfile stored;
  v1::GetProfileRequest get;
  auto c2 = ctx();
  ASSERT_TRUE(stub_->GetProfile(c2.get(), get, &stored).ok());
  EXPECT_EQ(stored.id(), profile.id());
}

TEST_F(ServiceTest, ClosedLoopGraspStreamReportsEachIteration) {
  sense_ok();
  v1::GraspRequest req;
  req.set_target_force_n(0.5);
  req.set_closed_loop(true);
  auto c = ctx();
  auto reader = stub_->GraspStream(c.get(), req);
  const auto events = read_all<v1::GraspEvent>(*reader);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_FALSE(events.empty());
  ASSERT_TRUE(events.back().has_result());
  const auto& r = events.back().result();
  ASSERT_GT(r.iterations_size(), 0);
  ASSERT_EQ(events.size(), static_cast<size_t>(r.iterations_size()) + 1);
  for (int i = 0; i < r.iterations_size(); ++i) {
    const auto& p = events[static_cast<size_t>(i)].progress();
    EXPECT_EQ(p.operation(), "Grasp");
    EXPECT_EQ(p.step(), static_cast<unsigned>(i + 1));
    EXPECT_NEAR(p.pressure_kpa(), r.iterations(i).applied_pressure_kpa(), 1e-6);
    EXPECT_NEAR(p.deflection_mm(), r.iterations(i).measured_deflection_mm(), 1e-9);
  }
}

TEST_F(ServiceTest, RefusedStreamEndsWithTheUnaryStatusAndNoEvent) {
  v1::SenseStiffnessRequest req;
  req.add_pressures_kpa(50);
  req.add_pressures_kpa(150);
  auto c = ctx();
  auto reader = stub_->SenseStiffnessStream(c.get(), req);
  const auto events = read_all<v1::SenseStiffnessEvent>(*reader);
  const grpc::Status s = reader->Finish();
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(s.error_code(), StatusCode::OUT_OF_RANGE);
  EXPECT_EQ(detail_of(*c).reason(), "PRESSURE_OUT_OF_RANGE");
  google::rpc::Status standard;
  ASSERT_TRUE(standard.ParseFromString(s.error_details()));
  google::rpc::ErrorInfo info;
  ASSERT_TRUE(standard.details(0).UnpackTo(&info));
  EXPECT_EQ(info.reason(), "PRESSURE_OUT_OF_RANGE");
}

}  // namespace
}  // namespace spg::server::testing
