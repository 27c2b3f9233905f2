#pragma once
// DDS Security (OMG DDS Security 1.1, Cyclone DDS's builtin plugins) for a participant: the six
// files of a keystore, set as the participant's Property QoS ("dds.sec.*"), not through Cyclone's
// XML <Security> section, so that the loopback XML config stays as shipped and a participant that
// asks for security cannot lose it to another CYCLONEDDS_URI (docs/security-dds.md).
#include <dds/dds.h>

#include <string>

namespace spg::dds {

/// Paths of a DDS Security keystore (PEM certificates and keys, S/MIME-signed XML documents).
struct SecurityFiles {
  std::string identity_ca;           ///< CA that signed every participant's identity
  std::string identity_certificate;  ///< this participant's certificate
  std::string private_key;           ///< its key (unencrypted PEM)
  std::string permissions_ca;        ///< CA that signed governance and permissions
  std::string governance;            ///< signed governance document (.p7s)
  std::string permissions;           ///< this participant's signed permissions (.p7s)

  /// True if any path is set: then every path must be set (check_security).
  bool any() const noexcept;
};

/// "" if every file is set and readable; else the first problem, naming the field and path.
std::string check_security(const SecurityFiles& files);

/// Sets the builtin plugins (authentication, access control, cryptography from Cyclone's
/// libdds_security_*.so) and the keystore files on a participant QoS. Call check_security first.
void set_security_qos(const SecurityFiles& files, dds_qos_t* qos);

}  // namespace spg::dds
