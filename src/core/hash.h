// Stable 64-bit content hash (FNV-1a) for model identity and cache keys: the same bytes give the
// same value on every platform and run, unlike std::hash.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace semsafe::core {

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed = 14695981039346656037ull);
std::string hex64(std::uint64_t value);   // 16 lowercase hex digits

}  // namespace semsafe::core
