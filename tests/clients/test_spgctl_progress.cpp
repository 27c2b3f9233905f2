// spgctl's progress display (bar on a terminal, lines otherwise, none with --json) and its JSON
// errors, in-process.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "errors.hpp"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "progress.hpp"

namespace spg::ctl {
namespace {

v1::OperationProgress step(unsigned k, unsigned n, const std::string& phase, double kpa) {
  v1::OperationProgress p;
  p.set_operation("SenseStiffness");
  p.set_operation_id("op-3");
  p.set_phase(phase);
  p.set_step(k);
  p.set_steps(n);
  p.set_pressure_kpa(kpa);
  p.set_deflection_mm(NAN);
  p.set_force_n(NAN);
  return p;
}

TEST(SpgctlProgress, AutoIsABarOnATerminalLinesOtherwiseAndNoneWithJson) {
  EXPECT_EQ(progress_mode("auto", true, false), ProgressMode::kBar);
  EXPECT_EQ(progress_mode("auto", false, false), ProgressMode::kLines);
  EXPECT_EQ(progress_mode("auto", true, true), ProgressMode::kNone);
  EXPECT_EQ(progress_mode("bar", false, true), ProgressMode::kBar);
  EXPECT_EQ(progress_mode("none", true, false), ProgressMode::kNone);
  EXPECT_THROW(progress_mode("fancy", true, false), std::invalid_argument);
}

TEST(SpgctlProgress, BarFillsInProportion) {
  EXPECT_EQ(progress_bar(0, 4, 8), "[........] 0/4");
  EXPECT_EQ(progress_bar(1, 4, 8), "[##......] 1/4");
  EXPECT_EQ(progress_bar(4, 4, 8), "[########] 4/4");
  EXPECT_EQ(progress_bar(9, 4, 8), "[########] 4/4");         // clamped
  EXPECT_EQ(progress_bar(3, 11, 11), "[###........]  3/11");  // counts aligned on "11/11"
  EXPECT_EQ(progress_bar(0, 0, 4), "[....] 0/0");
}

TEST(SpgctlProgress, LinesNameStepPhaseAndWhatWasMeasured) {
  std::ostringstream err;
  {
    ProgressView view(err, ProgressMode::kLines);
    view.show(step(0, 11, "rest", 0));
    auto measured = step(4, 11, "measured", 30);
    measured.set_deflection_mm(0.5124);
    measured.set_force_n(0.21);
    view.show(measured);
  }
  EXPECT_EQ(err.str(),
            "SenseStiffness op-3 step 0/11 rest 0.0 kPa\n"
            "SenseStiffness op-3 step 4/11 measured 30.0 kPa deflection 0.512 mm force 0.210 N\n");
}

TEST(SpgctlProgress, BarIsRedrawnInPlaceAndClearedAtTheEnd) {
  std::ostringstream err;
  ProgressView view(err, ProgressMode::kBar);
  view.show(step(1, 2, "settle", 10));
  view.show(step(2, 2, "capture", 20));
  view.finish();
  view.finish();  // once
  const std::string s = err.str();
  EXPECT_EQ(s.find('\n'), std::string::npos) << s;
  EXPECT_NE(s.find("\r\033[K[############............] 1/2 SenseStiffness settle 10.0 kPa"),
            std::string::npos)
      << s;
  EXPECT_EQ(s.substr(s.size() - 4), "\r\033[K");
  std::ostringstream none;
  ProgressView quiet(none, ProgressMode::kNone);
  quiet.show(step(1, 2, "settle", 10));
  quiet.finish();
  EXPECT_TRUE(none.str().empty());
}

TEST(SpgctlErrors, JsonCarriesCodeReasonMessageAndTheStandardDetails) {
  v1::ErrorDetail detail;
  detail.set_reason("TARGET_UNREACHABLE");
  detail.set_domain("spg.v1");
  detail.set_field("target_force_n");
  google::rpc::Status standard;
  standard.set_code(11);
  google::rpc::ErrorInfo info;
  info.set_reason("TARGET_UNREACHABLE");
  info.set_domain("spg");
  (*info.mutable_metadata())["field"] = "target_force_n";
  standard.add_details()->PackFrom(info);
  standard.add_details()->PackFrom(detail);
  const client::RpcError e(grpc::StatusCode::OUT_OF_RANGE,
                           "[TARGET_UNREACHABLE] target 50 N is \"too\" much", detail,
                           standard.SerializeAsString());
  const std::string text = error_json(e);
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;
  google::protobuf::Struct o;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text, &o).ok()) << text;
  const auto& f = o.fields();
  EXPECT_EQ(f.at("code").string_value(), "OUT_OF_RANGE");
  EXPECT_EQ(f.at("code_number").number_value(), 11);
  EXPECT_EQ(f.at("reason").string_value(), "TARGET_UNREACHABLE");
  EXPECT_EQ(f.at("message").string_value(), "target 50 N is \"too\" much");
  const auto& d = f.at("details").list_value().values();
  ASSERT_EQ(d.size(), 2);
  EXPECT_EQ(d.Get(0).struct_value().fields().at("@type").string_value(),
            "type.googleapis.com/google.rpc.ErrorInfo");
  EXPECT_EQ(d.Get(1).struct_value().fields().at("field").string_value(), "target_force_n");

  // No standard trailer (an older server): the ErrorDetail alone.
  const client::RpcError old(grpc::StatusCode::NOT_FOUND, "[PROFILE_NOT_FOUND] no", detail);
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(error_json(old), &o).ok());
  ASSERT_EQ(o.fields().at("details").list_value().values_size(), 1);
  EXPECT_EQ(o.fields()
                .at("details")
                .list_value()
                .values(0)
                .struct_value()
                .fields()
                .at("@type")
                .string_value(),
            "type.googleapis.com/spg.v1.ErrorDetail");

  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(local_error_json("LOCAL_ERROR", "x"), &o).ok());
  EXPECT_EQ(o.fields().at("code").string_value(), "LOCAL_ERROR");
  EXPECT_EQ(o.fields().at("details").list_value().values_size(), 0);
}

}  // namespace
}  // namespace spg::ctl
