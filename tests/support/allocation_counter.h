// Heap allocations counted: a test binary that links lcerl_allocation_counter has the global operator new and
// delete replaced by counting ones, so that a test can assert that a hot path (a TD3 or SAC update, an env step)
// allocates nothing: read Allocations() before and after.
#pragma once

#include <cstdint>

namespace lcerl::testing {

// operator new calls so far, in every thread.
int64_t Allocations();

}  // namespace lcerl::testing
