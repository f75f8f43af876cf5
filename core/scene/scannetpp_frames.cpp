// ScanNet++ frames: a COLMAP text model (see posed_frames.h).
#include <algorithm>
#include <map>

#include "scene/import_support.h"
#include "scene/posed_frames.h"

namespace graft::scene {
namespace {

namespace fs = std::filesystem;
using detail::TextRecord;

struct Camera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// cameras.txt: CAMERA_ID MODEL WIDTH HEIGHT PARAMS... The pinhole part of each
// model is kept; distortion terms are dropped (ranking needs no more).
std::map<long, Camera> read_cameras(const fs::path& file, size_t max_lines) {
  std::map<long, Camera> cameras;
  detail::for_each_record(detail::read_text_file(file), file, max_lines, [&](const TextRecord& r) {
    if (r.empty() || r.kind().front() == '#') return;
    r.require(7);
    Camera c;
    const std::string model = r.text(1);
    c.width = static_cast<int>(r.index(2));
    c.height = static_cast<int>(r.index(3));
    // Models with one focal length: f cx cy ...; with two: fx fy cx cy ...
    const bool one_focal = model == "SIMPLE_PINHOLE" || model == "SIMPLE_RADIAL" || model == "RADIAL" ||
                           model == "SIMPLE_RADIAL_FISHEYE" || model == "RADIAL_FISHEYE";
    const bool two_focal = model == "PINHOLE" || model == "OPENCV" || model == "OPENCV_FISHEYE" ||
                           model == "FULL_OPENCV" || model == "FOV" || model == "THIN_PRISM_FISHEYE";
    if (one_focal) {
      c.fx = c.fy = r.number(4);
      c.cx = r.number(5);
      c.cy = r.number(6);
    } else if (two_focal) {
      r.require(8);
      c.fx = r.number(4);
      c.fy = r.number(5);
      c.cx = r.number(6);
      c.cy = r.number(7);
    } else {
      r.fail("unknown COLMAP camera model '" + model + "'");
    }
    if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0)) r.fail("no usable intrinsics");
    if (!cameras.emplace(r.index(0), c).second) r.fail("duplicate camera id " + r.text(0));
  });
  return cameras;
}

struct Posed {
  std::string name;
  Frame frame;
};

}  // namespace

std::vector<Frame> read_scannetpp_frames(const fs::path& folder, size_t max_lines) {
  std::error_code ec;
  const fs::path model = fs::is_regular_file(folder / "images.txt", ec) ? folder : folder / "colmap";
  const auto cameras = read_cameras(model / "cameras.txt", max_lines);
  std::vector<Posed> posed;
  const fs::path images = model / "images.txt";
  // After the comments, two lines per image: the pose line, then its 2D
  // points (possibly empty, and counted all the same).
  bool points_line = false;
  detail::for_each_record(detail::read_text_file(images), images, max_lines, [&](const TextRecord& r) {
    if (!r.empty() && r.kind().front() == '#') return;
    if (points_line) {
      points_line = false;
      return;
    }
    if (r.empty()) return;  // blank lines between images
    points_line = true;
    // IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME: the world-to-camera pose
    // (COLMAP's camera has OpenCV axes), the quaternion scalar first.
    r.require(10);
    const Eigen::Quaterniond q(r.number(1), r.number(2), r.number(3), r.number(4));
    if (std::abs(q.norm() - 1.0) > 1e-3) r.fail("quaternion is not unit");
    const Mat3 cam_from_world = q.normalized().toRotationMatrix();
    auto camera = cameras.find(r.index(8));
    if (camera == cameras.end()) r.fail("unknown camera id " + r.text(8));
    Posed p;
    p.name = r.text(9);
    p.frame.camera.world_from_cam_rotation = cam_from_world.transpose();
    p.frame.camera.center = -cam_from_world.transpose() * r.vec3(5);
    p.frame.camera.fx = camera->second.fx;
    p.frame.camera.fy = camera->second.fy;
    p.frame.camera.cx = camera->second.cx;
    p.frame.camera.cy = camera->second.cy;
    p.frame.camera.width = camera->second.width;
    p.frame.camera.height = camera->second.height;
    posed.push_back(std::move(p));
  });
  if (posed.empty()) TextRecord(images, 1, "").fail("no images");
  // COLMAP lists images in no particular order; the capture's file names
  // (frame_000000.jpg, DSC00001.JPG) are numbered in capture order.
  std::sort(posed.begin(), posed.end(), [](const Posed& a, const Posed& b) { return a.name < b.name; });
  std::vector<Frame> frames;
  for (auto& p : posed) {
    p.frame.index = static_cast<int>(frames.size());
    p.frame.timestamp = static_cast<double>(p.frame.index);
    for (const char* images_folder : {"rgb/", "images/", "resized_images/", ""}) {
      if (p.frame.image_path.empty()) p.frame.image_path = detail::image_if_present(folder, images_folder + p.name);
    }
    frames.push_back(p.frame);
  }
  return frames;
}

}  // namespace graft::scene
