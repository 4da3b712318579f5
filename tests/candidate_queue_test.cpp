// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's candidate queue (src/simplify/fast/candidates.h): its edge index
// against std::unordered_map, and its heap, which drops stale entries once they pile
// up, against a plain priority queue that keeps them: the current entries must pop in
// the same order.
#include <gtest/gtest.h>

#include <functional>
#include <queue>
#include <random>
#include <unordered_map>
#include <vector>

#include "../src/simplify/fast/candidates.h"

using namespace specsimp;
using specsimp::detail::CandidateQueue;
using specsimp::detail::EdgeIndex;
using specsimp::detail::HeapEntry;

namespace {

uint64_t edge_key(Index u, Index v) {
  return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
}

}  // namespace

TEST(EdgeIndex, AgreesWithUnorderedMapThroughGrowthAndClear) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<Index> vertex(0, 20000);
  EdgeIndex index;
  for (int round = 0; round < 2; ++round) {
    std::unordered_map<uint64_t, int> reference;
    for (int i = 0; i < 30000; ++i) {
      const Index u = vertex(rng), v = vertex(rng);
      if (u == v) continue;
      const uint64_t key = edge_key(u, v);
      const auto [value, added] = index.try_emplace(key, i);
      const auto [it, ref_added] = reference.try_emplace(key, i);
      ASSERT_EQ(added, ref_added);
      ASSERT_EQ(value, it->second);
    }
    for (const auto& [key, value] : reference) ASSERT_EQ(index.find(key), value);
    for (int i = 0; i < 1000; ++i) {  // keys not added
      const uint64_t key = edge_key(vertex(rng) + 30000, vertex(rng) + 60000);
      ASSERT_EQ(index.find(key), -1);
    }
    index.clear();
    for (const auto& [key, value] : reference) ASSERT_EQ(index.find(key), -1);
  }
}

TEST(CandidateQueue, DroppingStaleEntriesKeepsThePopOrder) {
  // A partition's life in miniature: candidates are re-estimated (new version, new key)
  // far more often than popped, some become invalid, popped ones are re-keyed and pushed
  // back. Keys repeat (ties broken by the edge).
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, 199);
  std::uniform_int_distribution<int> key_of(0, 50);
  CandidateQueue queue;
  std::priority_queue<HeapEntry, std::vector<HeapEntry>, std::greater<HeapEntry>> reference;
  for (Index u = 0; u < 200; ++u) queue.find_or_add(u, u + 1);
  auto push = [&](int index, double key) {
    auto& c = queue.at(index);
    const HeapEntry entry{key, c.u, c.v, index, c.version};
    queue.push(entry);
    reference.push(entry);
  };
  for (int i = 0; i < 200; ++i) {
    auto& c = queue.at(i);
    c.u = i;
    c.v = i + 1;
    c.valid = true;
    push(i, key_of(rng));
  }
  auto current = [&](const HeapEntry& e) {
    const auto& c = queue.at(e.index);
    return c.valid && c.version == e.version;
  };
  size_t largest = 0;
  int popped = 0;
  for (int step = 0; step < 20000; ++step) {
    const int r = pick(rng);
    if (r < 150) {  // re-estimated
      auto& c = queue.at(pick(rng));
      ++c.version;
      c.valid = r % 7 != 0;
      if (c.valid) push(static_cast<int>(&c - &queue.at(0)), key_of(rng));
      continue;
    }
    // Pop the next current entry from both.
    while (!queue.empty() && !current(queue.top())) queue.pop();
    while (!reference.empty() && !current(reference.top())) reference.pop();
    ASSERT_EQ(queue.empty(), reference.empty());
    if (queue.empty()) continue;
    const HeapEntry a = queue.top(), b = reference.top();
    ASSERT_EQ(a.index, b.index);
    ASSERT_EQ(a.version, b.version);
    ASSERT_EQ(a.key, b.key);
    queue.pop();
    reference.pop();
    ++popped;
    if (r % 2 == 0)
      push(a.index, a.key + key_of(rng));  // re-keyed and pushed back
    else
      queue.at(a.index).valid = false;  // committed
    largest = std::max(largest, reference.size());
  }
  EXPECT_GT(popped, 1000);
  // The reference grew well past the point where the queue drops stale entries.
  EXPECT_GT(largest, 3 * 200 + 1024);
}
