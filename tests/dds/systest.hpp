#pragma once
// The multi-process telemetry scenarios (issue 6). Each returns 0 if every check passed.
#include <string>

#include "proc.hpp"

namespace spg::ddstest {

struct Env {
  std::string testpub;   ///< spg-telemetry-testpub
  std::string client;    ///< spg-telemetry
  std::string loopback;  ///< deploy/cyclonedds-loopback.xml
  std::string dir;       ///< this run's scratch directory
  std::string config;    ///< this run's config (loopback + own tag)
  std::string spgd;      ///< daemon scenarios only
  std::string spgctl;
};

int fanout(const Env& env);          ///< 4 subscribers, 100 Hz for 5 s, events and profile
int late_joiner(const Env& env);     ///< a subscriber after the sweeps gets the latest profile
int two_grippers(const Env& env);    ///< two publishers told apart by key
int bad_config(const Env& env);      ///< bad configs are reported, never a crash
int daemon_sweep(const Env& env);    ///< spgd's sweep on DDS (needs spgd, spgctl)
int daemon_bad_dds(const Env& env);  ///< spgd with a bad DDS config still serves gRPC
int two_daemons(const Env& env);     ///< two spgd with different ids told apart by key

/// Sample lines of one topic ("state", "event", "profile", "stats") in a subscriber's output.
std::vector<std::string> lines_of(const std::string& path, const std::string& topic);

}  // namespace spg::ddstest
