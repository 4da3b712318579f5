// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine: candidate collapses and their priority queue. An entry is
// keyed by its marginal cost (marginal_cost.h) when pushed; a candidate re-estimated
// since is bumped to a new version, which makes its older entries stale.
#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <tuple>
#include <vector>

namespace specsimp::detail {

/// A candidate collapse: the estimated eigenvalue shifts of each placement.
struct Candidate {
  Index u = -1, v = -1;
  Eigen::MatrixXd delta;    ///< k x #placements: estimated lambda' - lambda
  std::vector<char> legal;  ///< per placement
  std::vector<double> geo;  ///< per placement: the geometric term of the key (0: none)
  std::vector<double> area;  ///< per placement: the change of the partition's area
  /// The optimal placement (the last column when FastPiece::optimal_ is on): where the
  /// merged vertex goes and the alpha its rows interpolate with.
  Eigen::Vector3d opt_pos = Eigen::Vector3d::Zero();
  double opt_alpha = 0.5;
  bool valid = false;       ///< some placement is legal and the edge exists
  bool corrected = false;   ///< shifts include the local correction (or it is off)
  unsigned version = 0;     ///< bumped at every re-estimate; older heap entries are stale
  /// Its ends' (u, v) star stamps when it was estimated, and how many changes of each
  /// end's star the estimate stands: none at an ordinary end, a share of the faces at a
  /// high-valence one (FastPiece::star_slack()).
  std::array<unsigned, 2> stamp{{0u, 0u}};
  std::array<unsigned, 2> slack{{0u, 0u}};
};

struct HeapEntry {
  double key;
  Index u, v;
  int index;
  unsigned version;
  bool operator>(const HeapEntry& o) const {
    return std::tie(key, u, v) > std::tie(o.key, o.u, o.v);
  }
};

/// Edge keys to candidate indices: open addressing with linear probing, which the
/// queue's lookups (a few dozen per commit) find faster than std::unordered_map's nodes. Keys
/// are only added until clear(), which keeps the table's room.
class EdgeIndex {
 public:
  void clear() {
    std::fill(keys_.begin(), keys_.end(), kEmpty);
    size_ = 0;
  }
  /// The value of `key`, -1 when it has none.
  int find(uint64_t key) const {
    if (keys_.empty()) return -1;
    for (size_t i = home(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kEmpty) return -1;
    }
  }
  /// The value of `key`, set to `value` first when it has none; and whether it was set.
  std::pair<int, bool> try_emplace(uint64_t key, int value) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    for (size_t i = home(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return {values_[i], false};
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        values_[i] = value;
        ++size_;
        return {value, true};
      }
    }
  }

 private:
  /// No edge has this key (it would join vertex 2^32 - 1 to itself).
  static constexpr uint64_t kEmpty = ~uint64_t{0};

  size_t home(uint64_t key) const {
    return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask_;
  }
  void grow() {
    std::vector<uint64_t> keys(std::max<size_t>(64, 2 * keys_.size()), kEmpty);
    std::vector<int> values(keys.size());
    keys.swap(keys_);
    values.swap(values_);
    mask_ = keys_.size() - 1;
    shift_ = 64;
    for (size_t n = keys_.size(); n > 1; n >>= 1) --shift_;
    size_ = 0;
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != kEmpty) try_emplace(keys[i], values[i]);
  }

  std::vector<uint64_t> keys_;  ///< a power of two of slots, kEmpty where free
  std::vector<int> values_;
  size_t size_ = 0;
  size_t mask_ = 0;
  int shift_ = 64;  ///< 64 - log2(#slots): home() takes the hash's top bits
};

/// The candidates of a partition, one per edge, and the min-heap of their entries
/// (ties broken by the edge, so the order is deterministic).
class CandidateQueue {
 public:
  void clear() {
    cands_.clear();
    index_.clear();
    heap_.clear();
  }
  /// The candidates by index; resize() and then at(i) fill them in bulk.
  Candidate& at(int index) { return cands_[static_cast<size_t>(index)]; }
  std::vector<Candidate>& all() { return cands_; }
  /// The index of edge (u, v)'s candidate, -1 when it has none.
  int find(Index u, Index v) const { return index_.find(key(u, v)); }
  /// The index of edge (u, v)'s candidate, made (empty) when it has none.
  int find_or_add(Index u, Index v) {
    const auto [index, added] = index_.try_emplace(key(u, v), static_cast<int>(cands_.size()));
    if (added) cands_.push_back({});
    return index;
  }
  /// Records that candidate `index` (already in all()) is edge (u, v)'s.
  void name(Index u, Index v, int index) { index_.try_emplace(key(u, v), index); }

  /// Pushes an entry; drops the stale entries first when they outnumber the current ones
  /// by far (a current entry's version is its candidate's, and the candidate is valid):
  /// the heap pops the current entries in the same order with them or without.
  void push(const HeapEntry& entry) {
    if (heap_.size() > kStaleFactor * cands_.size() + kMinStale) drop_stale();
    heap_.push_back(entry);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<HeapEntry>());
  }
  bool empty() const { return heap_.empty(); }
  const HeapEntry& top() const { return heap_.front(); }
  void pop() {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<HeapEntry>());
    heap_.pop_back();
  }

 private:
  /// drop_stale() once the heap holds more than this many entries per candidate (and
  /// kMinStale more).
  static constexpr size_t kStaleFactor = 3, kMinStale = 1024;
  void drop_stale() {
    const auto stale = [&](const HeapEntry& e) {
      const Candidate& c = cands_[static_cast<size_t>(e.index)];
      return !c.valid || c.version != e.version;
    };
    heap_.erase(std::remove_if(heap_.begin(), heap_.end(), stale), heap_.end());
    std::make_heap(heap_.begin(), heap_.end(), std::greater<HeapEntry>());
  }

  static uint64_t key(Index u, Index v) {
    return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
  }

  std::vector<Candidate> cands_;
  EdgeIndex index_;
  std::vector<HeapEntry> heap_;  ///< a min-heap (std::push_heap with std::greater)
};

}  // namespace specsimp::detail
