// Implicit sharing: copies hold the very same elements until one is written,
// a write detaches and leaves the other unchanged, and a chunked sequence
// appends without copying its old blocks and keeps few blocks however it grows.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <thread>

#include "common/implicit_sharing.h"

namespace {

using graft::ChunkedSequence;
using graft::SharedMap;
using graft::SharedVector;

TEST(SharedVector, CopiesShareUntilOneIsWritten) {
  SharedVector<std::string> original = {"a", "b", "c"};
  const SharedVector<std::string> copy = original;
  EXPECT_EQ(copy.data(), original.get().data());
  EXPECT_TRUE(copy.shares_storage_with(original));

  original[1] = "changed";  // detaches the written one
  EXPECT_FALSE(copy.shares_storage_with(original));
  EXPECT_EQ(copy[1], "b");
  EXPECT_EQ(original[1], "changed");
  EXPECT_EQ(copy.size(), 3u);
}

TEST(SharedVector, ASoleHolderWritesInPlace) {
  SharedVector<int> v = {1, 2, 3};
  const int* before = v.get().data();
  v[0] = 7;
  EXPECT_EQ(v.get().data(), before);
  {
    const SharedVector<int> copy = v;  // shared, then released
  }
  v[1] = 8;
  EXPECT_EQ(v.get().data(), before);
  EXPECT_EQ(v.get(), (std::vector<int>{7, 8, 3}));
}

TEST(SharedVector, ReadsOfAConstCopyNeverDetach) {
  SharedVector<int> v = {1, 2, 3};
  const SharedVector<int> copy = v;
  const SharedVector<int>& reader = v;
  int sum = 0;
  for (int x : reader) sum += x;
  EXPECT_EQ(sum + reader[0] + reader.back(), 10);
  EXPECT_TRUE(copy.shares_storage_with(v));
}

TEST(SharedMap, WritesDetachLikeTheVector) {
  SharedMap<std::map<std::string, int>> counts;
  counts["cup"] = 4;
  const auto copy = counts;
  EXPECT_TRUE(copy.shares_storage_with(counts));
  counts["cup"] = 5;
  EXPECT_EQ(copy.at("cup"), 4);
  EXPECT_EQ(counts.at("cup"), 5);
  EXPECT_EQ(copy.count("plate"), 0u);
  EXPECT_TRUE(copy.find("plate") == copy.end());
}

TEST(ChunkedSequence, AppendingToACopyKeepsTheOldBlocksAndLeavesTheOriginal) {
  ChunkedSequence<int> base;
  for (int i = 0; i < 10000; ++i) base.push_back(i);
  ASSERT_EQ(base.chunk_count(), 1u);  // grown in place while it alone held its block
  const int* block = base.chunk(0).data();

  ChunkedSequence<int> next = base;
  std::vector<int> more;
  for (int i = 10000; i < 10100; ++i) more.push_back(i);
  next.append(more);
  ASSERT_EQ(next.size(), 10100u);
  EXPECT_EQ(next.chunk(0).data(), block);  // the same 10,000 elements, not a copy
  EXPECT_EQ(base.size(), 10000u);
  EXPECT_EQ(base.chunk_count(), 1u);
  for (size_t i = 0; i < next.size(); ++i) ASSERT_EQ(next[i], static_cast<int>(i));
  EXPECT_EQ(next.back(), 10099);
  EXPECT_EQ(base.back(), 9999);
}

TEST(ChunkedSequence, OneElementAppendsToSharedVersionsKeepTheBlockCountLogarithmic) {
  // 30 fps streaming: every version is a copy of the last plus one frame.
  std::vector<ChunkedSequence<int>> alive;  // older versions still being read
  ChunkedSequence<int> current;
  size_t most_blocks = 0;
  for (int i = 0; i < 10000; ++i) {
    ChunkedSequence<int> next = current;
    next.push_back(i);
    alive.push_back(current);
    if (alive.size() > 8) alive.erase(alive.begin());
    current = std::move(next);
    most_blocks = std::max(most_blocks, current.chunk_count());
    // Every block at least twice the next: a binary counter.
    for (size_t c = 1; c < current.chunk_count(); ++c) {
      ASSERT_GE(current.chunk(c - 1).size(), 2 * current.chunk(c).size()) << i;
    }
  }
  EXPECT_LE(most_blocks, static_cast<size_t>(std::log2(10000.0)) + 1);
  EXPECT_EQ(current.to_vector().size(), 10000u);
  for (size_t i = 0; i < current.size(); ++i) ASSERT_EQ(current[i], static_cast<int>(i));
  for (const auto& old : alive) {  // the versions kept are untouched by the later appends
    for (size_t i = 0; i < old.size(); ++i) ASSERT_EQ(old[i], static_cast<int>(i));
  }
}

TEST(ChunkedSequence, IteratesInOrderAcrossBlocksAndSearchesAsRandomAccess) {
  ChunkedSequence<int> s;
  for (int round = 0; round < 5; ++round) {
    const ChunkedSequence<int> keep = s;  // forces a new block per round
    s.append({round * 10, round * 10 + 2, round * 10 + 4});
  }
  ASSERT_GT(s.chunk_count(), 1u);
  std::vector<int> walked(s.begin(), s.end());
  EXPECT_EQ(walked, s.to_vector());
  EXPECT_EQ(walked.size(), 15u);
  EXPECT_TRUE(std::is_sorted(walked.begin(), walked.end()));
  EXPECT_EQ(*std::lower_bound(s.begin(), s.end(), 31), 32);
  EXPECT_EQ(s.end() - s.begin(), 15);
  EXPECT_THROW(s.at(15), std::out_of_range);
}

TEST(ChunkedSequence, WritingAnElementDetachesOnlyItsBlock) {
  ChunkedSequence<int> s;
  for (int i = 0; i < 8; ++i) s.push_back(i);
  ChunkedSequence<int> copy = s;
  copy.append({8, 9});
  ASSERT_EQ(copy.chunk_count(), 2u);
  const int* old_block = s.chunk(0).data();
  copy[9] = 90;  // in the block only the copy holds
  EXPECT_EQ(copy.chunk(0).data(), old_block);
  copy[0] = 100;  // in the shared block: copied first
  EXPECT_NE(copy.chunk(0).data(), old_block);
  EXPECT_EQ(s[0], 0);
  EXPECT_EQ(copy[0], 100);
  EXPECT_EQ(copy[9], 90);
}

TEST(ChunkedSequence, VersionsBuiltOnOtherThreadsLeaveTheSharedBaseIntact) {
  ChunkedSequence<int> base;
  for (int i = 0; i < 1000; ++i) base.push_back(i);
  const ChunkedSequence<int>& shared = base;
  std::vector<std::thread> threads;
  std::vector<long> sums(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 200; ++round) {
        ChunkedSequence<int> mine = shared;
        mine.push_back(-1);
        mine[0] = t;
        sums[t] += mine[0] + mine[999];
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(sums[t], 200L * (t + 999));
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(base[i], i);
}

}  // namespace
