// Posed frames of ScanNet, ARKitScenes and ScanNet++ exports, and the scene
// manifest that attaches them to VSI-Bench scenes. The scans are licence-
// gated, so the fixtures are hand-made from each format's documentation, with
// one camera in every format: at (1, 2, 1.5) looking level along world +x.
// Getting a convention wrong (camera-to-world read as world-to-camera, the
// quaternion's order, OpenGL for OpenCV axes, a skipped axis alignment) moves
// that camera or turns it, and the checks below fail.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "scene/posed_frames.h"
#include "scene/scene.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using graft::scene::Frame;
using graft::scene::SceneStore;
using graft::scene::Vec3;

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// The camera looks along +x with the image's "up" along world +z and its
// "left" along world +y; a point straight ahead lands on the principal point.
void expect_level_camera_along_x(const Frame& frame, const Vec3& center) {
  const auto& camera = frame.camera;
  EXPECT_TRUE(camera.center.isApprox(center, 1e-9)) << camera.center.transpose();
  EXPECT_TRUE(camera.optical_axis().isApprox(Vec3(1, 0, 0), 1e-9)) << camera.optical_axis().transpose();
  const auto ahead = camera.project(center + Vec3(2, 0, 0));
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NEAR(ahead->x(), camera.cx, 1e-6);
  EXPECT_NEAR(ahead->y(), camera.cy, 1e-6);
  const auto up = camera.project(center + Vec3(2, 0, 0.2));
  ASSERT_TRUE(up.has_value());
  EXPECT_LT(up->y(), camera.cy);  // rows count down from the top
  const auto left = camera.project(center + Vec3(2, 0.2, 0));
  ASSERT_TRUE(left.has_value());
  EXPECT_LT(left->x(), camera.cx);
}

// ScanNet: pose files are camera-to-world in the scan's world; the scan's
// axisAlignment (here a quarter turn about z, then (1, 2, 0)) takes them to
// the aligned world. The pose below is the camera at (0, 0, 1.5) looking
// along the scan's -y: aligned, at (1, 2, 1.5) looking along +x.
void write_scannet(const fs::path& folder) {
  write(folder / (folder.filename().string() + ".txt"),
        "colorHeight = 968\ncolorWidth = 1296\n"
        "axisAlignment = 0 -1 0 1 1 0 0 2 0 0 1 0 0 0 0 1\nsceneType = Living room\n");
  write(folder / "intrinsic" / "intrinsic_color.txt",
        "1170.19 0 647.75 0\n0 1170.19 483.75 0\n0 0 1 0\n0 0 0 1\n");
  // Columns: cam x (right) = scan -x, cam y (down) = scan -z, cam z (ahead) = scan -y.
  const std::string pose = "-1 0 0 0\n0 0 -1 0\n0 -1 0 1.5\n0 0 0 1\n";
  write(folder / "pose" / "0.txt", pose);
  write(folder / "pose" / "5.txt", pose);
  write(folder / "pose" / "10.txt", "-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n");
  write(folder / "color" / "0.jpg", "not decoded here");
}

TEST(PosedFrames, ScanNetCameraToWorldWithAxisAlignment) {
  graft::testing::TempDir dir;
  const fs::path folder = dir / "scene0011_00";
  write_scannet(folder);
  ASSERT_EQ(graft::scene::detect_frames_layout(folder), graft::scene::FramesLayout::ScanNet);
  const auto frames = graft::scene::read_posed_frames(folder, 1000);
  ASSERT_EQ(frames.size(), 2u);  // frame 10 lost tracking (-inf)
  EXPECT_EQ(frames[0].index, 0);
  EXPECT_EQ(frames[1].index, 5);  // numeric order, not "10" < "5"
  EXPECT_EQ(frames[0].image_path, "color/0.jpg");
  EXPECT_EQ(frames[1].image_path, "");  // no color/5.jpg: still a posed frame
  EXPECT_EQ(frames[0].camera.width, 1296);
  EXPECT_DOUBLE_EQ(frames[0].camera.cx, 647.75);
  expect_level_camera_along_x(frames[0], Vec3(1, 2, 1.5));
}

// ARKitScenes: the documented columns are time, angle-axis, translation, and
// the dataset's loader reads them as world-to-camera. This angle-axis is the
// rotation whose rows are the camera axes in the world.
void write_arkitscenes(const fs::path& folder) {
  write(folder / "lowres_wide.traj",
        "100.000 1.2091995761561456 -1.2091995761561456 1.2091995761561456 2 1.5 -1\n"
        "100.100 1.2091995761561456 -1.2091995761561456 1.2091995761561456 2 1.5 -1\n");
  write(folder / "lowres_wide_intrinsics" / "41069025_100.000.pincam", "256 192 211.5 211.5 127.5 95.5\n");
  write(folder / "lowres_wide" / "41069025_100.000.png", "not decoded here");
}

