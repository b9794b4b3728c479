// What names a DDS network, checked the same way in a config (dds.domain, dds.discovery_server) and on the
// command line (--domain, --discovery-server): a bad value is a usage error (exit 2) before any participant exists.
#pragma once

#include <cstdlib>
#include <string>

namespace lcerl {

// Fast DDS maps the domain id into UDP ports: 7400 + 250 * domain must stay below 65536.
inline constexpr int kMaxDdsDomain = 232;

inline bool IsDdsDomain(long long domain) { return domain >= 0 && domain <= kMaxDdsDomain; }

// HOST:PORT with a non-empty host and a port in [1, 65535]; whether HOST resolves is known only when connecting.
inline bool IsHostPort(const std::string& text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) return false;
  char* end = nullptr;
  const long port = std::strtol(text.c_str() + colon + 1, &end, 10);
  return *end == '\0' && port > 0 && port < 65536;
}

}  // namespace lcerl
