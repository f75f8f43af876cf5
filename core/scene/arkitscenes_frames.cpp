// ARKitScenes frames: lowres_wide.traj and its .pincam intrinsics (see posed_frames.h).
#include <cmath>
#include <map>

#include "scene/import_support.h"
#include "scene/posed_frames.h"

namespace graft::scene {
namespace {

namespace fs = std::filesystem;
using detail::TextRecord;

// Frame files are named "<video>_<t>" with t in seconds to 3 decimals, and
// the dataset's own loader matches a trajectory time to them within 1 ms.
long long milliseconds(double seconds) { return std::llround(seconds * 1000.0); }

struct Intrinsics {
  std::string stem;  // "<video>_<t>", the name of the matching image
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// A .pincam file: one line "width height fx fy cx cy".
Intrinsics read_pincam(const fs::path& file, size_t max_lines) {
  Intrinsics in;
  in.stem = file.stem().string();
  bool read = false;
  detail::for_each_record(detail::read_text_file(file), file, max_lines, [&](const TextRecord& r) {
    if (r.empty() || read) return;
    r.require(6);
    in.width = static_cast<int>(r.index(0));
    in.height = static_cast<int>(r.index(1));
    in.fx = r.number(2);
    in.fy = r.number(3);
    in.cx = r.number(4);
    in.cy = r.number(5);
    if (in.width <= 0 || in.height <= 0 || !(in.fx > 0) || !(in.fy > 0)) r.fail("no usable intrinsics");
    read = true;
  });
  if (!read) TextRecord(file, 1, "").fail("no intrinsics line");
  return in;
}

// The time a "<video>_<t>" stem names, if it does.
std::optional<double> stem_time(const std::string& stem) {
  const auto cut = stem.rfind('_');
  if (cut == std::string::npos) return std::nullopt;
  try {
    size_t used = 0;
    const double t = std::stod(stem.substr(cut + 1), &used);
    if (used != stem.size() - cut - 1 || !std::isfinite(t)) return std::nullopt;
    return t;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::vector<Frame> read_arkitscenes_frames(const fs::path& folder, size_t max_lines) {
  std::map<long long, Intrinsics> intrinsics;  // by time in ms
  std::error_code ec;
  const fs::path pincams = folder / "lowres_wide_intrinsics";
  for (auto it = fs::directory_iterator(pincams, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (it->path().extension() != ".pincam") continue;
    const auto t = stem_time(it->path().stem().string());
    if (!t) continue;
    if (intrinsics.size() == max_lines) {
      throw SceneFormatError(LoadFailure{pincams.string(), "", "more than " + std::to_string(max_lines) + " files"});
    }
    intrinsics.emplace(milliseconds(*t), read_pincam(it->path(), max_lines));
  }
  if (intrinsics.empty()) {
    throw SceneFormatError(LoadFailure{pincams.string(), "", "no <video>_<time>.pincam intrinsics"});
  }

  std::vector<Frame> frames;
  const fs::path traj = folder / "lowres_wide.traj";
  detail::for_each_record(detail::read_text_file(traj), traj, max_lines, [&](const TextRecord& r) {
    if (r.empty()) return;
    r.require(7);
    const double t = r.number(0);
    if (!frames.empty() && t < frames.back().timestamp) r.fail("timestamps go back in time");
    // The documented columns: time, rotation as angle-axis (radians), translation
    // (metres). The dataset's loader reads them as world-to-camera and inverts.
    const Vec3 angle_axis = r.vec3(1);
    const double angle = angle_axis.norm();
    const Mat3 cam_from_world = angle > 0 ? Eigen::AngleAxisd(angle, angle_axis / angle).toRotationMatrix()
                                          : Mat3::Identity();
    const Vec3 t_cam_from_world = r.vec3(4);
    Frame frame;
    frame.index = static_cast<int>(frames.size());
    frame.timestamp = t;
    frame.camera.world_from_cam_rotation = cam_from_world.transpose();
    frame.camera.center = -cam_from_world.transpose() * t_cam_from_world;
    // The intrinsics of this time (within 1 ms) with its image; else the
    // nearest time's intrinsics and no image.
    const long long ms = milliseconds(t);
    const Intrinsics* exact = nullptr;
    for (long long d : {0LL, -1LL, 1LL}) {
      auto it = intrinsics.find(ms + d);
      if (!exact && it != intrinsics.end()) exact = &it->second;
    }
    const Intrinsics* used = exact;
    if (!used) {
      auto after = intrinsics.lower_bound(ms);
      if (after == intrinsics.end() || (after != intrinsics.begin() && ms - std::prev(after)->first < after->first - ms)) {
        --after;
      }
      used = &after->second;
    }
    frame.camera.fx = used->fx;
    frame.camera.fy = used->fy;
    frame.camera.cx = used->cx;
    frame.camera.cy = used->cy;
    frame.camera.width = used->width;
    frame.camera.height = used->height;
    if (exact) frame.image_path = detail::image_if_present(folder, "lowres_wide/" + exact->stem + ".png");
    frames.push_back(frame);
  });
  if (frames.empty()) TextRecord(traj, 1, "").fail("no poses");
  return frames;
}

}  // namespace graft::scene
