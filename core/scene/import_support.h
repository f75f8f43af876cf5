// Private to the scene module: what every importer of a foreign scene format
// needs besides its own conventions: an estimated facing, the bounds of a set
// of boxes or points, and a bounded reader for whitespace-separated text
// files whose refusals name the file and line.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace graft::scene::detail {

// An empty scene read from `file` of `format`: its id, provenance, dataset,
// and the file's folder as the one its frame images resolve in.
SceneBuilder imported_scene(const std::string& id, const std::string& format, const std::string& dataset,
                     const std::filesystem::path& file);

// A facing for a box whose source gives no surface normal. Objects mostly face
// into the room, so: the horizontal box axis across the object's depth (the
// shorter horizontal extent), pointed towards the room centre's side. An
// estimate: callers set ObjectNode::normal_given = false.
Vec3 estimated_normal(const OrientedBox& box, const Vec3& room_center);

// Axis-aligned bounds grown point by point; a box from them once non-empty.
class Bounds {
 public:
  void add(const Vec3& p);
  void add(const OrientedBox& box);  // its 8 corners
  bool empty() const { return empty_; }
  Vec3 center() const { return 0.5 * (lo_ + hi_); }
  // The bounds as an axis-aligned box, each extent at least `min_extent`.
  OrientedBox box(double min_extent = 1e-3) const;

 private:
  bool empty_ = true;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
};

// One line of a whitespace-separated text format, split into fields; every
// read that fails throws SceneFormatError naming the file and the line.
class TextRecord {
 public:
  static constexpr size_t kMaxFields = 64;
  TextRecord(const std::filesystem::path& file, size_t line, std::string_view text);

  bool empty() const { return fields_.empty(); }
  size_t size() const { return fields_.size(); }
  std::string_view kind() const { return fields_.front(); }  // the first field
  size_t line() const { return line_; }

  [[noreturn]] void fail(const std::string& problem) const;
  void require(size_t count) const;  // at least `count` fields
  std::string text(size_t i) const { return std::string(fields_.at(i)); }
  double number(size_t i) const;  // finite
  long index(size_t i) const;     // an integer >= -1 (-1: none)
  Vec3 vec3(size_t i) const { return Vec3(number(i), number(i + 1), number(i + 2)); }

 private:
  const std::filesystem::path* file_;
  size_t line_;
  std::vector<std::string_view> fields_;
};

// Calls `visit` for every line of `text` in order (1-based, empty lines
// included: some formats count them), after refusing lines over 64 KiB and
// files of more than `max_lines` lines. One pass: the work is bounded.
void for_each_record(std::string_view text, const std::filesystem::path& file, size_t max_lines,
                     const std::function<void(const TextRecord&)>& visit);

// A whole file; SceneFormatError naming it when it cannot be read.
std::string read_text_file(const std::filesystem::path& file);

// `relative` resolved beneath `folder` through symlinks, when it names a
// regular file there; nothing when it is absent or resolves outside.
std::optional<std::filesystem::path> resolve_inside(const std::filesystem::path& folder,
                                                    const std::string& relative);

// `relative` when it names a regular file inside `folder`, else "" (a frame
// whose image is absent is still a posed frame).
std::string image_if_present(const std::filesystem::path& folder, const std::string& relative);

// InputError at `frame_pointer`/index or /timestamp unless `frame` may follow
// `previous` in a scene: a greater index, a timestamp no earlier.
void check_frame_follows(const Frame& previous, const Frame& frame, const std::string& frame_pointer);

}  // namespace graft::scene::detail
