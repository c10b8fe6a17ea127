// facexfer — a small stable hash for names and cache keys.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fx {

//! FNV-1a, 64 bit (Fowler, Noll, Vo): the same value on every machine and run, for splitting a
//! collection by name and keying caches by content. Not for security.
class Fnv1a {
public:
  //! Mixes in `size` bytes at `data` (or a string's bytes, without a terminator); returns *this.
  Fnv1a& add(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ p[i]) * kPrime;
    return *this;
  }
  Fnv1a& add(std::string_view text) { return add(text.data(), text.size()); }
  //! The hash of every byte added so far.
  std::uint64_t value() const { return hash_; }

private:
  static constexpr std::uint64_t kOffset = 1469598103934665603ull;
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t hash_ = kOffset;
};

}  // namespace fx
