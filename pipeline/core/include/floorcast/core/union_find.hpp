#pragma once
// Disjoint sets over 0..n-1 (union by smaller root, path halving; Tarjan 1975). Storage is
// sized once for a capacity, so reset() and the operations allocate nothing: the particle
// filter clusters every update with it, map-tools labels regions with it. The smaller root
// wins a union, so a set's representative is its smallest member and results do not depend on
// the order of the unions.
#include <cstddef>
#include <vector>

namespace floorcast::core {

class UnionFind {
 public:
  explicit UnionFind(int capacity = 0) : parent_(std::size_t(capacity)) {}

  int capacity() const { return int(parent_.size()); }
  int size() const { return n_; }
  // n singletons; n <= capacity() (grows the storage otherwise: allocation outside hot loops).
  void reset(int n) {
    if (std::size_t(n) > parent_.size()) parent_.resize(std::size_t(n));
    n_ = n;
    for (int i = 0; i < n; ++i) parent_[std::size_t(i)] = i;
  }
  // Adds one singleton and returns its id (size() - 1 before the call).
  int add() {
    if (std::size_t(n_) == parent_.size()) parent_.resize(parent_.size() * 2 + 16);
    parent_[std::size_t(n_)] = n_;
    return n_++;
  }
  int find(int i) {
    while (parent_[std::size_t(i)] != i) {
      parent_[std::size_t(i)] = parent_[std::size_t(parent_[std::size_t(i)])];
      i = parent_[std::size_t(i)];
    }
    return i;
  }
  // Merges the sets of a and b; returns false when they were one set already.
  bool unite(int a, int b) {
    const int ra = find(a), rb = find(b);
    if (ra == rb) return false;
    if (ra < rb)
      parent_[std::size_t(rb)] = ra;
    else
      parent_[std::size_t(ra)] = rb;
    return true;
  }
  bool is_root(int i) const { return parent_[std::size_t(i)] == i; }

 private:
  std::vector<int> parent_;
  int n_ = 0;
};

}  // namespace floorcast::core
