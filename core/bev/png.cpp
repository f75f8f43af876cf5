#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "bev/detail/png.h"
#include "bev/detail/run_deflate.h"
#include "common/error.h"

namespace graft::bev::detail {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint8_t kFilterNone = 0, kFilterSub = 1, kFilterUp = 2;
constexpr std::uint8_t kColourRgb = 2, kColourIndexed = 3;
constexpr int kMaxPalette = 256;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void put_chunk(std::vector<std::uint8_t>& out, const char type[4], const std::uint8_t* data, std::size_t size) {
  put_u32(out, static_cast<std::uint32_t>(size));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + type_at, static_cast<uInt>(size + 4));
  put_u32(out, static_cast<std::uint32_t>(crc));
}

// Pixel counts per colour (0xRRGGBB) by open addressing, then the palette:
// the 256 most frequent colours. In a rendered view those are the fills, the
// ink, the background and most anti-aliasing shades; the rest are a few
// thousand edge pixels of anti-aliased text.
class ColourTable {
 public:
  static constexpr std::size_t kMaxColours = 4096;
  static constexpr std::uint16_t kNotInPalette = 0xFFFF;

  // False once there are more than kMaxColours colours (a photo-like image).
  bool add(std::uint32_t rgb, std::uint32_t pixels) {
    std::size_t slot = find(rgb);
    if (keys_[slot] == kEmpty) {
      if (used_.size() == kMaxColours) return false;
      keys_[slot] = rgb;
      used_.push_back(slot);
    }
    counts_[slot] += pixels;
    return true;
  }

  // Empties the table for the next image, touching only the slots in use.
  void clear() {
    for (const std::size_t slot : used_) {
      keys_[slot] = kEmpty;
      counts_[slot] = 0;
      index_[slot] = kNotInPalette;
    }
    used_.clear();
    palette_.clear();
  }

  // Picks the palette; returns its RGB triples for the PLTE chunk.
  std::vector<std::uint8_t> choose_palette() {
    std::vector<std::size_t> order = used_;
    const std::size_t n = std::min<std::size_t>(order.size(), kMaxPalette);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(),
                      [&](std::size_t a, std::size_t b) {
                        return counts_[a] != counts_[b] ? counts_[a] > counts_[b] : keys_[a] < keys_[b];
                      });
    std::vector<std::uint8_t> entries;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t c = keys_[order[i]];
      index_[order[i]] = static_cast<std::uint16_t>(i);
      palette_.push_back(c);
      entries.insert(entries.end(), {static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8),
                                     static_cast<std::uint8_t>(c)});
    }
    return entries;
  }

  std::uint16_t index_of(std::uint32_t rgb) const { return index_[find(rgb)]; }
  std::uint32_t colour(std::uint8_t index) const { return palette_[index]; }

 private:
  static constexpr int kBits = 13;  // 8192 slots for at most 4096 colours
  static constexpr std::size_t kSlots = std::size_t{1} << kBits;
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;  // no 24-bit colour

  std::size_t find(std::uint32_t rgb) const {
    std::size_t slot = (rgb * 2654435761u) >> (32 - kBits);
    while (keys_[slot] != kEmpty && keys_[slot] != rgb) slot = (slot + 1) & (kSlots - 1);
    return slot;
  }

  std::vector<std::uint32_t> keys_ = std::vector<std::uint32_t>(kSlots, kEmpty);
  std::vector<std::uint32_t> counts_ = std::vector<std::uint32_t>(kSlots, 0);
  std::vector<std::uint16_t> index_ = std::vector<std::uint16_t>(kSlots, kNotInPalette);
  std::vector<std::size_t> used_;
  std::vector<std::uint32_t> palette_;
};

std::uint32_t rgb_at(const std::uint8_t* bgr) {
  return (std::uint32_t{bgr[2]} << 16) | (std::uint32_t{bgr[1]} << 8) | bgr[0];
}

// The same colour read as one 4-byte load, which on a little-endian machine
// holds B, G, R in its low three bytes: exactly rgb_at's value. Reads one byte
// past the pixel, so never for an image's last pixel.
std::uint32_t rgb_at_fast(const std::uint8_t* bgr) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::uint32_t v;
  std::memcpy(&v, bgr, sizeof v);
  return v & 0xFFFFFFu;
#else
  return rgb_at(bgr);
#endif
}

// Bytes a[0..5] == b[0..5], by two 8-byte loads (both must have 8 bytes readable).
bool same_six_bytes(const std::uint8_t* a, const std::uint8_t* b) {
  std::uint64_t u, v;
  std::memcpy(&u, a, sizeof u);
  std::memcpy(&v, b, sizeof v);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  return ((u ^ v) & 0xFFFFFFFFFFFFull) == 0;
#else
  return ((u ^ v) >> 16) == 0;
#endif
}

int distance2(std::uint32_t a, std::uint32_t b) {
  int d = 0;
  for (int shift = 0; shift <= 16; shift += 8) {
    const int e = static_cast<int>((a >> shift) & 0xFF) - static_cast<int>((b >> shift) & 0xFF);
    d += e * e;
  }
  return d;
}

