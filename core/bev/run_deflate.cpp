#include <algorithm>
#include <array>

#include "bev/detail/run_deflate.h"

namespace graft::bev::detail {
namespace {

constexpr std::uint64_t kAdlerModulus = 65521;
constexpr std::size_t kMaxMatch = 258, kMinMatch = 3;

// A Huffman code as deflate stores it: its bits reversed (the stream is
// filled from the least significant bit, codes from their most significant).
struct Code {
  std::uint32_t bits = 0;
  int length = 0;
};

constexpr std::uint32_t reversed(std::uint32_t code, int length) {
  std::uint32_t out = 0;
  for (int i = 0; i < length; ++i) out |= ((code >> i) & 1u) << (length - 1 - i);
  return out;
}

// RFC 1951 3.2.6: the fixed literal/length code.
constexpr Code fixed_code(int symbol) {
  if (symbol < 144) return {reversed(0x30 + symbol, 8), 8};
  if (symbol < 256) return {reversed(0x190 + symbol - 144, 9), 9};
  if (symbol < 280) return {reversed(symbol - 256, 7), 7};
  return {reversed(0xC0 + symbol - 280, 8), 8};
}

// For each match length 3..258: its length symbol's code, its extra bits, and
// the distance code for distance 1 (symbol 0, five zero bits), as one field.
struct MatchTable {
  std::array<Code, kMaxMatch + 1> match{};
  std::array<Code, 256> literal{};
  MatchTable() {
    for (int b = 0; b < 256; ++b) literal[b] = fixed_code(b);
    // RFC 1951 3.2.5: lengths 3-10 one symbol each, then groups of four
    // symbols with 1..5 extra bits; 258 has a symbol of its own.
    int symbol = 257;
    std::size_t base = 3;
    for (int extra = 0; extra <= 5; ++extra) {
      for (int i = 0; i < (extra == 0 ? 8 : 4); ++i, ++symbol) {
        for (std::size_t offset = 0; offset < (std::size_t{1} << extra); ++offset) {
          const std::size_t length = base + offset;
          if (length > kMaxMatch - 1) break;  // 258 is symbol 285, not 284 + 31
          const Code c = fixed_code(symbol);
          match[length] = {c.bits | static_cast<std::uint32_t>(offset) << c.length, c.length + extra + 5};
        }
        base += std::size_t{1} << extra;
      }
    }
    const Code c = fixed_code(285);
    match[kMaxMatch] = {c.bits, c.length + 5};
  }
};

const MatchTable& tables() {
  static const MatchTable table;
  return table;
}

}  // namespace

RunDeflater::RunDeflater(std::vector<std::uint8_t>& out) : out_(out) {
  out_.clear();
  out_.push_back(0x78);  // deflate, 32 KiB window
  out_.push_back(0x01);  // no dictionary; (0x78 << 8 | 0x01) is a multiple of 31
  put_bits(0b011, 3);    // the final block, fixed Huffman codes
}

void RunDeflater::put_bits(std::uint32_t bits, int count) {
  bit_buffer_ |= static_cast<std::uint64_t>(bits) << bit_count_;
  bit_count_ += count;
  while (bit_count_ >= 8) {
    out_.push_back(static_cast<std::uint8_t>(bit_buffer_));
    bit_buffer_ >>= 8;
    bit_count_ -= 8;
  }
}

void RunDeflater::literal(std::uint8_t byte) {
  const Code& c = tables().literal[byte];
  put_bits(c.bits, c.length);
}

void RunDeflater::run(std::uint8_t byte, std::size_t count) {
  // Adler-32 over `count` equal bytes at once: the low sum gains count*byte,
  // the high sum count*low + byte*count*(count+1)/2.
  adler_high_ = (adler_high_ + count % kAdlerModulus * adler_low_ +
                 byte * (count * (count + 1) / 2 % kAdlerModulus)) % kAdlerModulus;
  adler_low_ = (adler_low_ + count % kAdlerModulus * byte) % kAdlerModulus;

  literal(byte);
  std::size_t left = count - 1;
  const MatchTable& t = tables();
  while (left >= kMinMatch) {
    const std::size_t length = std::min(left, kMaxMatch);
    put_bits(t.match[length].bits, t.match[length].length);
    left -= length;
  }
  for (; left > 0; --left) literal(byte);
}

void RunDeflater::finish() {
  put_bits(0, 7);  // end of block: symbol 256, seven zero bits
  if (bit_count_ > 0) put_bits(0, 8 - bit_count_);
  const std::uint32_t adler = static_cast<std::uint32_t>(adler_high_ << 16 | adler_low_);
  for (int shift = 24; shift >= 0; shift -= 8) out_.push_back(static_cast<std::uint8_t>(adler >> shift));
}

}  // namespace graft::bev::detail
