#include "scene/ply_reader.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>

#include "scene/import_support.h"

namespace graft::scene {
namespace {

using detail::TextRecord;

constexpr size_t kMaxHeaderBytes = 64 * 1024;
// Coordinates are metres of a reconstruction: beyond this one is corrupt (and
// would overflow the box and grid arithmetic).
constexpr double kMaxCoordinate = 1e6;

bool usable(const Vec3& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxCoordinate; }

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

size_t size_of(Scalar type) {
  switch (type) {
    case Scalar::Int8: case Scalar::UInt8: return 1;
    case Scalar::Int16: case Scalar::UInt16: return 2;
    case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 0;
}

// The PLY type names, old ("float") and sized ("float32") alike.
std::optional<Scalar> scalar_named(std::string_view name) {
  if (name == "char" || name == "int8") return Scalar::Int8;
  if (name == "uchar" || name == "uint8") return Scalar::UInt8;
  if (name == "short" || name == "int16") return Scalar::Int16;
  if (name == "ushort" || name == "uint16") return Scalar::UInt16;
  if (name == "int" || name == "int32") return Scalar::Int32;
  if (name == "uint" || name == "uint32") return Scalar::UInt32;
  if (name == "float" || name == "float32") return Scalar::Float32;
  if (name == "double" || name == "float64") return Scalar::Float64;
  return std::nullopt;
}

struct Property {
  std::string name;
  Scalar type = Scalar::Float32;
  bool list = false;
  Scalar count_type = Scalar::UInt8;  // lists only
};

struct Element {
  std::string name;
  size_t count = 0;
  size_t line = 0;  // of its header line
  std::vector<Property> properties;
};

struct Header {
  bool binary = false;
  std::vector<Element> elements;
  size_t body_offset = 0;  // first byte after end_header's line
  size_t lines = 0;        // header lines, for ASCII body line numbers
};

Header read_header(std::string_view bytes, const std::filesystem::path& file, size_t max_vertices) {
  Header header;
  bool format_seen = false;
  size_t line = 0;
  for (size_t start = 0;;) {
    const size_t end = bytes.find('\n', start);
    if (end == std::string_view::npos || end > kMaxHeaderBytes) {
      TextRecord(file, line + 1, "").fail(end == std::string_view::npos ? "the header has no end_header line"
                                                                         : "header longer than 64 KiB");
    }
    const TextRecord r(file, ++line, bytes.substr(start, end - start));
    start = end + 1;
    if (line == 1) {
      if (r.empty() || r.kind() != "ply") r.fail("not a PLY file (its first line is not 'ply')");
      continue;
    }
    if (r.empty() || r.kind() == "comment" || r.kind() == "obj_info") continue;
    if (r.kind() == "end_header") {
      if (!format_seen) r.fail("end_header before a format line");
      header.body_offset = start;
      header.lines = line;
      return header;
    }
    if (r.kind() == "format") {
      r.require(3);
      if (r.text(1) == "binary_little_endian") {
        header.binary = true;
      } else if (r.text(1) != "ascii") {
        r.fail("format '" + r.text(1) + "' is not read (ascii or binary_little_endian)");
      }
      if (r.text(2) != "1.0") r.fail("format version '" + r.text(2) + "' is not 1.0");
      format_seen = true;
    } else if (r.kind() == "element") {
      r.require(3);
      const long count = r.index(2);
      if (count < 0) r.fail("element count must not be negative");
      if (r.text(1) == "vertex" && static_cast<size_t>(count) > max_vertices) {
        r.fail("more than " + std::to_string(max_vertices) + " vertices");
      }
      header.elements.push_back(Element{r.text(1), static_cast<size_t>(count), line, {}});
    } else if (r.kind() == "property") {
      if (header.elements.empty()) r.fail("property before any element");
      Property property;
      if (r.size() > 1 && r.text(1) == "list") {
        r.require(5);
        const auto count_type = scalar_named(r.text(2)), type = scalar_named(r.text(3));
        if (!count_type || !type) r.fail("unknown property type");
        if (*count_type == Scalar::Float32 || *count_type == Scalar::Float64) r.fail("list count must be an integer type");
        property = Property{r.text(4), *type, true, *count_type};
      } else {
        r.require(3);
        const auto type = scalar_named(r.text(1));
        if (!type) r.fail("unknown property type '" + r.text(1) + "'");
        property = Property{r.text(2), *type, false, Scalar::UInt8};
      }
      header.elements.back().properties.push_back(property);
    } else {
      r.fail("unknown header line '" + std::string(r.kind()) + "'");
    }
  }
}

// Where x, y and z are among the vertex properties.
std::array<size_t, 3> xyz_positions(const Element& vertex, const std::filesystem::path& file) {
  std::array<size_t, 3> at{};
  const char* names[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    size_t i = 0;
    while (i < vertex.properties.size() && vertex.properties[i].name != names[k]) ++i;
    if (i == vertex.properties.size() || vertex.properties[i].list) {
      TextRecord(file, vertex.line, "").fail(std::string("the vertex element has no scalar '") + names[k] + "' property");
    }
    at[k] = i;
  }
  return at;
}

// Binary little-endian records, read byte by byte so the host's order does not matter.
class BinaryBody {
 public:
  BinaryBody(std::string_view bytes, size_t offset, const std::filesystem::path& file)
      : bytes_(bytes), offset_(offset), file_(file) {}

  double scalar(Scalar type) {
    const size_t n = size_of(type);
    if (bytes_.size() - offset_ < n) {
      throw SceneFormatError(LoadFailure{file_.string(), "",
                                         "binary data ends at byte " + std::to_string(bytes_.size()) +
                                             ", before the header's element counts are read"});
    }
    std::uint64_t bits = 0;
    for (size_t k = 0; k < n; ++k) bits |= std::uint64_t(static_cast<unsigned char>(bytes_[offset_ + k])) << (8 * k);
    offset_ += n;
    switch (type) {
      case Scalar::Int8: return static_cast<std::int8_t>(bits);
      case Scalar::UInt8: return static_cast<std::uint8_t>(bits);
      case Scalar::Int16: return static_cast<std::int16_t>(bits);
      case Scalar::UInt16: return static_cast<std::uint16_t>(bits);
      case Scalar::Int32: return static_cast<std::int32_t>(bits);
      case Scalar::UInt32: return static_cast<std::uint32_t>(bits);
      case Scalar::Float32: {
        const auto word = static_cast<std::uint32_t>(bits);
        float f;
        std::memcpy(&f, &word, sizeof f);
        return f;
      }
      case Scalar::Float64: {
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return d;
      }
    }
    return 0;
  }
  size_t offset() const { return offset_; }

 private:
  std::string_view bytes_;
  size_t offset_;
  const std::filesystem::path& file_;
};

// Walks the elements in order up to the vertex element, whose records
// `read(element, xyz, skip_only, out)` reads (the others it only skips).
template <class ReadRecords>
std::vector<Vec3> vertices_of(const Header& header, std::string_view bytes, const std::filesystem::path& file,
                              ReadRecords read) {
  for (const Element& element : header.elements) {
    const bool vertices = element.name == "vertex";
    std::array<size_t, 3> at{};
    if (vertices) at = xyz_positions(element, file);
    std::vector<Vec3> out;
    if (vertices) out.reserve(std::min(element.count, bytes.size()));  // a count the file cannot hold reserves nothing more
    read(element, at, !vertices, out);
    if (vertices) return out;
  }
  TextRecord(file, header.lines, "").fail("the header declares no vertex element");
}

std::vector<Vec3> read_binary(const Header& header, std::string_view bytes, const std::filesystem::path& file) {
  BinaryBody body(bytes, header.body_offset, file);
  return vertices_of(header, bytes, file, [&](const Element& element, const std::array<size_t, 3>& at, bool skip,
                                              std::vector<Vec3>& out) {
    // A record of no properties has no bytes: there is nothing to skip.
    const size_t records = element.properties.empty() ? 0 : element.count;
    for (size_t i = 0; i < records; ++i) {
      Vec3 p = Vec3::Zero();
      for (size_t k = 0; k < element.properties.size(); ++k) {
        const Property& property = element.properties[k];
        if (property.list) {
          const double count = body.scalar(property.count_type);
          if (count < 0) {
            throw SceneFormatError(LoadFailure{file.string(), "", "negative list length at byte " + std::to_string(body.offset())});
          }
          for (size_t j = 0; j < static_cast<size_t>(count); ++j) body.scalar(property.type);
          continue;
        }
        const double value = body.scalar(property.type);
        for (int c = 0; c < 3; ++c) {
          if (at[c] == k) p[c] = value;
        }
      }
      if (skip) continue;
      if (!usable(p)) {
        throw SceneFormatError(LoadFailure{file.string(), "", "vertex " + std::to_string(i) +
                                                                  " is not finite or lies beyond 1e6 m"});
      }
      out.push_back(p);
    }
  });
}

std::vector<Vec3> read_ascii(const Header& header, std::string_view bytes, const std::filesystem::path& file) {
  std::string_view body = bytes.substr(header.body_offset);
  size_t line = header.lines;
  const auto next_record = [&]() {
    for (;;) {
      if (body.empty()) TextRecord(file, line, "").fail("the file ends before the header's element counts are read");
      size_t end = body.find('\n');
      if (end == std::string_view::npos) end = body.size();
      TextRecord r(file, ++line, body.substr(0, end));
      body.remove_prefix(std::min(end + 1, body.size()));
      if (!r.empty()) return r;
    }
  };
  return vertices_of(header, bytes, file, [&](const Element& element, const std::array<size_t, 3>& at, bool skip,
                                              std::vector<Vec3>& out) {
    for (size_t i = 0; i < element.count; ++i) {
      const TextRecord r = next_record();
      if (skip) continue;
      Vec3 p = Vec3::Zero();
      size_t field = 0;
      for (size_t k = 0; k < element.properties.size(); ++k) {
        if (element.properties[k].list) {
          field += 1 + static_cast<size_t>(r.index(field) < 0 ? 0 : r.index(field));
          continue;
        }
        for (int c = 0; c < 3; ++c) {
          if (at[c] == k) p[c] = r.number(field);
        }
        ++field;
      }
      r.require(field);
      if (!usable(p)) r.fail("the vertex lies beyond 1e6 m");
      out.push_back(p);
    }
  });
}

}  // namespace

std::vector<Vec3> read_ply_vertices(std::string_view bytes, const std::filesystem::path& file, size_t max_vertices) {
  const Header header = read_header(bytes, file, max_vertices);
  return header.binary ? read_binary(header, bytes, file) : read_ascii(header, bytes, file);
}

}  // namespace graft::scene
