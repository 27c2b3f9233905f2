// The camera module (drivers/src/camera/video_source.hpp) that cannot be loaded: opening a camera
// fails with CAMERA_OPEN_FAILED naming what was tried, and nothing crashes. Its own program: the
// module is looked for once per process, before any other camera of this program opens.
#include <gtest/gtest.h>

#include <cstdlib>

#include "camera_fixture.hpp"
#include "spg/drivers/camera.hpp"

using namespace spg;
using namespace spg::drivers;

TEST(CameraModule, AMissingModuleFailsTheOpenWithAClearReason) {
  const std::string missing = "/nonexistent/spg-test/libspg_videoio.so";
  ASSERT_EQ(::setenv("SPG_VIDEOIO_MODULE", missing.c_str(), 1), 0);
  auto camera = make_video_camera_device({{"camera.device", "/dev/null"}});
  for (int attempt = 0; attempt < 2; ++attempt) {  // the second finds the cached failure
    const Status s = camera->open();
    EXPECT_FALSE(s.ok);
    EXPECT_EQ(s.reason, "CAMERA_OPEN_FAILED");
    EXPECT_NE(s.detail.find("cannot load the camera module"), std::string::npos) << s.detail;
    EXPECT_NE(s.detail.find(missing + " (absent)"), std::string::npos) << s.detail;
    EXPECT_FALSE(camera->is_open());
  }
}
