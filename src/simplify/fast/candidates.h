#pragma once
// Private to the fast engine: candidate collapses and their priority queue. An entry is
// keyed by its marginal cost (marginal_cost.h) when pushed; a candidate re-estimated
// since is bumped to a new version, which makes its older entries stale.
#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace specsimp::detail {

/// A candidate collapse: the estimated eigenvalue shifts of each placement.
struct Candidate {
  Index u = -1, v = -1;
  Eigen::MatrixXd delta;    ///< k x #placements: estimated lambda' - lambda
  std::vector<char> legal;  ///< per placement
  std::vector<double> geo;  ///< per placement: the geometric term of the key (0: none)
  std::vector<double> area;  ///< per placement: the change of the partition's area
  bool valid = false;       ///< some placement is legal and the edge exists
  bool corrected = false;   ///< shifts include the local correction (or it is off)
  unsigned version = 0;     ///< bumped at every re-estimate; older heap entries are stale
  unsigned stamp = 0;       ///< its ends' star stamps (summed) when it was estimated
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

/// The candidates of a partition, one per edge, and the min-heap of their entries
/// (ties broken by the edge, so the order is deterministic).
class CandidateQueue {
 public:
  void clear() {
    cands_.clear();
    index_.clear();
    heap_ = {};
  }
  /// The candidates by index; resize() and then at(i) fill them in bulk.
  Candidate& at(int index) { return cands_[static_cast<size_t>(index)]; }
  std::vector<Candidate>& all() { return cands_; }
  /// The index of edge (u, v)'s candidate, -1 when it has none.
  int find(Index u, Index v) const {
    const auto it = index_.find(key(u, v));
    return it == index_.end() ? -1 : it->second;
  }
  /// The index of edge (u, v)'s candidate, made (empty) when it has none.
  int find_or_add(Index u, Index v) {
    const auto [it, added] = index_.try_emplace(key(u, v), static_cast<int>(cands_.size()));
    if (added) cands_.push_back({});
    return it->second;
  }
  /// Records that candidate `index` (already in all()) is edge (u, v)'s.
  void name(Index u, Index v, int index) { index_.emplace(key(u, v), index); }

  void push(const HeapEntry& entry) { heap_.push(entry); }
  bool empty() const { return heap_.empty(); }
  const HeapEntry& top() const { return heap_.top(); }
  void pop() { heap_.pop(); }

 private:
  static uint64_t key(Index u, Index v) {
    return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
  }

  std::vector<Candidate> cands_;
  std::unordered_map<uint64_t, int> index_;
  std::priority_queue<HeapEntry, std::vector<HeapEntry>, std::greater<HeapEntry>> heap_;
};

}  // namespace specsimp::detail
