// ScanNet frames as SensReader exports them (see posed_frames.h).
#include <algorithm>
#include <charconv>

#include "scene/import_support.h"
#include "scene/posed_frames.h"

namespace graft::scene {
namespace {

namespace fs = std::filesystem;
using detail::TextRecord;

// ScanNet records at 30 Hz; the export keeps frame numbers, not times.
constexpr double kFramesPerSecond = 30.0;

// A 4x4 matrix written as 4 lines of 4 numbers. ScanNet writes "-inf" rows
// for frames whose tracking was lost: those read as nothing.
std::optional<Eigen::Matrix4d> read_matrix_file(const fs::path& file, size_t max_lines) {
  Eigen::Matrix4d m;
  int row = 0;
  bool finite = true;
  detail::for_each_record(detail::read_text_file(file), file, max_lines, [&](const TextRecord& r) {
    if (r.empty()) return;
    if (row == 4) r.fail("a 4x4 matrix has 4 rows");
    r.require(4);
    for (int c = 0; c < 4; ++c) {
      const std::string field = r.text(c);
      if (field.find("inf") != std::string::npos || field.find("nan") != std::string::npos) {
        finite = false;
      } else {
        m(row, c) = r.number(c);
      }
    }
    ++row;
  });
  if (row != 4) TextRecord(file, 1, "").fail("a 4x4 matrix has 4 rows, got " + std::to_string(row));
  if (!finite) return std::nullopt;
  return m;
}

struct ScanInfo {
  Eigen::Matrix4d axis_alignment = Eigen::Matrix4d::Identity();
  int width = 0, height = 0;
};

// The scan's "<scene>.txt": "key = value..." lines.
ScanInfo read_scan_info(const fs::path& file, size_t max_lines) {
  ScanInfo info;
  detail::for_each_record(detail::read_text_file(file), file, max_lines, [&](const TextRecord& r) {
    if (r.size() < 3 || r.text(1) != "=") return;
    if (r.kind() == "axisAlignment") {
      r.require(18);
      for (int k = 0; k < 16; ++k) info.axis_alignment(k / 4, k % 4) = r.number(2 + k);
    } else if (r.kind() == "colorWidth") {
      info.width = static_cast<int>(r.index(2));
    } else if (r.kind() == "colorHeight") {
      info.height = static_cast<int>(r.index(2));
    }
  });
  if (info.width <= 0 || info.height <= 0) {
    TextRecord(file, 1, "").fail("no colorWidth and colorHeight");
  }
  return info;
}

}  // namespace

std::vector<Frame> read_scannet_frames(const fs::path& folder, size_t max_lines) {
  // The scan's meta file is named after the scene, as the folder is.
  const fs::path info_file = folder / (folder.filename().string() + ".txt");
  std::error_code ec;
  if (!fs::is_regular_file(info_file, ec)) {
    throw SceneFormatError(LoadFailure{info_file.string(), "",
                                       "missing: the scan's meta file gives the axis alignment"});
  }
  const ScanInfo info = read_scan_info(info_file, max_lines);
  const fs::path intrinsic_file = folder / "intrinsic" / "intrinsic_color.txt";
  const auto k = read_matrix_file(intrinsic_file, max_lines);
  if (!k || !((*k)(0, 0) > 0) || !((*k)(1, 1) > 0)) {
    TextRecord(intrinsic_file, 1, "").fail("no usable focal lengths");
  }

  std::vector<std::pair<long, fs::path>> poses;  // frame number, file
  for (auto it = fs::directory_iterator(folder / "pose", ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string stem = it->path().stem().string();
    long number = 0;
    const auto [end, parse_ec] = std::from_chars(stem.data(), stem.data() + stem.size(), number);
    if (it->path().extension() != ".txt" || parse_ec != std::errc() || end != stem.data() + stem.size()) continue;
    if (poses.size() == max_lines) {
      throw SceneFormatError(LoadFailure{(folder / "pose").string(), "",
                                         "more than " + std::to_string(max_lines) + " pose files"});
    }
    poses.emplace_back(number, it->path());
  }
  std::sort(poses.begin(), poses.end());

  std::vector<Frame> frames;
  for (const auto& [number, file] : poses) {
    const auto world_from_cam = read_matrix_file(file, max_lines);
    if (!world_from_cam) continue;  // tracking lost
    // Poses are camera-to-world in the scan's world, with OpenCV camera axes;
    // the axis alignment takes them into the aligned world.
    const Eigen::Matrix4d aligned = info.axis_alignment * *world_from_cam;
    Frame frame;
    frame.index = static_cast<int>(number);
    frame.timestamp = static_cast<double>(number) / kFramesPerSecond;
    frame.camera.world_from_cam_rotation = aligned.topLeftCorner<3, 3>();
    if (!geometry::is_rotation(frame.camera.world_from_cam_rotation, 1e-3)) {
      TextRecord(file, 1, "").fail("pose rotation (after axis alignment) is not a rotation");
    }
    frame.camera.center = aligned.topRightCorner<3, 1>();
    frame.camera.fx = (*k)(0, 0);
    frame.camera.fy = (*k)(1, 1);
    frame.camera.cx = (*k)(0, 2);
    frame.camera.cy = (*k)(1, 2);
    frame.camera.width = info.width;
    frame.camera.height = info.height;
    frame.image_path = detail::image_if_present(folder, "color/" + std::to_string(number) + ".jpg");
    frames.push_back(frame);
  }
  if (frames.empty()) {
    throw SceneFormatError(LoadFailure{(folder / "pose").string(), "", "no usable pose files"});
  }
  return frames;
}

}  // namespace graft::scene
