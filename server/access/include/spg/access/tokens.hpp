#pragma once
// Bearer tokens, stored hashed. The token file holds one identity a line:
//
//   # name      role      SHA-256 of the token (hex)
//   cell-plc    operator  sha256:9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08
//
// ('#' comments and blank lines ignored). The tokens themselves are never stored, logged or kept
// in memory after a lookup: a presented token is hashed and compared in constant time.
#include <optional>
#include <string>
#include <vector>

#include "spg/access/roles.hpp"

namespace spg::access {

/// Lower-case hex SHA-256 of the bytes (OpenSSL's libcrypto).
std::string sha256_hex(const std::string& bytes);

/// Longest token accepted (a longer one is refused without hashing it).
inline constexpr std::size_t kMaxTokenBytes = 4096;

class TokenStore {
 public:
  TokenStore() = default;
  /// Parses the text of a token file. Throws spg::InvalidArgument (TOKEN_FILE_INVALID) naming the
  /// line at fault: a bad name, an unknown role, a hash that is not 64 hex digits, a name or hash
  /// listed twice.
  static TokenStore parse(const std::string& text);
  /// Reads and parses a file. Throws spg::InvalidArgument (TOKEN_FILE_INVALID) also when it
  /// cannot be read.
  static TokenStore load(const std::string& path);

  /// The identity whose hash matches the token; nullopt for an unknown or over-long token.
  std::optional<Caller> find(const std::string& token) const;
  std::size_t size() const noexcept { return entries_.size(); }

 private:
  struct Entry {
    std::string name;
    Role role;
    std::string hash;  ///< 32 raw bytes
  };
  std::vector<Entry> entries_;
};

}  // namespace spg::access
