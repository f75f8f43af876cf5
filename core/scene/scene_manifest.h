// A scene manifest: a small JSON file, loaded like any scene path, that joins
// scene files with the posed frames of their scans:
//
//   {"format": "graft.manifest/1",
//    "scenes": ["meta/scannet_meta_info_val.json"],
//    "frames": {"scene0011_00": "scannet/scene0011_00"}}
//
// "detections" builds scenes from a detector's output instead (scene id ->
// entry, see read_detected_scene in scene/detections.h), e.g.
//    "detections": {"scene0011_00": {"kind": "mask3d", "predictions":
//      "mask3d/scene0011_00.txt", "mesh": "scans/scene0011_00_vh_clean_2.ply",
//      "label_space": "scannet200"}}
// ("scenes" may then be left out); frames attach to those scenes too.
//
// Paths are relative to the manifest and must stay inside its root folder
// (confined_path.h): the manifest's own folder, or a wider one the operator
// names (scenes_root); an uploaded manifest's root is always its upload. Each frames folder is read as its
// dataset's tools export it (posed_frames.h) and becomes the scene's folder:
// frame images resolve, and are served, only inside it. A listed file that
// fails, a frames entry naming no listed scene, or a frames folder that fails
// is listed under the load's failures (that scene does not load); the other
// scenes load.
#pragma once

#include <filesystem>
#include <functional>

#include "common/json_input.h"  // the parsed document these read
#include "scene/scene.h"

namespace graft::scene {

bool is_scene_manifest(const nlohmann::json& document);

// The folder a manifest at `file` is confined to: `scenes_root` when set and
// the manifest lies in it, else the manifest's own folder.
std::filesystem::path manifest_root(const std::filesystem::path& file, const std::filesystem::path& scenes_root);

// The scenes of every listed file, read by `read_listed` (which refuses
// manifests, so manifests never nest), with the frames attached; text files
// of the frames folders are read within `max_lines` lines. A path leaving
// `root` is a failure naming its JSON pointer (that scene does not load). Throws
// json_input::InputError when the manifest itself is malformed.
ParsedFile read_scene_manifest(const nlohmann::json& document, const std::filesystem::path& file,
                               const std::filesystem::path& root, size_t max_lines,
                               const std::function<ParsedFile(const std::filesystem::path&)>& read_listed);

}  // namespace graft::scene
