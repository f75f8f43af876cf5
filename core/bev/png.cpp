#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "bev/detail/png.h"
#include "common/error.h"

namespace graft::bev::detail {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint8_t kFilterNone = 0, kFilterSub = 1;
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

int distance2(std::uint32_t a, std::uint32_t b) {
  int d = 0;
  for (int shift = 0; shift <= 16; shift += 8) {
    const int e = static_cast<int>((a >> shift) & 0xFF) - static_cast<int>((b >> shift) & 0xFF);
    d += e * e;
  }
  return d;
}

// Counts the colours; false when there are too many for a palette.
bool count_colours(const std::uint8_t* bgr, int width, int height, std::size_t stride, ColourTable& table) {
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* px = bgr + y * stride;
    std::uint32_t run_colour = rgb_at(px);
    std::uint32_t run = 0;
    for (int x = 0; x < width; ++x, px += 3) {
      const std::uint32_t c = rgb_at(px);
      if (c != run_colour) {  // flat fills: most pixels repeat their left neighbour
        if (!table.add(run_colour, run)) return false;
        run_colour = c;
        run = 0;
      }
      ++run;
    }
    if (!table.add(run_colour, run)) return false;
  }
  return true;
}

// Filter byte + one palette index per pixel for each row. A colour outside the
// palette takes whichever of its left and upper neighbours' indices is nearer
// in colour: a text edge pixel becomes the shade beside it.
void indexed_rows(const std::uint8_t* bgr, int width, int height, std::size_t stride, const ColourTable& table,
                  std::vector<std::uint8_t>& rows) {
  const std::size_t row_bytes = static_cast<std::size_t>(width) + 1;
  rows.resize(static_cast<std::size_t>(height) * row_bytes);
  std::uint32_t last = 0xFFFFFFFFu;
  std::uint16_t last_index = 0;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* px = bgr + y * stride;
    std::uint8_t* out = rows.data() + y * row_bytes;
    *out++ = kFilterNone;
    for (int x = 0; x < width; ++x, px += 3) {
      const std::uint32_t c = rgb_at(px);
      if (c != last) {
        last = c;
        last_index = table.index_of(c);
      }
      if (last_index != ColourTable::kNotInPalette) {
        out[x] = static_cast<std::uint8_t>(last_index);
        continue;
      }
      // On the first row or column the one neighbour there is stands for both.
      const std::uint8_t up_or_none = y > 0 ? out[x - static_cast<std::ptrdiff_t>(row_bytes)] : 0;
      const std::uint8_t left = x > 0 ? out[x - 1] : up_or_none;
      const std::uint8_t up = y > 0 ? up_or_none : left;
      out[x] = distance2(c, table.colour(left)) <= distance2(c, table.colour(up)) ? left : up;
    }
  }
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

}  // namespace

std::vector<std::uint8_t> encode_png(const std::uint8_t* bgr, int width, int height, std::size_t stride) {
  static ScratchPool pool;
  const Borrowed borrowed(pool);
  Scratch& scratch = *borrowed;
  ColourTable table;
  const bool indexed = count_colours(bgr, width, height, stride, table);
  std::vector<std::uint8_t> palette;
  if (indexed) {
    palette = table.choose_palette();
    indexed_rows(bgr, width, height, stride, table, scratch.rows);
  } else {
    rgb_rows(bgr, width, height, stride, scratch.rows);
  }
  deflate_rows(scratch);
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
