// The Python cell-controller example (Debian's python3-grpcio, stubs generated at build time) run
// against a real spgd: it senses, grasps by force in closed loop and reports; checked with the
// mock's truth.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "daemon.hpp"
#include "spg/client/client.hpp"
#include "truth.hpp"

namespace spg::test {
namespace {

using namespace std::chrono_literals;

TEST(PythonExample, SensesAndGraspsByForce) {
  TempDir dir("spg-python");
  const auto options = DaemonOptions::for_object("slim");
  Daemon daemon(dir.path(), options);
  const MockTruth truth(options.driver);
  const double target_n = 0.6;
  const auto r =
      run_process({SPG_TEST_PYTHON, (source_dir() / "clients/python/spg_cell_example.py").string(),
                   "--address", daemon.address(), "--force", "0.6", "--closed-loop", "--no-release",
                   "--stubs", SPG_TEST_PYTHON_STUBS},
                  dir.path(), std::chrono::seconds(180));
  ASSERT_FALSE(r.timed_out);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("classified as slim"), std::string::npos) << r.out;
  const auto pos = r.out.rfind("RESULT ");
  ASSERT_NE(pos, std::string::npos) << r.out;
  google::protobuf::Struct result;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out.substr(pos + 7), &result).ok());
  const auto& f = result.fields();
  EXPECT_EQ(f.at("label").string_value(), "slim");
  EXPECT_EQ(f.at("outcome").string_value(), "GRASP_OUTCOME_CONVERGED");
  EXPECT_DOUBLE_EQ(f.at("target_force_n").number_value(), target_n);
  const double applied = f.at("applied_pressure_kpa").number_value();
  EXPECT_NEAR(truth.at(applied).force_n, target_n, 0.05) << "true force at " << applied << " kPa";

  // The example left the grasp held (--no-release): the daemon agrees, and releases.
  const client::Client c({daemon.address(), 30s});
  const auto state = c.get_state().state();
  EXPECT_EQ(state.kind(), v1::GRIPPER_STATE_KIND_HOLDING);
  EXPECT_NEAR(state.commanded_pressure_kpa(), applied, 0.11);
  // The closed loop stored a revision of the sensed profile (the online estimate): it is the
  // latest profile now.
  const std::string revised = f.at("revised_profile_id").string_value();
  EXPECT_FALSE(revised.empty());
  EXPECT_NE(revised, f.at("profile_id").string_value());
  EXPECT_EQ(state.latest_profile_id(), revised);
  c.release();

  // A failing call: exit 1 with the status code name on stderr.
  const auto bad = run_process(
      {SPG_TEST_PYTHON, (source_dir() / "clients/python/spg_cell_example.py").string(), "--address",
       daemon.address(), "--force", "50", "--stubs", SPG_TEST_PYTHON_STUBS},
      dir.path(), std::chrono::seconds(180));
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_EQ(bad.err.rfind("OUT_OF_RANGE: ", 0), 0u) << bad.err;
}

// The same example over mutual TLS with the certificates of deploy/make-test-certs.sh, leases on:
// with --lease it holds the lease for its motions; without, the sweep is refused; a bearer token
// (--token-file) is the identity even on a certificate of a lower role.
TEST(PythonExample, OverMutualTlsWithTheLease) {
  TempDir dir("spg-python-tls");
  const auto pki = dir.path() / "pki";
  const auto certs = run_process(
      {"/bin/bash", (source_dir() / "deploy/make-test-certs.sh").string(), pki.string()},
      dir.path(), std::chrono::seconds(60));
  ASSERT_EQ(certs.exit_code, 0) << certs.out << certs.err;
  auto options = DaemonOptions::for_object("slim");
  const std::string p = pki.string() + "/";
  options.extra_yaml = "tls: {cert: " + p + "server.crt, key: " + p +
                       "server.key, client_ca: " + p + "ca.crt, require_client_cert: true}\n" +
                       "auth: {token_file: " + p +
                       "tokens.txt, identities: {operator-1: operator, observer-1: observer}}\n" +
                       "leases: {enabled: true, timeout_s: 5}\n";
  Daemon daemon(dir.path(), options);
  const auto run = [&](const std::string& who, bool lease, const std::string& token) {
    std::vector<std::string> argv{
        SPG_TEST_PYTHON, (source_dir() / "clients/python/spg_cell_example.py").string(),
        "--address",     daemon.address(),
        "--force",       "0.6",
        "--pressures",   "0,20,40,60,80,100",
        "--stubs",       SPG_TEST_PYTHON_STUBS,
        "--ca",          p + "ca.crt",
        "--cert",        p + who + ".crt",
        "--key",         p + who + ".key"};
    if (lease) argv.push_back("--lease");
    if (!token.empty()) argv.insert(argv.end(), {"--token-file", p + token + ".token"});
    return run_process(argv, dir.path(), std::chrono::seconds(180));
  };
  const auto held = run("operator-1", true, "");
  ASSERT_EQ(held.exit_code, 0) << held.out << held.err;
  EXPECT_NE(held.out.find("lease held by operator-1"), std::string::npos) << held.out;
  EXPECT_NE(held.out.find("RESULT "), std::string::npos) << held.out;

  const auto without = run("operator-1", false, "");
  EXPECT_EQ(without.exit_code, 1) << without.out << without.err;
  EXPECT_EQ(without.err.rfind("FAILED_PRECONDITION: LEASE_REQUIRED: ", 0), 0u) << without.err;

  const auto observer = run("observer-1", true, "");
  EXPECT_EQ(observer.exit_code, 1);
  EXPECT_EQ(observer.err.rfind("PERMISSION_DENIED: ROLE_REQUIRED: ", 0), 0u) << observer.err;
  const auto by_token = run("observer-1", true, "operator-1");
  EXPECT_EQ(by_token.exit_code, 0) << by_token.out << by_token.err;
}

}  // namespace
}  // namespace spg::test
