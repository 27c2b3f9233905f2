#pragma once
// The subscriber of spg-telemetry: readers on the chosen topics whose listeners take the samples
// on Cyclone's receive thread; the main thread prints, waits (a waitset) and ends a bounded run.
#include <cstdint>
#include <string>
#include <vector>

#include "spg/dds/security.hpp"

namespace spg::telemetry_cli {

struct Options {
  std::vector<std::string> topics{"state"};  ///< any of state, event, profile
  std::string gripper_id;                    ///< empty: every gripper
  bool json = false;
  bool stats = false;
  bool quiet = false;       ///< no sample lines (with --stats: the summary only)
  uint64_t count = 0;       ///< stop after this many samples in total; 0: no limit
  double duration_s = 0.0;  ///< stop after this long; 0: until SIGINT/SIGTERM
  double idle_s = 0.0;      ///< stop after this long without a sample (once one came); 0: never
  std::string config_path;  ///< Cyclone DDS XML; empty: Cyclone's default (CYCLONEDDS_URI)
  uint32_t domain_id = 0;
  spg::dds::SecurityFiles security;  ///< DDS Security keystore; all empty: an unsecured participant
};

/// Runs until a stop condition; returns the exit code: 0 done, 1 fewer than --count samples,
/// 2 DDS failure (message on stderr).
int run_subscriber(const Options& options);

}  // namespace spg::telemetry_cli
