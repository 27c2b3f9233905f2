#include "fixture.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace spg::security_test {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::filesystem::path unique_dir(const std::string& stem) {
  static int n = 0;
  return std::filesystem::temp_directory_path() /
         (stem + std::to_string(::getpid()) + "_" + std::to_string(++n));
}

}  // namespace

const Pki& Pki::get() {
  static const Pki pki = [] {
    Pki p;
    p.dir_ = unique_dir("spg_pki_");
    std::string cmd =
        "bash '" SPG_SOURCE_DIR "/deploy/make-test-certs.sh' '" + p.dir_.string() + "'";
    for (const auto& [name, role] : kIdentities) cmd += " " + name + ":" + role;
    cmd += " > '" + p.dir_.string() + ".log' 2>&1";
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << cmd << "\n" << read(p.dir_.string() + ".log");
    std::filesystem::remove(p.dir_.string() + ".log");
    return p;
  }();
  return pki;
}

Pki::~Pki() {
  std::error_code ec;
  if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
}

std::string Pki::token(const std::string& name) const { return read(dir_ / (name + ".token")); }
std::string Pki::pem(const std::string& file) const { return read(dir_ / file); }

Metadata as(const std::string& name, const std::string& lease_id) {
  Metadata md{{"authorization", "Bearer " + Pki::get().token(name)}};
  if (!lease_id.empty()) md.emplace("spg-lease", lease_id);
  return md;
}

std::shared_ptr<grpc::Channel> tls_channel(const std::string& addr, const std::string& ca,
                                           const std::string& client) {
  const Pki& pki = Pki::get();
  grpc::SslCredentialsOptions o;
  o.pem_root_certs = pki.pem(ca);
  if (!client.empty()) {
    o.pem_cert_chain = pki.pem(client + ".crt");
    o.pem_private_key = pki.pem(client + ".key");
  }
  return grpc::CreateChannel(addr, grpc::SslCredentials(o));
}

std::shared_ptr<grpc::Channel> plain_channel(const std::string& addr) {
  return grpc::CreateChannel(addr, grpc::InsecureChannelCredentials());
}

server::DaemonConfig base_config(const std::filesystem::path& dir) {
  server::DaemonConfig c;
  c.listen = "127.0.0.1:0";
  c.gripper_id = "secure-gripper";
  c.storage_path = (dir / "spgd.db").string();
  c.driver_kind = "mock";
  c.driver_params = {{"object", "medium"}, {"time_scale", "10"}, {"seed", "7"}};
  c.telemetry.enabled = false;
  return c;
}

TempFolder::TempFolder() : dir_(unique_dir("spg_security_")) {
  std::filesystem::create_directories(dir_);
}
TempFolder::~TempFolder() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

}  // namespace spg::security_test
