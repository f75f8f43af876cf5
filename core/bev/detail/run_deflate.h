// Internal to graft_bev: a zlib stream (RFC 1950 around RFC 1951) written
// from runs of equal bytes, for images of flat fills whose rows are already
// known as runs. Each run is one literal and distance-1 copies of it, coded
// with deflate's fixed Huffman table, and the Adler-32 checksum is advanced a
// whole run at a time, so the cost is per run, not per byte. zlib's own
// run-length strategy finds the same matches but reads every byte to do it
// and builds Huffman tables; on a rendered view this is several times fewer
// instructions for a stream about a fifth larger.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace graft::bev::detail {

class RunDeflater {
 public:
  // Starts a stream in `out` (cleared; its capacity is reused).
  explicit RunDeflater(std::vector<std::uint8_t>& out);
  // `count` copies of `byte` (count >= 1).
  void run(std::uint8_t byte, std::size_t count);
  // Ends the block and appends the checksum; the stream is then complete.
  void finish();

 private:
  void put_bits(std::uint32_t bits, int count);
  void literal(std::uint8_t byte);

  std::vector<std::uint8_t>& out_;
  std::uint64_t bit_buffer_ = 0;
  int bit_count_ = 0;
  std::uint64_t adler_low_ = 1, adler_high_ = 0;  // Adler-32's two sums
};

}  // namespace graft::bev::detail
