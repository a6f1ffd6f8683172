// A portable seeded stream of uniform numbers for the sheet generators (std:: distributions
// differ between standard libraries, so they would break bit-for-bit sheets by seed).
#pragma once

#include <cstdint>

namespace icedem::ice::detail {

/// splitmix64 (Steele, Lea & Flood 2014).
struct SplitMix {
  std::uint64_t s;
  double uniform() {  // [0, 1)
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
};

}  // namespace icedem::ice::detail
