#include "scene_upload.h"

#include <unistd.h>

#include <cerrno>
#include <optional>
#include <random>
#include <set>

#include "common/error.h"
#include "scene/confined_path.h"
#include "scene/scene_documents.h"  // parse_frames
#include "scene/tar_archive.h"

namespace graft::server {

namespace {

// Why uploads could not be stored in `dir` (nothing when they can).
std::optional<std::string> data_dir_problem(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path existing = dir;
  while (!existing.empty() && !std::filesystem::exists(existing, ec)) existing = existing.parent_path();
  if (existing.empty()) existing = ".";
  if (!std::filesystem::is_directory(existing, ec)) {
    return existing == dir ? std::string("'") + dir.string() + "' is not a folder"
                           : "'" + dir.string() + "' lies under '" + existing.string() + "', which is not a folder";
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    return "'" + existing.string() + "' is not a folder the server may write in";
  return std::nullopt;
}

}  // namespace

UploadSettings read_upload_settings(SettingsSection& s, const std::filesystem::path& config_folder) {
  UploadSettings u;
  u.data_dir = config_relative(s.text_or_empty("data_dir"), config_folder);
  u.max_scene_bytes = static_cast<std::uintmax_t>(s.integer("max_scene_bytes", 1024, 1LL << 50));
  return u;
}

void finish_upload_settings(const SettingsSection& live, UploadSettings& settings) {
  if (settings.data_dir.empty()) {
    settings.data_dir = std::filesystem::temp_directory_path() / "graft-scenes";
  } else if (const auto problem = data_dir_problem(settings.data_dir)) {
    live.fail("data_dir", *problem);
  }
}

namespace fs = std::filesystem;

SceneFolder::~SceneFolder() {
  std::error_code ignored;  // a folder already gone is fine; nothing may throw here
  fs::remove_all(path_, ignored);
}

std::uintmax_t SceneFolder::bytes() const {
  std::uintmax_t total = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(path_, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  }
  return total;
}

void check_scene_id(const std::string& scene_id) {
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  };
  bool ok = !scene_id.empty() && scene_id.size() <= 128 && scene_id.front() != '.';
  for (char c : scene_id) ok = ok && allowed(c);
  if (!ok) {
    throw Error(ErrorKind::BadArgument,
                "a scene id is 1-128 characters of A-Z a-z 0-9 . _ - and does not start with '.'");
  }
}

void check_image_path(const scene::Frame& frame, const std::string& pointer) {
  if (frame.image_path.empty()) return;
  if (const auto problem = scene::lexical_confinement_problem(frame.image_path))
    throw json_input::InputError(pointer + "/image", "the image path " + *problem);
}

namespace {

std::string relative_text(const std::string& path, const fs::path& folder) {
  const std::string prefix = folder.string() + "/";
  return path.compare(0, prefix.size(), prefix) == 0 ? path.substr(prefix.size()) : path;
}

std::string without_folder(std::string text, const fs::path& folder) {
  const std::string prefix = folder.string() + "/";
  for (size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at)) {
    text.erase(at, prefix.size());
  }
  return text;
}

// A folder no other upload has: the counter names it, random bits keep it
// apart from folders a previous run of the server left behind.
std::shared_ptr<SceneFolder> new_folder(const UploadSettings& settings, const std::string& scene_id,
                                        std::uint64_t counter) {
  static thread_local std::mt19937_64 random{std::random_device{}()};
  const fs::path parent = settings.data_dir / scene_id;
  std::error_code ec;
  fs::create_directories(parent, ec);
  for (int attempt = 0; attempt < 8; ++attempt) {
    char tail[24];
    std::snprintf(tail, sizeof tail, "-%08llx", static_cast<unsigned long long>(random() & 0xffffffffu));
    const fs::path path = parent / ("v" + std::to_string(counter) + tail);
    if (fs::create_directory(path, ec)) return std::make_shared<SceneFolder>(path);
  }
  if (ec.value() == ENOSPC || ec.value() == EDQUOT) {
    throw Error(ErrorKind::DiskFull, "no room for the upload in the data directory (live.data_dir)");
  }
  throw Error(ErrorKind::Internal, "cannot create a folder for the scene under the data directory (live.data_dir): " +
                                       (ec ? ec.message() : std::string("name taken")));
}

// Frame images are served from the upload's folder only: one named outside
// it is refused now, naming the frame, rather than at its first GET.
void check_image_paths(const scene::Scene& scene, const std::string& pointer) {
  for (size_t i = 0; i < scene.frames().size(); ++i) check_image_path(scene.frames()[i], pointer + "/" + std::to_string(i));
}

// The archive's one scene file at its top level (what a folder walk would load).
fs::path entry_point(const std::vector<scene::TarFile>& files, const fs::path& folder) {
  std::vector<std::string> candidates, top;
  for (const auto& file : files) {
    if (file.path.find('/') != std::string::npos) continue;
    top.push_back(file.path);
    if (scene::is_scene_file_name(file.path)) candidates.push_back(file.path);
  }
  if (candidates.size() == 1) return folder / candidates.front();
  std::string listed;
  for (const auto& name : (candidates.empty() ? top : candidates)) listed += (listed.empty() ? "" : ", ") + name;
  throw Error(ErrorKind::BadArgument,
              "the archive must hold exactly one scene file (*.json or *.house) at its top level; it holds " +
                  (listed.empty() ? std::string("none") : (candidates.empty() ? "only " : "") + listed),
              Details{{"top_level_files", candidates.empty() ? top : candidates}});
}

}  // namespace