TEST(PosedFrames, ArkitScenesWorldToCameraAngleAxis) {
  graft::testing::TempDir dir;
  write_arkitscenes(dir.path());
  const auto frames = graft::scene::read_posed_frames(dir.path(), 1000);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_DOUBLE_EQ(frames[0].timestamp, 100.0);
  EXPECT_EQ(frames[0].image_path, "lowres_wide/41069025_100.000.png");
  EXPECT_EQ(frames[1].image_path, "");  // no .pincam at 100.100: nearest intrinsics, no image
  EXPECT_EQ(frames[1].camera.width, 256);
  for (const auto& frame : frames) expect_level_camera_along_x(frame, Vec3(1, 2, 1.5));
}

// ScanNet++ (COLMAP text): world-to-camera, quaternion QW QX QY QZ. Images in
// any order; an empty POINTS2D line still counts as the image's second line.
void write_scannetpp(const fs::path& folder) {
  write(folder / "colmap" / "cameras.txt",
        "# Camera list with one line of data per camera:\n1 OPENCV 1920 1440 1500 1501 960 720 0.1 0.01 0 0\n");
  write(folder / "colmap" / "images.txt",
        "# Image list with two lines of data per image:\n"
        "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
        "2 0.5 0.5 -0.5 0.5 2 1.5 -1 1 frame_000010.jpg\n"
        "\n"
        "1 0.5 0.5 -0.5 0.5 2 1.5 -1 1 frame_000000.jpg\n"
        "12.5 20.5 -1 30.0 40.0 7\n");
  write(folder / "rgb" / "frame_000000.jpg", "not decoded here");
}

TEST(PosedFrames, ScanNetPlusPlusColmapQuaternionScalarFirst) {
  graft::testing::TempDir dir;
  write_scannetpp(dir.path());
  const auto frames = graft::scene::read_posed_frames(dir.path(), 1000);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].image_path, "rgb/frame_000000.jpg");  // sorted by name
  EXPECT_EQ(frames[1].image_path, "");
  EXPECT_DOUBLE_EQ(frames[0].camera.fy, 1501);
  for (const auto& frame : frames) expect_level_camera_along_x(frame, Vec3(1, 2, 1.5));
}

TEST(PosedFrames, BadFilesNameTheirLine) {
  graft::testing::TempDir dir;
  write_arkitscenes(dir.path());
  write(dir / "lowres_wide.traj", "100.000 1 2 3 4 5 6\n100.1 1 2 x 4 5 6\n");
  try {
    graft::scene::read_posed_frames(dir.path(), 1000);
    FAIL() << "a bad trajectory was read";
  } catch (const graft::scene::SceneFormatError& e) {
    EXPECT_EQ(e.failure().line, 2u);
    EXPECT_NE(e.failure().file.find("lowres_wide.traj"), std::string::npos);
  }
  EXPECT_THROW(graft::scene::read_posed_frames(dir / "nothing_here", 1000), graft::scene::SceneFormatError);
}

// A VSI-Bench-shaped meta file with one ScanNet scene and a manifest that
// gives it the frames above.
void write_meta(const fs::path& file) {
  write(file, R"({"scene0011_00": {"dataset": "scannet", "room_size": 20.0, "room_center": [2, 2, 1],
    "object_bbox": {"sofa": [{"centroid": [4, 2, 0.5], "axesLengths": [2, 1, 1],
                              "normalizedAxes": [1, 0, 0, 0, 1, 0, 0, 0, 1]}]},
    "object_counts": {"sofa": 1}},
   "scene0012_00": {"dataset": "scannet", "room_size": 10.0,
    "object_bbox": {"chair": [{"centroid": [1, 1, 0.5], "axesLengths": [0.5, 0.5, 1],
                               "normalizedAxes": [1, 0, 0, 0, 1, 0, 0, 0, 1]}]}}})");
}

TEST(SceneManifest, AttachesFramesAndSandboxesImagesInTheFramesFolder) {
  graft::testing::TempDir dir;
  write_meta(dir / "meta" / "scannet_meta_info_val.json");
  write_scannet(dir / "scannet" / "scene0011_00");
  write(dir / "scenes.json", R"({"format": "graft.manifest/1", "scenes": ["meta/scannet_meta_info_val.json"],
                                  "frames": {"scene0011_00": "scannet/scene0011_00"}})");
  const auto store = SceneStore::load({dir / "scenes.json"}, {});
  EXPECT_TRUE(store->failures().empty());
  const auto with_frames = store->get("scene0011_00");
  EXPECT_EQ(with_frames->source_format(), "vsibench.meta");
  ASSERT_EQ(with_frames->frames().size(), 2u);
  expect_level_camera_along_x(with_frames->frames()[0], Vec3(1, 2, 1.5));
  EXPECT_TRUE(with_frames->resolve_inside("color/0.jpg").has_value());
  EXPECT_FALSE(with_frames->resolve_inside("../../meta/scannet_meta_info_val.json").has_value());
  EXPECT_TRUE(store->get("scene0012_00")->frames().empty());  // listed, no frames: loads as before
}

