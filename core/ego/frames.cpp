// Safe resolution and reading of frame image files.
#include <algorithm>
#include <fstream>
#include <iterator>

#include "ego/ego.h"

namespace graft::ego {

namespace fs = std::filesystem;

void require_frames(const scene::Scene& scene) {
  if (scene.frames().empty()) {
    throw Error(ErrorKind::BadArgument,
                "scene '" + scene.id() + "' has no posed frames; frame retrieval and appearance order need them",
                {{"scene_id", scene.id()}});
  }
}

fs::path frame_image_file(const scene::Scene& scene, int frame_index) {
  require_frames(scene);
  const scene::Frame* frame = scene.find_frame(frame_index);
  if (!frame) {
    throw Error(ErrorKind::NotFound, "scene '" + scene.id() + "' has no frame " + std::to_string(frame_index),
                {{"scene_id", scene.id()}, {"frame", frame_index}});
  }
  if (frame->image_path.empty()) {
    throw Error(ErrorKind::NotFound, "frame " + std::to_string(frame_index) + " has no image",
                {{"scene_id", scene.id()}, {"frame", frame_index}});
  }
  if (auto file = scene.resolve_inside(frame->image_path)) return *file;
  // Refused: say whether the path tried to leave the folder (lexically, or
  // through a symlink to an existing file outside) or is simply missing.
  const fs::path relative = fs::path(frame->image_path).lexically_normal();
  std::error_code ec;
  const bool escapes = relative.is_absolute() || (!relative.empty() && *relative.begin() == "..") ||
                       fs::is_regular_file(scene.base_dir() / relative, ec);
  throw Error(ErrorKind::NotFound,
              "frame " + std::to_string(frame_index) +
                  (escapes ? " image is not available" : " image file is missing"),
              {{"scene_id", scene.id()},
               {"frame", frame_index},
               {"reason", escapes ? "outside_scene_folder" : "missing_file"},
               {"path", frame->image_path}});
}

namespace {

// The served types by file extension (lower case).
struct ImageExtension {
  const char* extension;
  const char* media_type;
};
constexpr ImageExtension kImageExtensions[] = {
    {".png", "image/png"}, {".jpg", "image/jpeg"}, {".jpeg", "image/jpeg"}, {".webp", "image/webp"}};

// "png, jpeg, webp": the served types, as a refusal names them.
std::string type_names() {
  std::string names;
  for (const std::string& type : frame_image_types()) names += (names.empty() ? "" : ", ") + type.substr(type.find('/') + 1);
  return names;
}

// The served type of `file`, by its extension, case-insensitively.
std::string image_content_type(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const ImageExtension& known : kImageExtensions)
    if (ext == known.extension) return known.media_type;
  throw Error(ErrorKind::NotFound, "frame image '" + file.filename().string() +
                                       "' is not a served image type (" + type_names() + ")");
}

}  // namespace

const std::vector<std::string>& frame_image_types() {
  static const std::vector<std::string> types = [] {
    std::vector<std::string> distinct;
    for (const ImageExtension& known : kImageExtensions)
      if (std::find(distinct.begin(), distinct.end(), known.media_type) == distinct.end()) distinct.push_back(known.media_type);
    return distinct;
  }();
  return types;
}

FrameImage read_frame_image(const scene::Scene& scene, int frame_index) {
  const fs::path file = frame_image_file(scene, frame_index);
  FrameImage image;
  image.content_type = image_content_type(file);
  std::ifstream in(file, std::ios::binary);
  image.bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) {
    throw Error(ErrorKind::NotFound, "frame " + std::to_string(frame_index) + " image cannot be read",
                {{"scene_id", scene.id()}, {"frame", frame_index}, {"reason", "unreadable"}});
  }
  return image;
}

}  // namespace graft::ego
