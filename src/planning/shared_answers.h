// Owns answers that the threads of one solve share (whether a motion is valid, whether a holder
// holds at a pose): looked up and stored under one lock, so that what one thread checked the
// others do not check again. Which of two answers for one key is kept is the caller's rule.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <unordered_map>

#include "core/seeds.h"

namespace nr {

// Keys are arrays of doubles compared exactly: the same motion or state asked again, not a
// nearby one.
template <typename Key>
struct ExactKeyHash {
  size_t operator()(const Key& key) const {
    size_t h = 0;
    for (double v : key) h = h * kFoldMultiplier ^ std::hash<double>()(v);
    return h;
  }
};

// `Replaces(kept, later)`: whether a later answer replaces the one kept for its key (the first
// answer stored is kept otherwise).
template <typename K, typename A, typename Replaces>
class SharedAnswers {
 public:
  using Key = K;
  using Answer = A;
  // False when the key was never answered.
  bool find(const Key& key, Answer* out) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = answers_.find(key);
    if (it == answers_.end()) return false;
    *out = it->second;
    return true;
  }
  void store(const Key& key, const Answer& answer) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto [it, fresh] = answers_.emplace(key, answer);
    if (!fresh && Replaces()(it->second, answer)) it->second = answer;
  }

 private:
  mutable std::mutex mutex_;
  std::unordered_map<Key, Answer, ExactKeyHash<Key>> answers_;
};

}  // namespace nr
