#include "limits/limits.hpp"

#include <cmath>
#include <sstream>

namespace dg::limits {

std::string number(double v) {
  std::ostringstream s;
  s.precision(15);  // whole counts and bounds in full ("1048576"), fractions as written ("0.15")
  s << v;
  return s.str();
}

std::string too_many(double count, double bound, const std::string& what) {
  return number(count) + " " + what + ", more than the limit of " + number(bound);
}

bool within(double v, double bound) { return std::abs(v) <= bound; }

std::string outside(const std::string& name, double v, double bound, const std::string& unit) {
  const std::string u = unit.empty() ? "" : " " + unit;
  return name + " = " + number(v) + u + " is outside ±" + number(bound) + u;
}

}  // namespace dg::limits
