#include "spg/dds/security.hpp"

#include <dds/security/dds_security_api_defs.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

namespace spg::dds {
namespace {

std::vector<std::pair<const char*, const std::string*>> fields(const SecurityFiles& f) {
  return {{"identity_ca", &f.identity_ca}, {"identity_certificate", &f.identity_certificate},
          {"private_key", &f.private_key}, {"permissions_ca", &f.permissions_ca},
          {"governance", &f.governance},   {"permissions", &f.permissions}};
}

/// Cyclone's plugins read "file:<path>"; an absolute path so that a chdir cannot change it.
std::string file_uri(const std::string& path) {
  return "file:" + std::filesystem::absolute(path).lexically_normal().string();
}

}  // namespace

bool SecurityFiles::any() const noexcept {
  for (const auto& [name, path] : fields(*this)) {
    if (!path->empty()) {
      return true;
    }
  }
  return false;
}

std::string check_security(const SecurityFiles& files) {
  for (const auto& [name, path] : fields(files)) {
    if (path->empty()) {
      return std::string("DDS security: ") + name + " is not set (all six files are required)";
    }
    errno = 0;
    std::ifstream in(*path, std::ios::binary);
    if (!in) {
      return std::string("DDS security: cannot read ") + name + " '" + *path +
             "': " + std::strerror(errno);
    }
    if (in.peek() == std::ifstream::traits_type::eof()) {
      return std::string("DDS security: ") + name + " '" + *path + "' is empty";
    }
  }
  return {};
}

void set_security_qos(const SecurityFiles& files, dds_qos_t* qos) {
  // Debian's libddsc finds "dds_security_auth" as /usr/lib/<triplet>/libddsc0debian/lib...so.
  dds_qset_prop(qos, DDS_SEC_PROP_AUTH_LIBRARY_PATH, "dds_security_auth");
  dds_qset_prop(qos, DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication");
  dds_qset_prop(qos, DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication");
  dds_qset_prop(qos, DDS_SEC_PROP_ACCESS_LIBRARY_PATH, "dds_security_ac");
  dds_qset_prop(qos, DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control");
  dds_qset_prop(qos, DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control");
  dds_qset_prop(qos, DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, "dds_security_crypto");
  dds_qset_prop(qos, DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto");
  dds_qset_prop(qos, DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto");
  dds_qset_prop(qos, DDS_SEC_PROP_AUTH_IDENTITY_CA, file_uri(files.identity_ca).c_str());
  dds_qset_prop(qos, DDS_SEC_PROP_AUTH_IDENTITY_CERT, file_uri(files.identity_certificate).c_str());
  dds_qset_prop(qos, DDS_SEC_PROP_AUTH_PRIV_KEY, file_uri(files.private_key).c_str());
  dds_qset_prop(qos, DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, file_uri(files.permissions_ca).c_str());
  dds_qset_prop(qos, DDS_SEC_PROP_ACCESS_GOVERNANCE, file_uri(files.governance).c_str());
  dds_qset_prop(qos, DDS_SEC_PROP_ACCESS_PERMISSIONS, file_uri(files.permissions).c_str());
}

}  // namespace spg::dds