Error load_refusal(const scene::LoadFailure& failure, const fs::path& folder) {
  Details details = {{"file", relative_text(failure.file, folder)}};
  if (!failure.json_path.empty()) details.set("field", failure.json_path);
  if (failure.line > 0) details.set("line", failure.line);
  scene::LoadFailure shown = failure;
  shown.file = relative_text(failure.file, folder);
  shown.problem = without_folder(failure.problem, folder);
  return Error(ErrorKind::BadArgument, shown.message(), std::move(details));
}

StagedScene stage_scene(const std::string& scene_id, std::string_view body, bool tar, std::uint64_t counter,
                        const UploadSettings& settings) {
  check_scene_id(scene_id);
  if (body.size() > settings.max_scene_bytes) {
    throw Error(ErrorKind::TooLarge, "the scene is larger than the limit of " +
                                                std::to_string(settings.max_scene_bytes) +
                                                " bytes (live.max_scene_bytes)");
  }
  std::shared_ptr<SceneFolder> folder = new_folder(settings, scene_id, counter);
  fs::path file;
  if (tar) {
    scene::TarLimits limits;
    limits.max_total_bytes = settings.max_scene_bytes;
    file = entry_point(scene::extract_tar(body, folder->path() / "scene", limits), folder->path() / "scene");
  } else {
    scene::write_new_file(folder->path() / "scene", scene_id + ".json", body);
    file = folder->path() / "scene" / (scene_id + ".json");
  }
  // Whatever the document names stays inside the upload (confined_path.h).
  scene::StoreOptions confined = settings.store;
  confined.scenes_root = folder->path() / "scene";
  scene::ParsedFile parsed = scene::load_ready_scenes(file, confined);
  if (!parsed.failures.empty()) throw load_refusal(parsed.failures.front(), folder->path() / "scene");
  if (parsed.scenes.size() != 1) {
    std::string ids;
    for (size_t i = 0; i < parsed.scenes.size() && i < 5; ++i) ids += (i ? ", " : "") + parsed.scenes[i].id();
    throw Error(ErrorKind::BadArgument, "the document holds " + std::to_string(parsed.scenes.size()) +
                                               " scenes" + (ids.empty() ? "" : " (" + ids + (parsed.scenes.size() > 5 ? ", ..." : "") + ")") +
                                               "; a PUT carries exactly one");
  }
  check_image_paths(parsed.scenes.front(), "/frames");
  scene::SceneBuilder named(parsed.scenes.front());
  named.id() = scene_id;  // the path names the scene, whatever the document calls it
  return StagedScene{std::move(named).build(), std::move(folder)};
}

FramesUpload read_frames_upload(std::string_view body, bool tar, const json_input::Limits& limits) {
  FramesUpload upload;
  std::string_view document = body;
  if (tar) {
    upload.archive = body;
    bool found = false;
    for (const auto& file : scene::read_tar(body)) {
      if (file.path == "frames.json") {
        document = file.bytes;
        found = true;
      }
    }
    if (!found) throw Error(ErrorKind::BadArgument, "the archive has no frames.json at its top level");
  }
  const nlohmann::json parsed = json_input::parse(document, limits);
  const json_input::Reader root(parsed);
  root.allow_only({"frames"});
  upload.frames = scene::parse_frames(root.field("frames"));
  for (size_t i = 0; i < upload.frames.size(); ++i) check_image_path(upload.frames[i], "/frames/" + std::to_string(i));
  upload.frames_json = parsed["frames"].dump();
  return upload;
}

void store_frame_images(FramesUpload& upload, const fs::path& folder, const fs::path& base_dir,
                        std::uintmax_t max_bytes) {
  if (upload.archive.empty()) return;
  scene::TarLimits limits;
  limits.max_total_bytes = max_bytes;
  std::set<std::string> stored;
  for (const auto& file : scene::extract_tar(upload.archive, folder, limits)) stored.insert(file.path);
  const std::string prefix = fs::relative(folder, base_dir).generic_string() + "/";
  for (size_t i = 0; i < upload.frames.size(); ++i) {
    std::string& image = upload.frames[i].image_path;
    if (image.empty()) continue;
    if (!stored.count(image)) {
      throw json_input::InputError("/frames/" + std::to_string(i) + "/image",
                                   "'" + image + "' is not a file of the archive");
    }
    image = prefix + image;
  }
}

}  // namespace graft::server
