// Posed camera frames as each dataset's own tools export them, one folder per
// scene, converted once at load to our convention: the world of the dataset's
// boxes (z up), world_from_cam with OpenCV camera axes (x right, y down,
// z forward) and pixels counted from the image's top-left corner.
//
//  - ScanNet (SensReader export): pose/<i>.txt camera-to-world 4x4,
//    intrinsic/intrinsic_color.txt, color/<i>.jpg, and <scene>.txt (the scan's
//    meta file) for the colour image size and the axisAlignment that takes
//    the scan's world into the aligned world the annotations use.
//  - ARKitScenes: lowres_wide.traj (timestamp, angle-axis, translation:
//    world-to-camera), lowres_wide_intrinsics/<video>_<t>.pincam,
//    lowres_wide/<video>_<t>.png.
//  - ScanNet++: a COLMAP text model, cameras.txt and images.txt (world-to-
//    camera, quaternion written QW QX QY QZ), in the folder or its colmap/.
//
// Image paths are relative to the folder and empty when the image is absent:
// frames without images still serve ranking and appearance order.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace graft::scene {

enum class FramesLayout { ScanNet, ARKitScenes, ScanNetPP };

// The layout the folder's files show; nothing when none matches.
std::optional<FramesLayout> detect_frames_layout(const std::filesystem::path& folder);
std::string frames_layout_name(FramesLayout layout);

// Frames in chronological order. Every text file is read within `max_lines`
// lines (and a folder within that many pose files); refusals are
// SceneFormatError naming the file and line.
std::vector<Frame> read_scannet_frames(const std::filesystem::path& folder, size_t max_lines);
std::vector<Frame> read_arkitscenes_frames(const std::filesystem::path& folder, size_t max_lines);
std::vector<Frame> read_scannetpp_frames(const std::filesystem::path& folder, size_t max_lines);
// Detects the layout and reads it; SceneFormatError for an unknown layout.
std::vector<Frame> read_posed_frames(const std::filesystem::path& folder, size_t max_lines);

}  // namespace graft::scene
