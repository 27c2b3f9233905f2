// spgctl calibrate-camera on this side of the wire: the folder's pairs and usage errors.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app.hpp"
#include "spg/test/temp_dir.hpp"

namespace {

void touch(const spg::test::TempDir& dir, const std::string& name) {
  std::ofstream(dir / name) << "x";
}

int run(std::vector<std::string> args, std::string* err) {
  args.insert(args.begin(), {"spgctl", "--address", "127.0.0.1:1", "--timeout", "5"});
  std::ostringstream out, e;
  const int code = spg::ctl::run(args, out, e);
  *err = e.str();
  return code;
}

}  // namespace

TEST(SpgctlCamera, AFolderGivesSplitPairsAndSideBySideImagesInNameOrder) {
  spg::test::TempDir dir("spgctl-camera");
  for (const char* f :
       {"b_cam2.png", "b_cam1.png", "a.jpg", "c_left.JPG", "c_right.JPG", "notes.txt"})
    touch(dir, f);
  const auto pairs = spg::ctl::image_pairs_in(dir.path().string());
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].cam1, (dir / "a.jpg").string());
  EXPECT_TRUE(pairs[0].cam2.empty());
  EXPECT_EQ(pairs[1].cam1, (dir / "b_cam1.png").string());
  EXPECT_EQ(pairs[1].cam2, (dir / "b_cam2.png").string());
  EXPECT_EQ(pairs[2].cam1, (dir / "c_left.JPG").string());
  EXPECT_EQ(pairs[2].cam2, (dir / "c_right.JPG").string());
}

TEST(SpgctlCamera, AHalfPairOrAnEmptyFolderIsALocalError) {
  spg::test::TempDir dir("spgctl-camera");
  EXPECT_THROW(spg::ctl::image_pairs_in(dir.path().string()), spg::ctl::LocalError);
  touch(dir, "d_cam1.png");
  try {
    spg::ctl::image_pairs_in(dir.path().string());
    ADD_FAILURE() << "a camera 1 image without camera 2 was accepted";
  } catch (const spg::ctl::LocalError& e) {
    EXPECT_NE(std::string(e.what()).find("d_cam1.png"), std::string::npos) << e.what();
  }
  std::string err;
  EXPECT_EQ(run({"calibrate-camera", "--images", dir.path().string(), "--board", "9x6",
                 "--square-mm", "10"},
                &err),
            spg::ctl::kExitLocal);
}

TEST(SpgctlCamera, UsageErrorsNeverReachTheServer) {
  std::string err;
  EXPECT_EQ(run({"calibrate-camera", "--board", "9x6", "--square-mm", "10"}, &err),
            spg::ctl::kExitUsage);
  EXPECT_NE(err.find("--images FOLDER or --capture N"), std::string::npos) << err;
  EXPECT_EQ(
      run({"calibrate-camera", "--capture", "5", "--board", "nine", "--square-mm", "10"}, &err),
      spg::ctl::kExitUsage);
  EXPECT_NE(err.find("COLSxROWS"), std::string::npos) << err;
  EXPECT_EQ(run({"calibrate-camera", "--capture", "5", "--square-mm", "10"}, &err),
            spg::ctl::kExitUsage);
}
