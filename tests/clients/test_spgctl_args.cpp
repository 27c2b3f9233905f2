// spgctl's argument handling, run in-process: usage errors never reach a server.
#include <gtest/gtest.h>

#include <sstream>

#include "app.hpp"

namespace {

struct Run {
  int code;
  std::string out;
  std::string err;
};

Run spgctl(std::vector<std::string> args) {
  args.insert(args.begin(), "spgctl");
  std::ostringstream out;
  std::ostringstream err;
  // Nothing listens on port 1: any call that does go out fails fast with UNAVAILABLE.
  args.insert(args.begin() + 1, {"--address", "127.0.0.1:1", "--timeout", "5"});
  const int code = spg::ctl::run(args, out, err);
  return {code, out.str(), err.str()};
}

TEST(SpgctlArgs, HelpListsEverySubcommandAndExitsZero) {
  const auto r = spgctl({"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"info", "state", "fit-model", "sense", "grasp", "release", "stop",
                          "models", "profiles", "templates", "plot", "operations"}) {
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  }
}

TEST(SpgctlArgs, SubcommandHelpShowsItsOptions) {
  const auto r = spgctl({"grasp", "--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* opt :
       {"--force", "--deformation", "--pressure", "--profile", "--dry-run", "--closed-loop"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
}

TEST(SpgctlArgs, MissingOrUnknownSubcommandIsAUsageError) {
  EXPECT_EQ(spgctl({}).code, spg::ctl::kExitUsage);
  const auto r = spgctl({"frobnicate"});
  EXPECT_EQ(r.code, spg::ctl::kExitUsage);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
  EXPECT_EQ(spgctl({"models"}).code, spg::ctl::kExitUsage);
  EXPECT_EQ(spgctl({"templates", "show"}).code, spg::ctl::kExitUsage);
  EXPECT_EQ(spgctl({"models", "activate"}).code, spg::ctl::kExitUsage);
}

TEST(SpgctlArgs, ABadSideIsAUsageErrorThatNeverReachesTheServer) {
  // Nothing listens on port 1: a call that went out would end UNAVAILABLE, not as usage.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"fit-model", "--table", "x.csv", "--side", "middle"},
        std::vector<std::string>{"fit-model", "--rig", "--side", "LEFT"},
        std::vector<std::string>{"models", "activate", "model-1", "--side", ""},
        std::vector<std::string>{"models", "activate", "model-1", "--side", "2"}}) {
    const auto r = spgctl(args);
    EXPECT_EQ(r.code, spg::ctl::kExitUsage) << args.back() << ": " << r.err;
    EXPECT_NE(r.err.find("--side"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("UNAVAILABLE"), std::string::npos) << r.err;
  }
  // A good side passes the parser: the call goes out and fails on the missing server.
  for (const char* side : {"left", "right", "both"}) {
    const auto r = spgctl({"models", "activate", "model-1", "--side", side});
    EXPECT_NE(r.code, spg::ctl::kExitUsage) << side << ": " << r.err;
    EXPECT_NE(r.err.find("UNAVAILABLE"), std::string::npos) << side << ": " << r.err;
  }
  const auto help = spgctl({"models", "activate", "--help"});
  EXPECT_NE(help.out.find("--side"), std::string::npos);
}

TEST(SpgctlArgs, GraspTargetsAreMutuallyExclusiveAndOneIsRequired) {
  auto r = spgctl({"grasp", "--force", "1", "--pressure", "30"});
  EXPECT_EQ(r.code, spg::ctl::kExitUsage);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  r = spgctl({"grasp", "--deformation", "1", "--force", "1"});
  EXPECT_EQ(r.code, spg::ctl::kExitUsage);
  r = spgctl({"grasp", "--dry-run"});
  EXPECT_EQ(r.code, spg::ctl::kExitUsage);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  r = spgctl({"grasp", "--force", "one"});
  EXPECT_EQ(r.code, spg::ctl::kExitUsage);
}

TEST(SpgctlArgs, FitModelNeedsATableOrTheRigButNotBoth) {
  EXPECT_EQ(spgctl({"fit-model"}).code, spg::ctl::kExitUsage);
  EXPECT_EQ(spgctl({"fit-model", "--table", "x.csv", "--rig"}).code, spg::ctl::kExitUsage);
  EXPECT_EQ(spgctl({"fit-model", "--deflections", "0", "8", "0.2"}).code, spg::ctl::kExitUsage);
  const auto r = spgctl({"fit-model", "--table", "/nonexistent/table.csv"});
  EXPECT_EQ(r.code, spg::ctl::kExitLocal);
  EXPECT_NE(r.err.find("/nonexistent/table.csv"), std::string::npos) << r.err;
}

TEST(SpgctlArgs, TimeoutMustBePositive) {
  std::ostringstream out, err;
  EXPECT_EQ(spg::ctl::run({"spgctl", "--timeout", "0", "info"}, out, err), spg::ctl::kExitUsage);
  EXPECT_EQ(spg::ctl::run({"spgctl", "--timeout", "-3", "info"}, out, err), spg::ctl::kExitUsage);
  EXPECT_EQ(spg::ctl::run({"spgctl", "--timeout", "soon", "info"}, out, err), spg::ctl::kExitUsage);
}

TEST(SpgctlArgs, PlotNeedsAnOutputFile) {
  EXPECT_EQ(spgctl({"plot", "profile-1"}).code, spg::ctl::kExitUsage);
}

TEST(SpgctlArgs, UnreachableServerGivesTheStatusNameOnStderr) {
  const auto r = spgctl({"info"});
  EXPECT_EQ(r.code, spg::ctl::kExitRpc);
  EXPECT_EQ(r.err.rfind("UNAVAILABLE", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(SpgctlArgs, WithJsonAFailureIsOneJsonObjectOnStderr) {
  const auto r = spgctl({"--json", "info"});
  EXPECT_EQ(r.code, spg::ctl::kExitRpc);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err.rfind("{\"code\":\"UNAVAILABLE\"", 0), 0u) << r.err;
  const auto local = spgctl({"--json", "fit-model", "--table", "/nonexistent/table.csv"});
  EXPECT_EQ(local.code, spg::ctl::kExitLocal);
  EXPECT_EQ(local.err.rfind("{\"code\":\"LOCAL_ERROR\"", 0), 0u) << local.err;
}

TEST(SpgctlArgs, GlobalOptionsAreAcceptedAfterTheSubcommand) {
  std::ostringstream out, err;
  const int code = spg::ctl::run(
      {"spgctl", "state", "--json", "--address", "127.0.0.1:1", "--timeout", "5"}, out, err);
  EXPECT_EQ(code, spg::ctl::kExitRpc) << err.str();
  // --json after the subcommand took effect: the failure is JSON.
  EXPECT_EQ(err.str().rfind("{\"code\":\"UNAVAILABLE\",\"code_number\":14,", 0), 0u) << err.str();
  EXPECT_NE(err.str().find("\"details\":[]}"), std::string::npos) << "no server, no details";
}

}  // namespace
