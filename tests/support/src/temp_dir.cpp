#include "spg/test/temp_dir.hpp"

#include <stdlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace spg::test {
namespace fs = std::filesystem;
namespace {

fs::path default_root() {
  const char* base = std::getenv("TMPDIR");
  return base && *base ? fs::path(base) : fs::temp_directory_path();
}

}  // namespace

TempDir::TempDir(const std::string& prefix) : TempDir(default_root(), prefix) {}

TempDir::TempDir(const fs::path& root, const std::string& prefix) {
  std::error_code ec;
  fs::create_directories(root, ec);
  std::string pattern = (root / (prefix + "-XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error("cannot create a temporary directory under " + root.string() + ": " +
                             std::strerror(errno));
  }
  path_ = pattern;
}

TempDir::~TempDir() {
  if (keep_ || std::getenv("SPG_TEST_KEEP")) {
    std::fprintf(stderr, "[kept] %s\n", path_.c_str());
    return;
  }
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace spg::test
