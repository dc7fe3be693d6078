// SHA-256 (FIPS 180-4), for the scene hash: a cache key must not collide by accident.
#pragma once

#include <string>
#include <string_view>

namespace granlab {

std::string sha256_hex(std::string_view data);

}  // namespace granlab
