// Thread placement for the learner's compute threads. A TD3 lane that the scheduler moves between cores, or that
// shares its core, makes every phase of an update wait for it (docs/performance.md: 48 instead of 577 updates/s
// unpinned beside a busy process; a 1-thread learner 36 % slower per update unpinned beside its workers).
#pragma once

#include <pthread.h>

#include <vector>

namespace lcerl::learner {

// The CPUs the calling thread may run on, ascending.
std::vector<int> AllowedCpus();

// `count` of the allowed CPUs, starting at the one the caller runs on now and going up (wrapping): learners
// started side by side on a many-core host begin on different CPUs, so they do not all claim CPUs 0 and 1.
// Fewer when fewer are allowed.
std::vector<int> CpusFromCurrent(int count);

// Restricts thread to cpus (best effort: false if the kernel refused; an empty list changes nothing).
bool PinThread(pthread_t thread, const std::vector<int>& cpus);

}  // namespace lcerl::learner
