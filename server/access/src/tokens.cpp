#include "spg/access/tokens.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "spg/core/error.hpp"

namespace spg::access {
namespace {

constexpr std::size_t kDigestBytes = 32;

std::string sha256_raw(const std::string& bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr) != 1 ||
      len != kDigestBytes)
    throw Error("SHA256_FAILED", "SHA-256 failed (libcrypto)");
  return std::string(reinterpret_cast<const char*>(md), len);
}

[[noreturn]] void bad(int line, const std::string& what) {
  throw InvalidArgument("TOKEN_FILE_INVALID",
                        "token file line " + std::to_string(line) + ": " + what);
}

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 128) return false;
  for (unsigned char c : name)
    if (!std::isalnum(c) && c != '.' && c != '_' && c != '-' && c != '@') return false;
  return true;
}

/// 64 hex digits (after "sha256:") as 32 raw bytes; empty when malformed.
std::string unhex(const std::string& field) {
  static const std::string kPrefix = "sha256:";
  if (field.compare(0, kPrefix.size(), kPrefix) != 0) return {};
  const std::string hex = field.substr(kPrefix.size());
  if (hex.size() != 2 * kDigestBytes) return {};
  std::string raw;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    int byte = 0;
    for (std::size_t k = 0; k < 2; ++k) {
      const int c = std::tolower(static_cast<unsigned char>(hex[i + k]));
      const int v = std::isdigit(c) ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
      if (v < 0) return {};
      byte = byte * 16 + v;
    }
    raw.push_back(static_cast<char>(byte));
  }
  return raw;
}

}  // namespace

std::string sha256_hex(const std::string& bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned char c : sha256_raw(bytes)) {
    out.push_back(kHex[c >> 4U]);
    out.push_back(kHex[c & 0xFU]);
  }
  return out;
}

TokenStore TokenStore::parse(const std::string& text) {
  TokenStore store;
  std::set<std::string> names;
  std::set<std::string> hashes;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash_mark = line.find('#');
    if (hash_mark != std::string::npos) line.erase(hash_mark);
    std::istringstream fields(line);
    std::string name, role, hash, extra;
    if (!(fields >> name)) continue;  // blank or comment
    if (!(fields >> role >> hash) || (fields >> extra))
      bad(n, "expected three fields: NAME ROLE sha256:HEX");
    if (!valid_name(name)) bad(n, "the name must be 1-128 of [A-Za-z0-9._@-]");
    const auto r = parse_role(role);
    if (!r || *r == Role::kNone) bad(n, "the role must be observer, operator or admin");
    Entry e{name, *r, unhex(hash)};
    if (e.hash.empty()) bad(n, "the hash must be sha256: and 64 hex digits");
    if (!names.insert(name).second) bad(n, "the name '" + name + "' is listed twice");
    if (!hashes.insert(e.hash).second) bad(n, "this hash is listed twice");
    store.entries_.push_back(std::move(e));
  }
  return store;
}

TokenStore TokenStore::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidArgument("TOKEN_FILE_INVALID", "cannot read the token file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str());
}

std::optional<Caller> TokenStore::find(const std::string& token) const {
  if (token.empty() || token.size() > kMaxTokenBytes) return std::nullopt;
  const std::string digest = sha256_raw(token);
  const Entry* match = nullptr;
  for (const auto& e : entries_)  // every entry compared: the time does not tell which matched
    if (CRYPTO_memcmp(e.hash.data(), digest.data(), kDigestBytes) == 0) match = &e;
  if (match == nullptr) return std::nullopt;
  return Caller{match->name, match->role, "token"};
}

}  // namespace spg::access
