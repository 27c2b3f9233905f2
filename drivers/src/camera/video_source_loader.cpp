// Loads libspg_videoio on the first camera source (video_source.hpp).
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "camera/video_source.hpp"

namespace spg::drivers::camera_detail {
namespace {

using AbiFn = int (*)();
using NewFn = VideoSource* (*)();

struct Module {
  NewFn make = nullptr;
  std::string error;
};

/// Where the module may be, in the order tried.
std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("SPG_VIDEOIO_MODULE"); env != nullptr && *env != '\0') {
    paths.emplace_back(env);
    return paths;  // an explicit choice is the only one
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back(
        (exe.parent_path().parent_path() / SPG_VIDEOIO_INSTALL_SUBDIR / SPG_VIDEOIO_MODULE_NAME)
            .string());
  }
  paths.emplace_back(SPG_VIDEOIO_BUILD_PATH);
  return paths;
}

const Module& module() {
  static const Module m = [] {
    Module r;
    std::string tried;
    for (const std::string& path : candidates()) {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) {
        tried += (tried.empty() ? "" : ", ") + path + " (absent)";
        continue;
      }
      void* lib = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept loaded
      if (lib == nullptr) {
        const char* e = ::dlerror();
        tried += (tried.empty() ? "" : ", ") + path + " (" + (e != nullptr ? e : "?") + ")";
        continue;
      }
      const auto abi = reinterpret_cast<AbiFn>(::dlsym(lib, "spg_videoio_abi"));
      const auto make = reinterpret_cast<NewFn>(::dlsym(lib, "spg_videoio_new_source"));
      if (abi == nullptr || make == nullptr || abi() != kVideoSourceAbi) {
        tried += (tried.empty() ? "" : ", ") + path + " (not a spg_videoio module of version " +
                 std::to_string(kVideoSourceAbi) + ")";
        continue;
      }
      r.make = make;
      return r;
    }
    r.error = "cannot load the camera module " SPG_VIDEOIO_MODULE_NAME ": tried " + tried;
    return r;
  }();
  return m;
}

}  // namespace

std::unique_ptr<VideoSource> make_video_source(std::string* error) {
  const Module& m = module();
  if (m.make == nullptr) {
    *error = m.error;
    return nullptr;
  }
  return std::unique_ptr<VideoSource>(m.make());
}

}  // namespace spg::drivers::camera_detail