struct Run {
  std::uint32_t value;  // a colour (0xRRGGBB), or a palette index
  std::uint32_t length;
};

// Each row as runs of equal colours (flat fills: most pixels repeat their
// left neighbour), counted into the table; false when there are too many
// colours for a palette. row_starts[y] is row y's first run.
bool colour_runs(const std::uint8_t* bgr, int width, int height, std::size_t stride, ColourTable& table,
                 std::vector<Run>& runs, std::vector<std::size_t>& row_starts) {
  runs.clear();
  row_starts.clear();
  for (int y = 0; y < height; ++y) {
    row_starts.push_back(runs.size());
    const std::uint8_t* px = bgr + y * stride;
    const bool last_row = y == height - 1;
    std::uint32_t colour = rgb_at(px);
    std::uint32_t start = 0;
    for (int x = 1; x < width; ++x) {
      const std::uint8_t* p = px + 3 * x;
      // Two pixels at a time inside a run: pixel x - 1 is the run's colour,
      // so six equal bytes at p - 3 and p put x and x + 1 in the run too.
      while (x + 3 < width && same_six_bytes(p - 3, p)) {
        x += 2;
        p += 6;
      }
      const std::uint32_t c = last_row && x == width - 1 ? rgb_at(p) : rgb_at_fast(p);
      if (c == colour) continue;
      runs.push_back({colour, static_cast<std::uint32_t>(x) - start});
      if (!table.add(colour, static_cast<std::uint32_t>(x) - start)) return false;
      colour = c;
      start = static_cast<std::uint32_t>(x);
    }
    runs.push_back({colour, static_cast<std::uint32_t>(width) - start});
    if (!table.add(colour, static_cast<std::uint32_t>(width) - start)) return false;
  }
  row_starts.push_back(runs.size());
  return true;
}

// Palette indices for one row's colour runs, as runs again, into `indices`
// (the row's pixels) and `out`. A colour outside the palette takes whichever
// of its left and upper neighbours' indices is nearer in colour, so a text
// edge pixel becomes the shade beside it; `above` is the previous row's
// indices (null on the first row, where the one neighbour stands for both).
void index_runs(const Run* begin, const Run* end, const ColourTable& table, const std::uint8_t* above,
                std::uint8_t* indices, std::vector<Run>& out) {
  out.clear();
  auto append = [&out](std::uint32_t index, std::uint32_t length) {
    if (!out.empty() && out.back().value == index) {
      out.back().length += length;
    } else {
      out.push_back({index, length});
    }
  };
  std::uint32_t x = 0;
  for (const Run* run = begin; run != end; x += run->length, ++run) {
    const std::uint16_t index = table.index_of(run->value);
    if (index != ColourTable::kNotInPalette) {
      std::memset(indices + x, index, run->length);
      append(index, run->length);
      continue;
    }
    for (std::uint32_t i = x; i < x + run->length; ++i) {
      const std::uint8_t up_or_none = above ? above[i] : 0;
      const std::uint8_t left = i > 0 ? indices[i - 1] : up_or_none;
      const std::uint8_t up = above ? up_or_none : left;
      indices[i] = distance2(run->value, table.colour(left)) <= distance2(run->value, table.colour(up)) ? left : up;
      append(indices[i], 1);
    }
  }
}

bool same_runs(const std::vector<Run>& a, const std::vector<Run>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const Run& p, const Run& q) {
           return p.value == q.value && p.length == q.length;
         });
}

// Filter byte + RGB with the SUB filter (each byte minus the one 3 to its left).
void rgb_rows(const std::uint8_t* bgr, int width, int height, std::size_t stride, std::vector<std::uint8_t>& rows) {
  rows.resize(static_cast<std::size_t>(height) * (3 * width + 1));
  std::uint8_t* out = rows.data();
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* px = bgr + y * stride;
    *out++ = kFilterSub;
    std::uint8_t left[3] = {0, 0, 0};
    for (int x = 0; x < width; ++x, px += 3) {
      const std::uint8_t rgb[3] = {px[2], px[1], px[0]};
      for (int k = 0; k < 3; ++k) {
        *out++ = static_cast<std::uint8_t>(rgb[k] - left[k]);
        left[k] = rgb[k];
      }
    }
  }
}

// Buffers and deflate state kept between images: allocated anew each time,
// their half megabyte went back to the kernel and was faulted in again page by
// page, which cost more than the encoding. Pooled rather than per thread, so
// memory does not grow with the worker threads that ever encoded one.
struct Scratch {
  ColourTable table;
  std::vector<Run> runs, row_runs, above_runs;
  std::vector<std::size_t> row_starts;
  std::vector<std::uint8_t> indices, above_indices;
  std::vector<std::uint8_t> rows;
  std::vector<std::uint8_t> deflated;
  z_stream z{};
  bool z_ready = false;
  Scratch() = default;
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    if (z_ready) deflateEnd(&z);
  }
};

