// The camera module found where an installed spgd finds it (drivers/src/camera/video_source.hpp):
// beside the running program, at <bin>/../<libdir>/spg/modules/. The test copies the module built
// in this tree there (beside this test program), opens a camera on a real video file, and reads
// from the process's own memory map which file was loaded. Its own program: the module is looked
// for once per process.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "camera_fixture.hpp"
#include "spg/drivers/camera.hpp"

using namespace spg;
using namespace spg::drivers;
namespace fs = std::filesystem;

namespace {

bool mapped(const std::string& path) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.size() >= path.size() &&
        line.compare(line.size() - path.size(), path.size(), path) == 0)
      return true;
  }
  return false;
}

}  // namespace

TEST(CameraModule, AnInstalledLayoutLoadsTheModuleBesideTheProgram) {
  ASSERT_EQ(::unsetenv("SPG_VIDEOIO_MODULE"), 0);
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  const fs::path dir = exe.parent_path().parent_path() / SPG_VIDEOIO_INSTALL_SUBDIR;
  const fs::path copy = dir / fs::path(SPG_VIDEOIO_BUILD_PATH).filename();
  ASSERT_FALSE(fs::exists(copy)) << copy << " is left from another run";
  fs::create_directories(dir);
  fs::copy_file(SPG_VIDEOIO_BUILD_PATH, copy);
  spg::test::TempDir tmp("spg-camera-module");
  const std::string video = (tmp / "run.avi").string();
  const cv::Mat frame(720, 2560, CV_8UC3, cv::Scalar::all(100));
  spg::test::write_mjpg(video, {frame, frame});
  auto camera = make_video_camera_device({{"camera.device", video}});
  const Status s = camera->open();
  const bool copy_loaded = mapped(fs::canonical(copy).string());
  const bool build_loaded = mapped(fs::canonical(SPG_VIDEOIO_BUILD_PATH).string());
  std::error_code ec;
  fs::remove(copy, ec);
  for (fs::path d = dir; d != exe.parent_path().parent_path() && fs::is_empty(d, ec);
       d = d.parent_path())
    fs::remove(d, ec);
  EXPECT_TRUE(s.ok) << s.reason << " " << s.detail;
  EXPECT_TRUE(camera->is_open());
  EXPECT_TRUE(copy_loaded) << "the module beside the program was not loaded";
  EXPECT_FALSE(build_loaded) << "the build tree's module was loaded instead";
}
