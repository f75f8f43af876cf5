#include "scene/posed_frames.h"

namespace graft::scene {

namespace fs = std::filesystem;

std::optional<FramesLayout> detect_frames_layout(const fs::path& folder) {
  std::error_code ec;
  if (fs::is_directory(folder / "pose", ec) && fs::is_regular_file(folder / "intrinsic" / "intrinsic_color.txt", ec)) {
    return FramesLayout::ScanNet;
  }
  if (fs::is_regular_file(folder / "lowres_wide.traj", ec)) return FramesLayout::ARKitScenes;
  if (fs::is_regular_file(folder / "images.txt", ec) || fs::is_regular_file(folder / "colmap" / "images.txt", ec)) {
    return FramesLayout::ScanNetPP;
  }
  return std::nullopt;
}

std::string frames_layout_name(FramesLayout layout) {
  switch (layout) {
    case FramesLayout::ScanNet: return "scannet";
    case FramesLayout::ARKitScenes: return "arkitscenes";
    case FramesLayout::ScanNetPP: return "scannetpp";
  }
  return "";
}

std::vector<Frame> read_posed_frames(const fs::path& folder, size_t max_lines) {
  const auto layout = detect_frames_layout(folder);
  if (!layout) {
    throw SceneFormatError(LoadFailure{
        folder.string(), "",
        "not a frames folder: expected ScanNet (pose/, intrinsic/intrinsic_color.txt), ARKitScenes "
        "(lowres_wide.traj) or ScanNet++ (COLMAP images.txt, cameras.txt)"});
  }
  switch (*layout) {
    case FramesLayout::ScanNet: return read_scannet_frames(folder, max_lines);
    case FramesLayout::ARKitScenes: return read_arkitscenes_frames(folder, max_lines);
    case FramesLayout::ScanNetPP: return read_scannetpp_frames(folder, max_lines);
  }
  return {};
}

}  // namespace graft::scene
