#pragma once
// The security tests' shared parts: a test PKI made once per process by deploy/make-test-certs.sh
// (the openssl CLI), an in-process Daemon on 127.0.0.1:0 with a given security configuration, and
// raw calls by method name with chosen metadata over a chosen channel.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "raw_call.hpp"
#include "spg/server/config.hpp"
#include "spg/server/daemon.hpp"
#include "spg/v1/error.pb.h"

namespace spg::security_test {

/// The identities of the test PKI (CN, token name and role alike).
inline const std::vector<std::pair<std::string, std::string>> kIdentities{
    {"observer-1", "observer"},
    {"operator-1", "operator"},
    {"operator-2", "operator"},
    {"admin-1", "admin"}};

class Pki {
 public:
  /// Made on first use, removed at exit. Fails the test (and returns an empty dir) when the
  /// script fails.
  static const Pki& get();
  std::string path(const std::string& file) const { return (dir_ / file).string(); }
  std::string token(const std::string& name) const;
  std::string pem(const std::string& file) const;
  ~Pki();

 private:
  std::filesystem::path dir_;
};

using Reply = test::RawReply;

using test::Metadata;
using test::raw_call;

/// A unary call of /spg.v1.Gripper/<method> with raw request bytes; a 20 s deadline.

/// Serializes and calls; parses the response into `response` when OK.
template <class Req, class Resp>
Reply call(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
           const Metadata& metadata, const Req& request, Resp* response) {
  Reply r = raw_call(channel, method, metadata, request.SerializeAsString());
  if (r.status.ok() && response != nullptr) response->ParseFromString(r.response);
  return r;
}

/// Metadata with the bearer token of `name` (and a lease id when given).
Metadata as(const std::string& name, const std::string& lease_id = {});

/// TLS channel to addr trusting `ca` (a file of the PKI), with the client cert/key `client`
/// ("" for none).
std::shared_ptr<grpc::Channel> tls_channel(const std::string& addr, const std::string& ca,
                                           const std::string& client);
std::shared_ptr<grpc::Channel> plain_channel(const std::string& addr);

/// A daemon config: mock driver, storage in dir, 127.0.0.1:0, telemetry off.
server::DaemonConfig base_config(const std::filesystem::path& dir);

/// A fresh temporary folder per test, removed afterwards.
class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace spg::security_test