TEST(SceneManifest, BadEntriesAreListedAndTheRestLoads) {
  graft::testing::TempDir dir;
  write_meta(dir / "meta.json");
  write(dir / "empty_frames" / "placeholder.txt", "");
  write(dir / "nested.json", R"({"format": "graft.manifest/1", "scenes": ["meta.json"]})");
  write(dir / "scenes.json", R"({"format": "graft.manifest/1", "scenes": ["meta.json", "nested.json", "absent.json"],
                                  "frames": {"scene9999_00": "x", "scene0011_00": "empty_frames"}})");
  const auto store = SceneStore::load({dir / "scenes.json"}, {});
  EXPECT_EQ(store->scenes().size(), 1u);  // scene0012_00; scene0011_00's frames folder failed
  EXPECT_TRUE(store->find("scene0012_00"));
  ASSERT_EQ(store->failures().size(), 4u);
  std::string all;
  for (const auto& f : store->failures()) all += f.message() + "\n";
  EXPECT_NE(all.find("cannot list another manifest"), std::string::npos) << all;
  EXPECT_NE(all.find("absent.json"), std::string::npos) << all;
  EXPECT_NE(all.find("at /frames/scene9999_00: no scene 'scene9999_00'"), std::string::npos) << all;
  EXPECT_NE(all.find("frames of scene 'scene0011_00': not a frames folder"), std::string::npos) << all;

  write(dir / "typo.json", R"({"format": "graft.manifest/1", "scene": []})");
  const auto typo = SceneStore::load({dir / "typo.json"}, {});
  ASSERT_EQ(typo->failures().size(), 1u);
  EXPECT_EQ(typo->failures()[0].json_path, "/scene");
}

// A manifest reaches nothing outside its folder (or the scenes_root it lies
// in): absolute paths, '..' and symbolic links out are failures naming the
// entry's pointer, and the file behind them is never read.
TEST(SceneManifest, PathsStayInsideTheManifestsFolder) {
  graft::testing::TempDir dir;
  write_meta(dir / "outside" / "meta.json");
  write_scannet(dir / "outside" / "scene0011_00");
  write_meta(dir / "root" / "meta.json");
  // Relative links: an absolute one never resolves beneath a folder (RESOLVE_BENEATH refuses it).
  fs::create_directories(dir / "root" / "links");  // the link keeps the scan's name (ScanNet reads <scan>.txt)
  fs::create_directory_symlink("../../outside/scene0011_00", dir / "root" / "links" / "scene0011_00");
  fs::create_directory_symlink("../outside", dir / "root" / "linked_meta");
  fs::create_directory_symlink(dir / "root", dir / "root" / "absolute_link");
  write(dir / "root" / "scenes.json",
        R"({"format": "graft.manifest/1",
            "scenes": ["/etc/passwd", "../outside/meta.json", "linked_meta/meta.json", "meta.json",
                       "absolute_link/meta.json"],
            "frames": {"scene0011_00": "links/scene0011_00", "scene0012_00": "/proc/self"}})");
  const auto store = SceneStore::load({dir / "root" / "scenes.json"}, {});
  std::map<std::string, std::string> failed;  // pointer -> problem
  for (const auto& f : store->failures()) failed[f.json_path] += f.problem;
  EXPECT_NE(failed["/scenes/0"].find("is absolute"), std::string::npos) << failed["/scenes/0"];
  EXPECT_NE(failed["/scenes/1"].find("leaves the folder"), std::string::npos) << failed["/scenes/1"];
  EXPECT_NE(failed["/scenes/2"].find("through a symbolic link"), std::string::npos) << failed["/scenes/2"];
  EXPECT_NE(failed["/frames/scene0011_00"].find("through a symbolic link"), std::string::npos);
  EXPECT_NE(failed["/frames/scene0012_00"].find("is absolute"), std::string::npos);
  EXPECT_FALSE(failed.count("/scenes/3")) << "its own meta.json loads";
  EXPECT_NE(failed["/scenes/4"].find("through a symbolic link"), std::string::npos) << failed["/scenes/4"];
  // The scenes whose frames were refused do not load.
  EXPECT_FALSE(store->find("scene0011_00"));
  EXPECT_FALSE(store->find("scene0012_00"));

  // An operator's scenes_root above both folders lets the links resolve, inside it.
  graft::scene::StoreOptions wide;
  wide.scenes_root = dir.path();
  write(dir / "root" / "wide.json", R"({"format": "graft.manifest/1", "scenes": ["linked_meta/meta.json"],
                                         "frames": {"scene0011_00": "links/scene0011_00"}})");
  const auto widened = SceneStore::load({dir / "root" / "wide.json"}, wide);
  EXPECT_TRUE(widened->failures().empty()) << widened->failures().front().message();
  ASSERT_TRUE(widened->find("scene0011_00"));
  EXPECT_EQ(widened->get("scene0011_00")->frames().size(), 2u);
  // Still nothing outside scenes_root itself.
  write(dir / "root" / "wider.json", R"({"format": "graft.manifest/1", "scenes": ["../../meta.json"]})");
  const auto wider = SceneStore::load({dir / "root" / "wider.json"}, wide);
  ASSERT_EQ(wider->failures().size(), 1u);
  EXPECT_NE(wider->failures()[0].problem.find("leaves the folder"), std::string::npos);
}

}  // namespace
