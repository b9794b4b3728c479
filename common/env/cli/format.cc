#include <charconv>
#include <cmath>

#include "common/env/cli/commands.h"

namespace lcerl::env::cli {

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  char buf[64];
  // to_chars without a precision gives the shortest representation that round-trips.
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, end);
}

}  // namespace lcerl::env::cli
