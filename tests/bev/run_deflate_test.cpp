// The run deflater's streams read back by zlib itself (uncompress checks the
// header, every Huffman code, and the Adler-32): every byte value (8- and
// 9-bit literal codes), every run length from 1 to 600 (each length symbol
// and its extra bits, the 258 cap, remainders of one and two), and a long
// random mix, each equal to the bytes it was given.
#include <gtest/gtest.h>
#include <zlib.h>

#include <random>

#include "bev/detail/run_deflate.h"

namespace {

using graft::bev::detail::RunDeflater;

std::vector<std::uint8_t> inflate_all(const std::vector<std::uint8_t>& stream, std::size_t size) {
  std::vector<std::uint8_t> out(size + 16);
  uLongf out_size = static_cast<uLongf>(out.size());
  const int status = uncompress(out.data(), &out_size, stream.data(), static_cast<uLong>(stream.size()));
  EXPECT_EQ(status, Z_OK) << "zlib refused the stream";
  out.resize(out_size);
  return out;
}

void expect_round_trip(const std::vector<std::pair<std::uint8_t, std::size_t>>& runs) {
  std::vector<std::uint8_t> stream, expected;
  RunDeflater deflater(stream);
  for (const auto& [byte, count] : runs) {
    deflater.run(byte, count);
    expected.insert(expected.end(), count, byte);
  }
  deflater.finish();
  EXPECT_EQ(inflate_all(stream, expected.size()), expected);
}

TEST(RunDeflate, EveryByteValueAsALiteral) {
  std::vector<std::pair<std::uint8_t, std::size_t>> runs;
  for (int b = 0; b < 256; ++b) runs.emplace_back(static_cast<std::uint8_t>(b), 1);
  expect_round_trip(runs);
}

TEST(RunDeflate, EveryRunLengthUpToSixHundred) {
  std::vector<std::pair<std::uint8_t, std::size_t>> runs;
  for (std::size_t n = 1; n <= 600; ++n) runs.emplace_back(static_cast<std::uint8_t>(n * 37), n);
  expect_round_trip(runs);
}

TEST(RunDeflate, ARandomMixOfRunsAsLongAsAnImage) {
  std::mt19937 rng(11);
  std::vector<std::pair<std::uint8_t, std::size_t>> runs;
  std::size_t total = 0;
  while (total < 2'000'000) {  // past 65521 many times over: the checksum's modulus
    const std::size_t n = rng() % 4 == 0 ? 1 + rng() % 5000 : 1 + rng() % 12;
    runs.emplace_back(static_cast<std::uint8_t>(rng()), n);
    total += n;
  }
  expect_round_trip(runs);
}

TEST(RunDeflate, AnEmptyStreamIsValid) { expect_round_trip({}); }

}  // namespace
