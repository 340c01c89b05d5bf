#pragma once
// Integer settings from the environment (DG_DOMAIN, DG_PARTICIPANT_ID, the mission clock's).
#include <cstdint>

namespace dg::util {

// $name as an integer; `fallback` when unset or empty. Throws std::runtime_error naming the
// variable and its value when it is not an integer.
std::int64_t env_int(const char* name, std::int64_t fallback);

}  // namespace dg::util
