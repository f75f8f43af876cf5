// A scene sent to PUT /v1/scenes/{scene_id}, made ready to publish. Every
// upload gets a folder of its own under the data directory,
// <data_dir>/<scene_id>/v<counter>-<random>, which becomes the scene's folder:
// frame images resolve, and are served, only inside it. A JSON body is
// written there as <scene_id>.json; a tar archive (formats made of folders)
// is extracted there and its one scene file at the top level is the entry
// point. Then the file is read by the same loader as the configured scene
// paths, so an upload is validated completely before anything is published.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"
#include "settings_section.h"

namespace graft::server {

// A scene's folder, removed with everything in it when the last version
// using it is gone (versions that append frames share their folder).
class SceneFolder {
 public:
  explicit SceneFolder(std::filesystem::path path) : path_(std::move(path)) {}
  SceneFolder(const SceneFolder&) = delete;
  SceneFolder& operator=(const SceneFolder&) = delete;
  ~SceneFolder();
  const std::filesystem::path& path() const { return path_; }
  // The bytes of the files in it.
  std::uintmax_t bytes() const;

 private:
  std::filesystem::path path_;
};

// The uploads' part of the config's "live" section (data_dir, max_scene_bytes),
// and what the server adds to it at start (the loader's options, the ego gate).
struct UploadSettings {
  std::filesystem::path data_dir;      // live.data_dir; "" there: graft-scenes in the system's temporary directory
  std::uintmax_t max_scene_bytes = 0;  // a scene's files together (live.max_scene_bytes)
  scene::StoreOptions store;           // the loader's options: vocabulary, limits, completion
  // A scene's visible-frame sets extended to the frames appended from
  // `first_new` on (the ego module's extend_visible_frames); may be empty.
  std::function<SharedVector<scene::VisibleFrames>(const scene::Scene&, std::size_t first_new)> extend_scene;
};

// Reads the uploads' keys of `live` (the scene store and the allocator read
// the others). A relative data_dir is taken from `config_folder`.
UploadSettings read_upload_settings(SettingsSection& live, const std::filesystem::path& config_folder);
// Once every key of `live` is read and known (its disk is looked at last):
// data_dir must be a folder the server may write in, or be creatable in one;
// "" becomes graft-scenes in the system's temporary directory.
void finish_upload_settings(const SettingsSection& live, UploadSettings& settings);

struct StagedScene {
  scene::Scene scene;  // indexed, completed, id set to the path's id; version not set
  std::shared_ptr<SceneFolder> folder;
};

// Scene ids a path may name: 1-128 of [A-Za-z0-9._-], not starting with '.'
// (an id is also a folder name). Throws BadArgument otherwise.
void check_scene_id(const std::string& scene_id);

// Stages, reads and checks one scene. Throws graft::Error: BadArgument for
// a document the loader refuses (the loader's message; details name the file
// inside the upload, and the JSON pointer as `field` or the `line`), an
// archive without exactly one scene file at its top, or a document holding
// other than one scene; TooLarge beyond max_scene_bytes. The folder is
// removed again when it throws.
StagedScene stage_scene(const std::string& scene_id, std::string_view body, bool tar,
                        std::uint64_t counter, const UploadSettings& settings);

// Frames appended to a scene: their metadata, the document they came in (for
// the version's hash) and, when they came as a tar archive, the archive
// holding their images. What POST /v1/scenes/{scene_id}/frames reads.
struct FramesUpload {
  std::vector<scene::Frame> frames;
  std::string frames_json;
  std::string_view archive;
};
// Reads a frames body: JSON {"frames": [...]}, or a tar archive with
// frames.json (the same document) at its top and the images it names.
// Throws json_input::InputError (400 with the pointer) or graft::Error.
FramesUpload read_frames_upload(std::string_view body, bool tar, const json_input::Limits& limits);
// Writes the archive's images into `folder` (created; inside the scene's
// folder) and makes each frame's image path name its copy there. Throws
// BadArgument for a frame whose image is not in the archive.
void store_frame_images(FramesUpload& upload, const std::filesystem::path& folder,
                        const std::filesystem::path& base_dir, std::uintmax_t max_bytes);

// Throws json_input::InputError at `pointer`/image when the frame's image is
// absolute or leaves the scene's folder (confined_path.h).
void check_image_path(const scene::Frame& frame, const std::string& pointer);

// A LoadFailure as the one error shape: its message with the server's own
// folders left out, and details {file, field, line} relative to `folder`.
Error load_refusal(const scene::LoadFailure& failure, const std::filesystem::path& folder);

}  // namespace graft::server
