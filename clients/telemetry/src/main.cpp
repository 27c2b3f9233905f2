// spg-telemetry: watch spgd's DDS telemetry (state, stiffness profiles, operation events).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "subscriber.hpp"

namespace {

int run(int argc, char** argv) {
  spg::telemetry_cli::Options o;
  CLI::App app{"Subscribe to spgd's DDS telemetry and print it (human lines or JSON lines)"};
  std::vector<std::string> topics;
  app.add_option("--topic,-t", topics,
                 "Topics: state (spg_gripper_state_v2: the state with the lease), event, profile "
                 "(repeat or comma-separate; default: state)")
      ->delimiter(',')
      ->check(CLI::IsMember({"state", "event", "profile"}));
  app.add_option("--gripper-id,-g", o.gripper_id, "Only samples of this gripper id (the key)");
  app.add_flag("--json", o.json, "JSON lines, field names as in telemetry.idl");
  app.add_flag("--stats", o.stats,
               "At the end, per topic: received count, rate, sequence gaps, latency");
  app.add_flag("--quiet,-q", o.quiet, "Do not print samples (use with --stats)");
  app.add_option("--count,-n", o.count, "Stop after N samples in total (exit 1 if fewer came)");
  app.add_option("--duration,-d", o.duration_s, "Stop after S seconds (default: run until ^C)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--idle-timeout", o.idle_s, "Stop S seconds after the last sample")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--config,-c", o.config_path,
                 "Cyclone DDS XML config file (default: CYCLONEDDS_URI if set, else the shipped "
                 "loopback-only " SPG_DEFAULT_DDS_CONFIG ")");
  app.add_option("--domain", o.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  // DDS Security (docs/security-dds.md): all six or none; deploy/make-dds-security.sh makes a set.
  auto& sec = o.security;
  app.add_option("--identity-ca", sec.identity_ca, "DDS Security: identity CA certificate (PEM)");
  app.add_option("--cert", sec.identity_certificate, "DDS Security: this identity's certificate");
  app.add_option("--key", sec.private_key, "DDS Security: this identity's private key (PEM)");
  app.add_option("--permissions-ca", sec.permissions_ca, "DDS Security: permissions CA (PEM)");
  app.add_option("--governance", sec.governance, "DDS Security: signed governance (.p7s)");
  app.add_option("--permissions", sec.permissions, "DDS Security: signed permissions (.p7s)");
  CLI11_PARSE(app, argc, argv);
  // Never fall back to Cyclone's own default (every interface, multicast).
  if (o.config_path.empty() && std::getenv("CYCLONEDDS_URI") == nullptr)
    o.config_path = SPG_DEFAULT_DDS_CONFIG;
  if (!topics.empty()) {
    o.topics.clear();
    for (const auto& t : topics) {
      if (std::find(o.topics.begin(), o.topics.end(), t) == o.topics.end()) {
        o.topics.push_back(t);
      }
    }
  }
  return spg::telemetry_cli::run_subscriber(o);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spg-telemetry: %s\n", e.what());
    return 2;
  }
}
