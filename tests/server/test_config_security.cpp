// telemetry.security (issue 12, docs/security-dds.md): all six keystore files or none.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "spg/server/config.hpp"

namespace spg::server {
namespace {

namespace fs = std::filesystem;

const char* kKeys[] = {"identity_ca",    "identity_certificate", "private_key",
                       "permissions_ca", "governance",           "permissions"};

/// A telemetry.security block naming files under `dir`, all but `omit`.
std::string security_yaml(const std::string& dir, const std::string& omit = "") {
  std::string y = "telemetry:\n  enabled: true\n  config: dds.xml\n  security:\n";
  for (const char* k : kKeys)
    if (omit != k) y += std::string("    ") + k + ": " + dir + "/" + k + ".pem\n";
  return y;
}

std::string error_key(const std::string& yaml, const std::string& base) {
  try {
    parse_config(yaml, base);
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "(no error)";
}

class ConfigSecurity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spg-config-security-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "keys");
    for (const char* k : kKeys) std::ofstream(dir_ / "keys" / (std::string(k) + ".pem")) << "x\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ConfigSecurity, SixReadableFilesResolvedAgainstTheConfigFolder) {
  const DaemonConfig c = parse_config(security_yaml("keys"), dir_.string());
  EXPECT_TRUE(c.telemetry.security.enabled());
  EXPECT_EQ(c.telemetry.security.identity_ca, (dir_ / "keys" / "identity_ca.pem").string());
  EXPECT_EQ(c.telemetry.security.permissions, (dir_ / "keys" / "permissions.pem").string());
}

TEST_F(ConfigSecurity, NoSectionIsUnsecured) {
  const DaemonConfig c = parse_config("telemetry: {enabled: true, config: d.xml}", dir_.string());
  EXPECT_FALSE(c.telemetry.security.enabled());
}

TEST_F(ConfigSecurity, EachMissingFileIsNamed) {
  for (const char* k : kKeys)
    EXPECT_EQ(error_key(security_yaml("keys", k), dir_.string()),
              std::string("telemetry.security.") + k);
}

TEST_F(ConfigSecurity, UnreadableAndUnknownAreErrors) {
  EXPECT_EQ(error_key(security_yaml("nowhere"), dir_.string()), "telemetry.security.identity_ca");
  EXPECT_EQ(error_key(security_yaml("keys") + "    password: x\n", dir_.string()),
            "telemetry.security.password");
  EXPECT_EQ(error_key("telemetry: {security: [a]}", dir_.string()), "telemetry.security");
}

}  // namespace
}  // namespace spg::server
