// key_table.h -- an open-addressing map from 64-bit keys to ids, for the lccp segmenter's
// voxel grids: reset once per use, then inserts and look-ups in O(1) expected time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace primgrasp::lccp {

constexpr std::uint64_t kNoKey = ~std::uint64_t{0};  // not a key: marks an empty slot

class KeyTable {
 public:
  // Empties the table, sized for up to `capacity` keys.
  void reset(std::size_t capacity) {
    std::size_t size = 16;
    shift_ = 60;
    while (size < 2 * capacity) {
      size *= 2;
      --shift_;
    }
    keys_.assign(size, kNoKey);
    ids_.resize(size);
    mask_ = size - 1;
  }
  // The id of `key` (not kNoKey), inserting `id` when absent.
  int insert(std::uint64_t key, int id) {
    std::size_t h = slot(key);
    while (keys_[h] != kNoKey && keys_[h] != key) h = (h + 1) & mask_;
    if (keys_[h] == kNoKey) {
      keys_[h] = key;
      ids_[h] = id;
    }
    return ids_[h];
  }
  // The id of `key`, or -1.
  int find(std::uint64_t key) const {
    if (keys_.empty()) return -1;  // never reset
    for (std::size_t h = slot(key); keys_[h] != kNoKey; h = (h + 1) & mask_) {
      if (keys_[h] == key) return ids_[h];
    }
    return -1;
  }

 private:
  std::size_t slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift_);  // the top bits
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> ids_;
  std::size_t mask_ = 0;
  int shift_ = 60;
};

}  // namespace primgrasp::lccp
