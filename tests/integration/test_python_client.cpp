// The Python side against a real spgd (Debian's python3-grpcio): a client that decodes only the
// standard grpc-status-details-bin trailer, the spg_client package (progress stream, errors as
// exceptions), a reflection-only client (v1alpha and v1: every file, health Check), and the
// package installed with pip from a copy of its folder (no index, no download).
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "daemon.hpp"

namespace spg::test {
namespace {

namespace fs = std::filesystem;
using google::protobuf::Struct;
using google::protobuf::Value;

fs::path script(const std::string& name) {
  return source_dir() / "tests/integration/python" / name;
}

/// Runs a check script; returns its one JSON line (fails the test when it did not succeed).
Struct run_json(const std::vector<std::string>& argv, const fs::path& dir) {
  const auto r = run_process(argv, dir, std::chrono::seconds(180));
  Struct out;
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &out).ok()) << r.out << r.err;
  return out;
}

std::set<std::string> strings(const Value& list) {
  std::set<std::string> out;
  for (const auto& v : list.list_value().values()) out.insert(v.string_value());
  return out;
}

TEST(PythonClient, StandardTrailerAloneGivesReasonAndField) {
  TempDir dir("spg-py-std");
  Daemon daemon(dir.path());
  const Struct r = run_json({SPG_TEST_PYTHON, script("check_standard_errors.py").string(),
                             daemon.address(), SPG_TEST_PYTHON_STUBS},
                            dir.path());
  const auto& f = r.fields();
  EXPECT_EQ(f.at("grpc_code").string_value(), "OUT_OF_RANGE");
  EXPECT_EQ(f.at("code").number_value(), 11);  // google.rpc.Code OUT_OF_RANGE
  EXPECT_TRUE(f.at("same_message").bool_value());
  EXPECT_EQ(f.at("reason").string_value(), "PRESSURE_OUT_OF_RANGE");
  EXPECT_EQ(f.at("domain").string_value(), "spg");
  const auto& meta = f.at("metadata").struct_value().fields();
  EXPECT_EQ(meta.at("field").string_value(), "pressures_kpa");
  EXPECT_EQ(meta.at("range_hi").string_value(), "100");  // the config's max_pressure_kpa
  EXPECT_EQ(strings(f.at("violations")), std::set<std::string>{"pressures_kpa"});
  EXPECT_EQ(strings(f.at("types")),
            (std::set<std::string>{"type.googleapis.com/google.rpc.ErrorInfo",
                                   "type.googleapis.com/google.rpc.BadRequest",
                                   "type.googleapis.com/spg.v1.ErrorDetail"}));
}

TEST(PythonClient, PackageFollowsProgressAndRaisesTypedErrors) {
  TempDir dir("spg-py-client");
  Daemon daemon(dir.path(), DaemonOptions::for_object("slim"));
  const Struct r = run_json({SPG_TEST_PYTHON, script("check_client.py").string(), daemon.address(),
                             SPG_TEST_PYTHON_STUBS},
                            dir.path());
  const auto& f = r.fields();
  const auto steps = static_cast<unsigned>(f.at("profile_steps").number_value());
  EXPECT_EQ(steps, 11u);  // the study's sweep 0, 10, ..., 100 kPa
  EXPECT_EQ(f.at("latest_profile_id").string_value(), f.at("profile_id").string_value());
  // SetActiveModel with a side: only the right finger's changed (to the same model here), both
  // ids reported; a bad side raised ValueError before any call.
  EXPECT_EQ(f.at("left_before").string_value(), "model-1");
  EXPECT_EQ(f.at("right_after").string_value(), "model-1");
  EXPECT_EQ(f.at("left_after").string_value(), "model-1");
  EXPECT_EQ(f.at("bad_side").string_value(), "ValueError");
  // One "measured" event per sweep step, in order, each with the step's pressure.
  std::vector<unsigned> measured;
  for (const auto& v : f.at("progress").list_value().values()) {
    const auto& e = v.struct_value().fields();
    EXPECT_EQ(e.at("operation").string_value(), "SenseStiffness");
    EXPECT_EQ(static_cast<unsigned>(e.at("steps").number_value()), steps);
    EXPECT_FALSE(e.at("operation_id").string_value().empty());
    if (e.at("phase").string_value() != "measured") continue;
    const auto k = static_cast<unsigned>(e.at("step").number_value());
    measured.push_back(k);
    EXPECT_DOUBLE_EQ(e.at("pressure_kpa").number_value(), 10.0 * (k - 1));
  }
  std::vector<unsigned> expected(steps);
  for (unsigned i = 0; i < steps; ++i) expected[i] = i + 1;
  EXPECT_EQ(measured, expected);

  const auto& e = f.at("grasp_error").struct_value().fields();
  EXPECT_EQ(e.at("class").string_value(), "OutOfRangeError");
  EXPECT_EQ(e.at("code").string_value(), "OUT_OF_RANGE");
  EXPECT_EQ(e.at("reason").string_value(), "TARGET_UNREACHABLE");
  EXPECT_EQ(e.at("field").string_value(), "target_force_n");
  ASSERT_EQ(e.at("range").list_value().values_size(), 2);
  EXPECT_LT(e.at("range").list_value().values(1).number_value(), 50.0);
  EXPECT_EQ(strings(e.at("detail_types")),
            (std::set<std::string>{"BadRequest", "ErrorDetail", "ErrorInfo"}));
}

