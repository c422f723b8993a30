#pragma once
// A pool of small arrays ("blocks") of a trivially copyable T, for the observation lists of the
// grid cells (DESIGN.md section 5: "each cell holds a small dynamic array of observation
// entries"; issue 12: no heap allocation per cell, 32-bit indices). A block of size class k
// holds 2^k elements; blocks of one class live in chunks of at least kMinChunkElements
// elements that never move, so that a (class, 32-bit block index) pair stays valid until the
// block is freed. Freed blocks go to their class's free list and are reused first.
//
// Not thread-safe for Allocate/Free; Data is a pure read and may run concurrently with other
// reads.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace dpslam {

template <class T>
class BlockPool {
  static_assert(std::is_trivially_copyable_v<T>, "blocks are moved with plain copies");

 public:
  static constexpr int kClasses = 32;
  static constexpr int kMinChunkShift = 12;  // at least 4096 elements per chunk

  // The smallest size class whose blocks hold `n` elements (class 0 for n <= 1).
  static int ClassFor(std::uint32_t n) {
    return n <= 1 ? 0 : static_cast<int>(std::bit_width(n - 1));
  }
  static std::size_t Capacity(int size_class) { return std::size_t{1} << size_class; }

  // A new block of class `size_class` (contents unspecified); returns its index.
  std::uint32_t Allocate(int size_class) {
    Class& c = classes_[size_class];
    if (!c.free.empty()) {
      const std::uint32_t block = c.free.back();
      c.free.pop_back();
      return block;
    }
    const std::size_t capacity = Capacity(size_class);
    const int shift = ChunkShift(size_class);
    if ((c.next >> shift) >= c.chunks.size()) {
      c.chunks.push_back(std::make_unique_for_overwrite<T[]>(std::size_t{1} << shift));
      c.chunk_data.push_back(c.chunks.back().get());
      reserved_bytes_ += (std::size_t{1} << shift) * sizeof(T);
    }
    if (c.next > std::uint64_t{0xFFFFFFFFu} - capacity) {
      throw std::length_error("BlockPool: more than 2^32 elements in one size class");
    }
    const auto block = static_cast<std::uint32_t>(c.next);
    c.next += capacity;
    return block;
  }

  // Returns a block to its class's free list.
  void Free(int size_class, std::uint32_t block) { classes_[size_class].free.push_back(block); }

  // The first element of a block.
  T* Data(int size_class, std::uint32_t block) {
    const int shift = ChunkShift(size_class);
    return classes_[size_class].chunk_data[block >> shift] + (block & ((1u << shift) - 1u));
  }
  const T* Data(int size_class, std::uint32_t block) const {
    const int shift = ChunkShift(size_class);
    return classes_[size_class].chunk_data[block >> shift] + (block & ((1u << shift) - 1u));
  }

  // Bytes held in chunks (used and free blocks alike); chunks are never released, so this only
  // grows.
  std::size_t ReservedBytes() const { return reserved_bytes_; }

 private:
  static int ChunkShift(int size_class) {
    return size_class > kMinChunkShift ? size_class : kMinChunkShift;
  }
  struct Class {
    std::vector<std::unique_ptr<T[]>> chunks;
    std::vector<T*> chunk_data;  // chunks[i].get(), one load on the read path
    std::vector<std::uint32_t> free;
    std::uint64_t next = 0;  // first element index never handed out
  };
  std::array<Class, kClasses> classes_;
  std::size_t reserved_bytes_ = 0;
};

}  // namespace dpslam
