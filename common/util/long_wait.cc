#include "common/util/long_wait.h"

#include <spdlog/spdlog.h>

namespace lcerl {

void LongWait::Tick(const std::function<std::string()>& missing) {
  const Clock::time_point now = Clock::now();
  if (now < next_) return;
  next_ = now + period_;
  spdlog::warn("still waiting after {:.0f} s for {}", seconds(), missing());
}

}  // namespace lcerl
