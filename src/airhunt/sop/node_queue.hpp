#pragma once
/// @file
/// The work queue of the SOP local searches ("don't-look bits"): nodes whose neighbourhood may
/// still hold an improving move, first in first out, each node at most once.

#include <cstddef>
#include <vector>

namespace airhunt::sop {

class NodeQueue {
 public:
  /// Empties the queue and sizes it for nodes 0..n-1.
  void Reset(int n) {
    queued_.assign(static_cast<std::size_t>(n), 0);
    queue_.clear();
    head_ = 0;
  }
  /// Adds `v` unless it is already waiting.
  void Push(int v) {
    if (queued_[static_cast<std::size_t>(v)]) return;
    queued_[static_cast<std::size_t>(v)] = 1;
    queue_.push_back(v);
  }
  [[nodiscard]] bool Empty() const { return head_ >= queue_.size(); }
  /// The oldest waiting node (precondition: !Empty()).
  int Pop() {
    const int v = queue_[head_++];
    queued_[static_cast<std::size_t>(v)] = 0;
    // Drop the consumed prefix now and then, so the vector does not grow with the search.
    if (head_ > 4096 && head_ * 2 > queue_.size()) {
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    } else if (head_ >= queue_.size()) {
      queue_.clear();
      head_ = 0;
    }
    return v;
  }
  /// Forgets every waiting node.
  void Clear() {
    for (std::size_t q = head_; q < queue_.size(); ++q) queued_[static_cast<std::size_t>(queue_[q])] = 0;
    queue_.clear();
    head_ = 0;
  }

 private:
  std::vector<int> queue_;
  std::vector<char> queued_;
  std::size_t head_ = 0;
};

}  // namespace airhunt::sop
