#include "learner/cpu_affinity.h"

#include <sched.h>

#include <algorithm>

namespace lcerl::learner {

std::vector<int> AllowedCpus() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  std::vector<int> cpus;
  if (pthread_getaffinity_np(pthread_self(), sizeof(allowed), &allowed) != 0) return cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &allowed)) cpus.push_back(cpu);
  }
  return cpus;
}

std::vector<int> CpusFromCurrent(int count) {
  const std::vector<int> allowed = AllowedCpus();
  if (allowed.empty() || count <= 0) return {};
  const int now = sched_getcpu();
  const auto at = std::find(allowed.begin(), allowed.end(), now);
  const size_t start = at == allowed.end() ? 0 : static_cast<size_t>(at - allowed.begin());
  std::vector<int> cpus;
  for (size_t i = 0; i < allowed.size() && static_cast<int>(cpus.size()) < count; ++i)
    cpus.push_back(allowed[(start + i) % allowed.size()]);
  return cpus;
}

bool PinThread(pthread_t thread, const std::vector<int>& cpus) {
  if (cpus.empty()) return true;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : cpus) CPU_SET(cpu, &set);
  return pthread_setaffinity_np(thread, sizeof(set), &set) == 0;
}

}  // namespace lcerl::learner
