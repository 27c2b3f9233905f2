#include "image_file.hpp"

#include <dlfcn.h>

#include <mutex>
#include <opencv2/imgcodecs.hpp>  // the declaration only: the library is not linked

namespace spg::drivers::detail {
namespace {

using Imread = cv::Mat (*)(const std::string&, int);

// cv::imread(const std::string&, int) as the library exports it (Itanium C++ ABI, libstdc++'s
// std::string). A mismatch is found at load time (dlsym fails), never called.
constexpr const char* kImreadSymbol =
    "_ZN2cv6imreadERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEi";

struct Codecs {
  Imread imread = nullptr;
  std::string error;
};

const Codecs& codecs() {
  static const Codecs c = [] {
    Codecs r;
    void* lib = ::dlopen(SPG_IMGCODECS_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
      const char* e = ::dlerror();
      r.error = std::string("cannot load " SPG_IMGCODECS_SONAME ": ") + (e ? e : "?");
      return r;
    }
    r.imread = reinterpret_cast<Imread>(::dlsym(lib, kImreadSymbol));  // kept loaded
    if (!r.imread) r.error = "no cv::imread in " SPG_IMGCODECS_SONAME;
    return r;
  }();
  return c;
}

}  // namespace

cv::Mat read_colour_image(const std::string& path, std::string* error) {
  const Codecs& c = codecs();
  if (!c.imread) {
    *error = c.error;
    return {};
  }
  cv::Mat m = c.imread(path, cv::IMREAD_COLOR);
  if (m.empty()) *error = "cannot read " + path;
  return m;
}

}  // namespace spg::drivers::detail
