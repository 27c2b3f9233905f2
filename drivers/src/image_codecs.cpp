#include "spg/drivers/image_codecs.hpp"

#include <dlfcn.h>

#include <opencv2/imgcodecs.hpp>  // the declarations only: the library is not linked

namespace spg::drivers {
namespace {

using Imread = cv::Mat (*)(const std::string&, int);
using Imdecode = cv::Mat (*)(cv::InputArray, int);

// The functions as the library exports them (Itanium C++ ABI, libstdc++'s std::string). A
// mismatch is found at load time (dlsym fails), never called.
constexpr const char* kImreadSymbol =
    "_ZN2cv6imreadERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEi";
constexpr const char* kImdecodeSymbol = "_ZN2cv8imdecodeERKNS_11_InputArrayEi";

struct Codecs {
  Imread imread = nullptr;
  Imdecode imdecode = nullptr;
  std::string error;
};

const Codecs& codecs() {
  static const Codecs c = [] {
    Codecs r;
    void* lib = ::dlopen(SPG_IMGCODECS_SONAME, RTLD_NOW | RTLD_LOCAL);  // kept loaded
    if (!lib) {
      const char* e = ::dlerror();
      r.error = std::string("cannot load " SPG_IMGCODECS_SONAME ": ") + (e ? e : "?");
      return r;
    }
    r.imread = reinterpret_cast<Imread>(::dlsym(lib, kImreadSymbol));
    r.imdecode = reinterpret_cast<Imdecode>(::dlsym(lib, kImdecodeSymbol));
    if (!r.imread || !r.imdecode) {
      r.error = "no cv::imread or cv::imdecode in " SPG_IMGCODECS_SONAME;
      r.imread = nullptr;
      r.imdecode = nullptr;
    }
    return r;
  }();
  return c;
}

}  // namespace

std::string image_codecs_error() { return codecs().error; }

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

cv::Mat decode_colour_image(const std::string& bytes, std::string* error) {
  const Codecs& c = codecs();
  if (!c.imdecode) {
    *error = c.error;
    return {};
  }
  const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U,
                       const_cast<char*>(bytes.data()));  // read only
  cv::Mat m = c.imdecode(buffer, cv::IMREAD_COLOR);
  if (m.empty()) *error = "the bytes do not decode as an image";
  return m;
}

}  // namespace spg::drivers
