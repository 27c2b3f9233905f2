#pragma once
// spgd's gRPC security assembled from the configuration: the server credentials (TLS, mutual
// TLS or plaintext) and the access settings (token store, certificate identities, anonymous
// role). Both read their files at start-up; a file that cannot be used is a ConfigError.
#include <grpcpp/security/server_credentials.h>

#include <memory>

#include "spg/api/access.hpp"
#include "spg/server/config.hpp"

namespace spg::server {

std::shared_ptr<grpc::ServerCredentials> server_credentials(const DaemonConfig& cfg);
api::AccessSettings access_settings(const DaemonConfig& cfg);
/// One line on how the port is protected; a loud warning for plaintext off loopback.
void log_security(const DaemonConfig& cfg, const api::AccessSettings& access);

}  // namespace spg::server
