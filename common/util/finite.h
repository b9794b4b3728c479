// FirstNonFinite: where an array of numbers first holds NaN or an infinity, for checks of restored state and
// arrived samples that must name the offending value.
#pragma once

#include <cmath>
#include <cstdint>

namespace lcerl {

// The index of the first of values[0..n) that is not finite (or, with non_negative, is below 0); -1 if none.
template <typename T>
int64_t FirstNonFinite(const T* values, int64_t n, bool non_negative = false) {
  for (int64_t i = 0; i < n; ++i)
    if (!std::isfinite(values[i]) || (non_negative && values[i] < 0)) return i;
  return -1;
}

}  // namespace lcerl
