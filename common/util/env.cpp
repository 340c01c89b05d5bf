#include "util/env.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dg::util {

std::int64_t env_int(const char* name, std::int64_t fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  const std::string s = v;
  std::size_t used = 0;
  try {
    const long long x = std::stoll(s, &used);
    if (used == s.size()) return x;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(std::string(name) + "=" + s + ": expected an integer");
}

}  // namespace dg::util
