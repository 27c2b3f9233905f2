// The token store: SHA-256 against a published test vector, the file format and its refusals,
// lookups of valid, wrong, empty and over-long tokens.
#include <gtest/gtest.h>

#include "spg/access/tokens.hpp"
#include "spg/core/error.hpp"

namespace spg::access {
namespace {

TEST(Tokens, Sha256OfKnownVectors) {
  // FIPS 180-2 appendix B.1 and the empty message.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Tokens, LooksUpByHash) {
  const std::string text = "# comment\n\nplc operator sha256:" + sha256_hex("s3cret-plc") +
                           "  # the cell PLC\n"
                           "dash observer SHA256:" +
                           sha256_hex("dash-token") + "\n";
  // The prefix is case-sensitive: "SHA256:" is refused.
  EXPECT_THROW(TokenStore::parse(text), InvalidArgument);
  const std::string ok = "# comment\n\nplc operator sha256:" + sha256_hex("s3cret-plc") +
                         "  # the cell PLC\ndash observer sha256:" + sha256_hex("dash-token") +
                         "\n";
  const TokenStore store = TokenStore::parse(ok);
  EXPECT_EQ(store.size(), 2u);
  const auto plc = store.find("s3cret-plc");
  ASSERT_TRUE(plc);
  EXPECT_EQ(plc->name, "plc");
  EXPECT_EQ(plc->role, Role::kOperator);
  EXPECT_EQ(plc->via, "token");
  EXPECT_EQ(store.find("dash-token")->role, Role::kObserver);
  EXPECT_FALSE(store.find("s3cret-plc "));
  EXPECT_FALSE(store.find(""));
  EXPECT_FALSE(store.find(std::string(kMaxTokenBytes + 1, 'a')));
  EXPECT_FALSE(store.find(sha256_hex("s3cret-plc")));  // the hash is not the token
}

TEST(Tokens, RefusesBadLinesNamingThem) {
  const std::string h = "sha256:" + sha256_hex("t");
  const std::vector<std::pair<std::string, std::string>> bad{
      {"a operator\n", "line 1"},
      {"a operator " + h + " extra\n", "line 1"},
      {"\na root " + h + "\n", "line 2"},
      {"a none " + h + "\n", "role"},
      {"a operator sha256:abc\n", "64 hex"},
      {"a operator sha256:" + std::string(64, 'g') + "\n", "64 hex"},
      {"b/c operator " + h + "\n", "name"},
      {"a operator " + h + "\na observer sha256:" + sha256_hex("u") + "\n", "twice"},
      {"a operator " + h + "\nb observer " + h + "\n", "twice"},
  };
  for (const auto& [text, needle] : bad) {
    try {
      TokenStore::parse(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.reason(), "TOKEN_FILE_INVALID");
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(TokenStore::load("/nonexistent/tokens.txt"), InvalidArgument);
}

}  // namespace
}  // namespace spg::access
