// spg-telemetry-systest SCENARIO TESTPUB CLIENT LOOPBACK_XML WORK_DIR [SPGD SPGCTL]
// Runs one scenario with its own Cyclone DDS discovery tag, so parallel tests stay apart.
#include <cstdio>
#include <cstring>

#include "systest.hpp"

int main(int argc, char** argv) {
  if (argc != 6 && argc != 8) {
    std::fprintf(stderr,
                 "usage: %s fanout|late-joiner|two-grippers|bad-config TESTPUB CLIENT "
                 "LOOPBACK_XML WORK_DIR [SPGD SPGCTL]\n",
                 argv[0]);
    return 2;
  }
  using namespace spg::ddstest;
  const std::string scenario = argv[1];
  Env env{argv[2], argv[3], argv[4], make_dir(argv[5], scenario), {}, {}, {}};
  if (argc == 8) {
    env.spgd = argv[6];
    env.spgctl = argv[7];
  }
  if (env.dir.empty()) {
    std::fprintf(stderr, "cannot create a scratch directory under %s\n", argv[5]);
    return 2;
  }
  env.config = make_config(env.loopback, unique_tag("spg-" + scenario), env.dir);
  if (env.config.empty()) {
    std::fprintf(stderr, "no <Discovery> in %s\n", env.loopback.c_str());
    return 2;
  }
  std::printf("scenario %s, scratch %s, config %s\n", scenario.c_str(), env.dir.c_str(),
              env.config.c_str());
  if (scenario == "fanout") {
    return fanout(env);
  }
  if (scenario == "late-joiner") {
    return late_joiner(env);
  }
  if (scenario == "two-grippers") {
    return two_grippers(env);
  }
  if (scenario == "bad-config") {
    return bad_config(env);
  }
  if (scenario == "daemon-sweep" && !env.spgd.empty()) {
    return daemon_sweep(env);
  }
  if (scenario == "daemon-two" && !env.spgd.empty()) {
    return two_daemons(env);
  }
  if (scenario == "daemon-bad-dds" && !env.spgd.empty()) {
    return daemon_bad_dds(env);
  }
  std::fprintf(stderr, "unknown scenario %s\n", scenario.c_str());
  return 2;
}
