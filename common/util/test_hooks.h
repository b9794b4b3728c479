// Test hooks: crash points that multi-process tests switch on through the environment (a real SIGKILL at a
// chosen step), off in every normal run.
#pragma once

#include <cstdint>
#include <cstdlib>

namespace lcerl {

// The step named by environment variable `name` (e.g. LCERL_TEST_LEARNER_KILL_AT_STEP=2500); -1 if unset.
inline int64_t TestHookStep(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::atoll(value) : -1;
}

}  // namespace lcerl