void expect_complete_reflection(const std::string& version) {
  TempDir dir("spg-py-refl");
  Daemon daemon(dir.path());
  const fs::path module =
      fs::path(SPG_TEST_GRPC_PY_STUBS) / "grpc/reflection" / version / "reflection_pb2.py";
  const Struct r = run_json(
      {SPG_TEST_PYTHON, script("check_reflection.py").string(), daemon.address(), module, version},
      dir.path());
  const auto& f = r.fields();
  EXPECT_EQ(f.at("errors").list_value().values_size(), 0) << f.at("errors").DebugString();
  const auto services = strings(f.at("services"));
  for (const char* s :
       {"spg.v1.Gripper", "grpc.health.v1.Health", "grpc.reflection.v1alpha.ServerReflection",
        "grpc.reflection.v1.ServerReflection"})
    EXPECT_EQ(services.count(s), 1u) << s;
  const auto files = strings(f.at("files"));
  for (const char* file : {"spg/v1/gripper.proto", "spg/v1/model.proto", "spg/v1/profile.proto",
                           "spg/v1/progress.proto", "google/protobuf/empty.proto",
                           "google/protobuf/timestamp.proto", "grpc/health/v1/health.proto"})
    EXPECT_EQ(files.count(file), 1u) << file;
  const auto& health = f.at("health").struct_value().fields();
  EXPECT_EQ(health.at("").string_value(), "SERVING");
  EXPECT_EQ(health.at("spg.v1.Gripper").string_value(), "SERVING");
  EXPECT_EQ(strings(f.at("gripper_methods")).count("SenseStiffnessStream"), 1u);
}

TEST(PythonClient, ReflectionV1alphaDescribesEveryServiceIncludingHealth) {
  expect_complete_reflection("v1alpha");
}

TEST(PythonClient, ReflectionV1DescribesEveryServiceIncludingHealth) {
  expect_complete_reflection("v1");
}

TEST(PythonClient, PackageInstallsWithPipWithoutAnIndex) {
  TempDir dir("spg-py-pip");
  // A copy of the package folder: pip builds in the tree it is given.
  const fs::path src = dir.path() / "spg-client";
  fs::create_directories(src);
  for (const char* item : {"pyproject.toml", "setup.py", "src"})
    fs::copy(source_dir() / "clients/python" / item, src / item, fs::copy_options::recursive);
  const fs::path site = dir.path() / "site";
  const auto install = run_process(
      {SPG_TEST_PYTHON, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-deps",
       "--disable-pip-version-check", "--target", site.string(), src.string()},
      dir.path(), std::chrono::seconds(240),
      {"SPG_PROTO_ROOT=" + (source_dir() / "proto").string(), "PIP_NO_CACHE_DIR=1"});
  ASSERT_EQ(install.exit_code, 0) << install.out << install.err;
  const auto use =
      run_process({SPG_TEST_PYTHON, "-c",
                   "import spg_client, spg.v1.gripper_pb2_grpc as g, google.rpc.status_pb2 as s; "
                   "print(spg_client.Client.__module__, g.GripperStub.__name__, "
                   "s.Status.DESCRIPTOR.full_name)"},
                  dir.path(), std::chrono::seconds(60), {"PYTHONPATH=" + site.string()});
  ASSERT_EQ(use.exit_code, 0) << use.err;
  EXPECT_EQ(use.out, "spg_client.client GripperStub google.rpc.Status\n");
}

}  // namespace
}  // namespace spg::test
