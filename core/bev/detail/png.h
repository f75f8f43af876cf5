// Internal to graft_bev: PNG encoding of a rendered view (the format is a few
// chunks around one zlib stream). A view of flat fills becomes an
// indexed-colour PNG: one byte per pixel instead of three, read once as runs
// of equal colours, and deflated from those runs (run_deflate.h), a row equal
// to the one above as a single run under the Up filter; no pass over the
// pixels after the first. That is what makes it several times cheaper than
// OpenCV's RGB encoder. The palette is the 256 most frequent colours, so
// fills, ink, background and arrow keep their exact values; the rare rest
// (edge pixels of anti-aliased text, under 1 % of a 30-object view) take the
// nearer of their left and upper neighbours. An image of more than 4,096
// colours is written as exact RGB (SUB filter, zlib's run-length strategy).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace graft::bev::detail {

// `bgr`: `height` rows of `width` 3-byte BGR pixels, `stride` bytes apart.
std::vector<std::uint8_t> encode_png(const std::uint8_t* bgr, int width, int height, std::size_t stride);

}  // namespace graft::bev::detail
