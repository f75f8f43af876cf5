#include "scene/import_support.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace graft::scene::detail {

SceneBuilder imported_scene(const std::string& id, const std::string& format, const std::string& dataset,
                     const std::filesystem::path& file) {
  SceneBuilder scene;
  scene.id() = id;
  scene.source_format() = format;
  scene.source_file() = file;
  scene.base_dir() = file.parent_path();
  scene.dataset() = dataset;
  return scene;
}

Vec3 estimated_normal(const OrientedBox& box, const Vec3& room_center) {
  const Mat3 axes = box.axes();
  int best = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axes.col(k).z()) > 0.7) continue;  // vertical axis
    if (best < 0 || box.extents[k] < box.extents[best]) best = k;
  }
  if (best < 0) return Vec3::UnitZ();
  Vec3 n(axes(0, best), axes(1, best), 0.0);
  n.normalize();
  const Vec3 to_room(room_center.x() - box.center.x(), room_center.y() - box.center.y(), 0.0);
  return n.dot(to_room) < 0 ? Vec3(-n) : n;
}

void Bounds::add(const Vec3& p) {
  lo_ = empty_ ? p : lo_.cwiseMin(p);
  hi_ = empty_ ? p : hi_.cwiseMax(p);
  empty_ = false;
}

void Bounds::add(const OrientedBox& box) {
  for (const Vec3& corner : box.corners()) add(corner);
}

OrientedBox Bounds::box(double min_extent) const {
  OrientedBox out;
  out.center = center();
  out.extents = (hi_ - lo_).cwiseMax(min_extent);
  return out;
}

TextRecord::TextRecord(const std::filesystem::path& file, size_t line, std::string_view text)
    : file_(&file), line_(line) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && blank(text[i])) ++i;
    const size_t start = i;
    while (i < text.size() && !blank(text[i])) ++i;
    if (i == start) continue;
    if (fields_.size() == kMaxFields) fail("more than " + std::to_string(kMaxFields) + " fields");
    fields_.push_back(text.substr(start, i - start));
  }
}

void TextRecord::fail(const std::string& problem) const {
  LoadFailure failure{file_->string(), "", problem};
  failure.line = line_;
  throw SceneFormatError(failure);
}

void TextRecord::require(size_t count) const {
  if (fields_.size() >= count) return;
  const std::string what = fields_.empty() ? "a record" : "'" + std::string(kind()) + "' record";
  fail(what + " needs " + std::to_string(count) + " fields, got " + std::to_string(fields_.size()));
}

double TextRecord::number(size_t i) const {
  require(i + 1);
  double value = 0;
  const std::string_view field = fields_[i];
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(value)) {
    fail("field " + std::to_string(i + 1) + " ('" + std::string(field) + "') is not a finite number");
  }
  return value;
}

long TextRecord::index(size_t i) const {
  require(i + 1);
  long value = 0;
  const std::string_view field = fields_[i];
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size() || value < -1) {
    fail("field " + std::to_string(i + 1) + " ('" + std::string(field) + "') is not an index");
  }
  return value;
}

namespace {

// Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF). Names read from text files end up in
// JSON replies, which must be valid UTF-8, as the JSON reader already
// guarantees for the JSON formats.
bool valid_utf8(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned lead = byte(i);
    size_t length = 0;
    unsigned min = 0, code = 0;
    if (lead < 0x80) { ++i; continue; }
    if ((lead & 0xE0) == 0xC0) { length = 2; min = 0x80; code = lead & 0x1F; }
    else if ((lead & 0xF0) == 0xE0) { length = 3; min = 0x800; code = lead & 0x0F; }
    else if ((lead & 0xF8) == 0xF0) { length = 4; min = 0x10000; code = lead & 0x07; }
    else return false;
    if (i + length > text.size()) return false;
    for (size_t k = 1; k < length; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) return false;
      code = (code << 6) | (byte(i + k) & 0x3F);
    }
    if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += length;
  }
  return true;
}

}  // namespace

void for_each_record(std::string_view text, const std::filesystem::path& file, size_t max_lines,
                     const std::function<void(const TextRecord&)>& visit) {
  constexpr size_t kMaxLineBytes = 64 * 1024;
  size_t line = 0;
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view content = text.substr(start, end - start);
    start = end + 1;
    if (++line > max_lines) TextRecord(file, line, "").fail("more than " + std::to_string(max_lines) + " lines");
    if (content.size() > kMaxLineBytes) {
      TextRecord(file, line, "").fail("line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    }
    if (!valid_utf8(content)) TextRecord(file, line, "").fail("line is not valid UTF-8");
    visit(TextRecord(file, line, content));
  }
  if (line == 0) TextRecord(file, 1, "").fail("empty file");
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneFormatError(LoadFailure{file.string(), "", "cannot open file"});
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw SceneFormatError(LoadFailure{file.string(), "", "cannot read file"});
  return text.str();
}

std::optional<std::filesystem::path> resolve_inside(const std::filesystem::path& folder,
                                                    const std::string& relative) {
  if (relative.empty()) return std::nullopt;
  std::error_code ec;
  const auto base = std::filesystem::canonical(folder, ec);
  if (ec) return std::nullopt;
  const auto path = std::filesystem::canonical(base / relative, ec);
  if (ec || !std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  const auto rel = path.lexically_relative(base);
  if (rel.empty() || *rel.begin() == "..") return std::nullopt;
  return path;
}

std::string image_if_present(const std::filesystem::path& folder, const std::string& relative) {
  std::error_code ec;
  return std::filesystem::is_regular_file(folder / relative, ec) ? relative : "";
}

}  // namespace graft::scene::detail
