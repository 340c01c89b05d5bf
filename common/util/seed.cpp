#include "util/seed.hpp"

#include <charconv>
#include <stdexcept>

#include "limits/limits.hpp"

namespace dg::util {
namespace {

// The whole of `digits` as a seed. std::from_chars alone would take a sign, and stop early without
// saying so; a seed is digits only, and one that does not fit is refused rather than wrapped.
std::uint64_t parse_seed(const std::string& text, const std::string& digits) {
  std::uint64_t value = 0;
  const char* end = digits.data() + digits.size();
  const auto [stop, error] = std::from_chars(digits.data(), end, value);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || stop != end)
    throw std::invalid_argument("'" + text + "': expected N or A-B with A <= B, whole numbers");
  if (error == std::errc::result_out_of_range)
    throw std::invalid_argument("'" + text + "': " + digits + " is above the largest seed, " +
                                std::to_string(UINT64_MAX));
  return value;
}

}  // namespace

SeedRange parse_seed_range(const std::string& text) {
  const std::size_t dash = text.find('-');
  SeedRange seeds;
  seeds.first = parse_seed(text, text.substr(0, dash));
  seeds.last = dash == std::string::npos ? seeds.first : parse_seed(text, text.substr(dash + 1));
  if (seeds.last < seeds.first) throw std::invalid_argument("'" + text + "': the range ends before it starts");
  if (seeds.last - seeds.first >= static_cast<std::uint64_t>(limits::kMaxBenchRuns))
    throw std::invalid_argument(
        "'" + text + "': " + limits::too_many(double(seeds.last - seeds.first) + 1, limits::kMaxBenchRuns, "seeds"));
  return seeds;
}

std::string to_string(const SeedRange& seeds) {
  return seeds.first == seeds.last ? std::to_string(seeds.first)
                                   : std::to_string(seeds.first) + "-" + std::to_string(seeds.last);
}

}  // namespace dg::util
