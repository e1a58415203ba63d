// The free nodes of a successor table, ascending, as one bit per node (64 nodes a word) with
// the count of free nodes before each word: 0.19 bytes per node instead of 8 per free node,
// and a size known before the table is built (TableLayout). Iterated in order like the list
// it replaces; the k-th free node by a binary search over the words.
//
//   for (std::int64_t i : t.free_nodes()) ...;            // ascending
//   const FreeNodes& free = t.free_nodes();
//   #pragma omp parallel for
//   for (std::int64_t w = 0; w < free.words(); ++w) free.ForEachInWord(w, [&](std::int64_t i) {});
#pragma once

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <vector>

namespace frdp {

class FreeNodes {
 public:
  FreeNodes() = default;
  /// The nodes i < n with is_free(i).
  template <typename IsFree>
  FreeNodes(std::int64_t n, const IsFree& is_free)
      : bits_((n + 63) / 64, 0), before_(bits_.size() + 1, 0) {
#pragma omp parallel for schedule(static)
    for (std::int64_t w = 0; w < words(); ++w) {
      std::uint64_t b = 0;
      for (std::int64_t i = w * 64; i < std::min<std::int64_t>(n, w * 64 + 64); ++i)
        if (is_free(i)) b |= std::uint64_t{1} << (i - w * 64);
      bits_[w] = b;
    }
    for (std::int64_t w = 0; w < words(); ++w)
      before_[w + 1] = before_[w] + static_cast<std::int64_t>(__builtin_popcountll(bits_[w]));
  }

  std::int64_t size() const { return before_.empty() ? 0 : before_.back(); }
  bool empty() const { return size() == 0; }
  std::int64_t words() const { return static_cast<std::int64_t>(bits_.size()); }
  /// Bytes held: a word and a count per 64 nodes.
  double bytes() const { return 8.0 * double(bits_.size() + before_.size()); }
  bool contains(std::int64_t i) const { return (bits_[i >> 6] >> (i & 63)) & 1; }
  /// The same set of nodes.
  bool operator==(const FreeNodes& o) const = default;

  /// The k-th free node (0 ≤ k < size()).
  std::int64_t operator[](std::int64_t k) const {
    std::int64_t lo = 0, hi = words() - 1;  // the last word with before_ ≤ k
    while (lo < hi) {
      const std::int64_t mid = lo + (hi - lo + 1) / 2;
      if (before_[mid] <= k) {
        lo = mid;
      } else {
        hi = mid - 1;
      }
    }
    std::uint64_t b = bits_[lo];
    for (std::int64_t skip = k - before_[lo]; skip > 0; --skip) b &= b - 1;
    return lo * 64 + __builtin_ctzll(b);
  }

  /// fn(i) for the free nodes of word w, ascending.
  template <typename Fn>
  void ForEachInWord(std::int64_t w, const Fn& fn) const {
    for (std::uint64_t b = bits_[w]; b; b &= b - 1) fn(w * 64 + __builtin_ctzll(b));
  }
  /// fn(k, i) for the free nodes i of word w, ascending, k the rank of i among all free
  /// nodes (for arrays indexed by free node).
  template <typename Fn>
  void ForEachInWordRanked(std::int64_t w, const Fn& fn) const {
    std::int64_t k = before_[w];
    for (std::uint64_t b = bits_[w]; b; b &= b - 1) fn(k++, w * 64 + __builtin_ctzll(b));
  }

  class iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = std::int64_t;
    using difference_type = std::int64_t;
    using pointer = const std::int64_t*;
    using reference = std::int64_t;
    iterator() = default;
    std::int64_t operator*() const { return w_ * 64 + __builtin_ctzll(b_); }
    iterator& operator++() {
      b_ &= b_ - 1;
      Settle();
      return *this;
    }
    iterator operator++(int) {
      iterator it = *this;
      ++*this;
      return it;
    }
    bool operator==(const iterator& o) const { return w_ == o.w_ && b_ == o.b_; }
    bool operator!=(const iterator& o) const { return !(*this == o); }

   private:
    friend class FreeNodes;
    iterator(const FreeNodes* s, std::int64_t w, std::uint64_t b) : s_(s), w_(w), b_(b) {
      Settle();
    }
    void Settle() {  // to the next word with a free node, or the end (w_ = words, b_ = 0)
      while (b_ == 0 && ++w_ < s_->words()) b_ = s_->bits_[w_];
      if (b_ == 0) w_ = s_->words();
    }
    const FreeNodes* s_ = nullptr;
    std::int64_t w_ = 0;
    std::uint64_t b_ = 0;
  };
  iterator begin() const { return words() ? iterator(this, 0, bits_[0]) : end(); }
  iterator end() const { return iterator(this, words(), 0); }
  /// The iterator at the k-th free node (end() for k = size()).
  iterator at(std::int64_t k) const {
    if (k >= size()) return end();
    const std::int64_t i = (*this)[k];
    const std::int64_t w = i >> 6;
    return iterator(this, w, bits_[w] & (~std::uint64_t{0} << (i & 63)));
  }

 private:
  std::vector<std::uint64_t> bits_;
  std::vector<std::int64_t> before_;
};

}  // namespace frdp
