// Seeds derived from a seed: the replicates of a study, the campaigns of a
// calibration.
#pragma once

#include <cstdint>

namespace rockfill::cases
{
  /// The k-th seed (0-based) derived from `base`: splitmix64 (Steele, Lea &
  /// Flood, OOPSLA 2014) of base + k + 1 golden-ratio steps, so that the
  /// derived seeds are well mixed and none is shared by two k;
  /// 0 <= seed < 2^31 - 1 (a valid scene/seed).
  inline std::uint64_t
  derived_seed(const std::uint64_t base, const std::uint64_t k)
  {
    std::uint64_t z = base + 0x9E3779B97F4A7C15ULL * (k + 1);
    z               = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z               = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return z % 2147483647ULL;
  }
} // namespace rockfill::cases
