// SHA-256 (FIPS 180-4) for content-addressed cache keys. Written here because the project links no
// crypto library; only hashing is needed, no keys or secrets pass through it.
#pragma once

#include <string>
#include <string_view>

namespace semsafe::llm {

// Lower-case hex digest (64 characters) of the bytes of data.
std::string sha256_hex(std::string_view data);

}  // namespace semsafe::llm