class ScratchPool {
 public:
  // Encoding is CPU-bound, so more images at once than there are cores only
  // happen in bursts; the buffers of a burst are freed, not kept.
  static constexpr std::size_t kKept = 4;

  std::unique_ptr<Scratch> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<Scratch>();
    std::unique_ptr<Scratch> scratch = std::move(free_.back());
    free_.pop_back();
    return scratch;
  }
  void give_back(std::unique_ptr<Scratch> scratch) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.size() < kKept) free_.push_back(std::move(scratch));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<Scratch>> free_;
};

// One Scratch for the length of one encoding.
class Borrowed {
 public:
  explicit Borrowed(ScratchPool& pool) : pool_(pool), scratch_(pool.take()) {}
  ~Borrowed() { pool_.give_back(std::move(scratch_)); }
  Borrowed(const Borrowed&) = delete;
  Borrowed& operator=(const Borrowed&) = delete;
  Scratch& operator*() const { return *scratch_; }

 private:
  ScratchPool& pool_;
  std::unique_ptr<Scratch> scratch_;
};

// One zlib stream into scratch.deflated: fastest level with run-length
// matching, which suits rows of repeated bytes and costs a fraction of a
// general match search.
void deflate_rows(Scratch& scratch) {
  z_stream& z = scratch.z;
  const int ready = scratch.z_ready ? deflateReset(&z) : deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_RLE);
  if (ready != Z_OK) throw Error(ErrorKind::Internal, "PNG encoding of the BEV failed: no deflate stream");
  scratch.z_ready = true;
  scratch.deflated.resize(deflateBound(&z, static_cast<uLong>(scratch.rows.size())));
  z.next_in = scratch.rows.data();
  z.avail_in = static_cast<uInt>(scratch.rows.size());
  z.next_out = scratch.deflated.data();
  z.avail_out = static_cast<uInt>(scratch.deflated.size());
  const int status = deflate(&z, Z_FINISH);
  scratch.deflated.resize(z.total_out);
  if (status != Z_STREAM_END) throw Error(ErrorKind::Internal, "PNG encoding of the BEV failed: deflate");
}

// The indexed image's zlib stream, row by row from its runs: a row equal to
// the one above is written with the Up filter (one run of zeros), any other
// unfiltered.
void deflate_indexed(Scratch& scratch, int width, int height) {
  scratch.indices.assign(static_cast<std::size_t>(width), 0);
  scratch.above_indices.assign(static_cast<std::size_t>(width), 0);
  scratch.above_runs.clear();
  RunDeflater deflater(scratch.deflated);
  for (int y = 0; y < height; ++y) {
    const Run* runs = scratch.runs.data();
    index_runs(runs + scratch.row_starts[y], runs + scratch.row_starts[y + 1], scratch.table,
               y > 0 ? scratch.above_indices.data() : nullptr, scratch.indices.data(), scratch.row_runs);
    if (y > 0 && same_runs(scratch.row_runs, scratch.above_runs)) {
      deflater.run(kFilterUp, 1);
      deflater.run(0, static_cast<std::size_t>(width));
    } else {
      deflater.run(kFilterNone, 1);
      for (const Run& run : scratch.row_runs) deflater.run(static_cast<std::uint8_t>(run.value), run.length);
    }
    std::swap(scratch.indices, scratch.above_indices);
    std::swap(scratch.row_runs, scratch.above_runs);
  }
  deflater.finish();
}

}  // namespace

std::vector<std::uint8_t> encode_png(const std::uint8_t* bgr, int width, int height, std::size_t stride) {
  static ScratchPool pool;
  const Borrowed borrowed(pool);
  Scratch& scratch = *borrowed;
  scratch.table.clear();
  const bool indexed = colour_runs(bgr, width, height, stride, scratch.table, scratch.runs, scratch.row_starts);
  std::vector<std::uint8_t> palette;
  if (indexed) {
    palette = scratch.table.choose_palette();
    deflate_indexed(scratch, width, height);
  } else {
    rgb_rows(bgr, width, height, stride, scratch.rows);
    deflate_rows(scratch);
  }
  const std::vector<std::uint8_t>& data = scratch.deflated;
  std::vector<std::uint8_t> png(kSignature, kSignature + sizeof kSignature);
  png.reserve(data.size() + palette.size() + 64);
  std::vector<std::uint8_t> header;
  put_u32(header, static_cast<std::uint32_t>(width));
  put_u32(header, static_cast<std::uint32_t>(height));
  // bit depth 8; colour type; compression, filter method and interlace 0
  header.insert(header.end(), {8, indexed ? kColourIndexed : kColourRgb, 0, 0, 0});
  put_chunk(png, "IHDR", header.data(), header.size());
  if (indexed) put_chunk(png, "PLTE", palette.data(), palette.size());
  put_chunk(png, "IDAT", data.data(), data.size());
  put_chunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace graft::bev::detail
