// Process-wide logging on spdlog: one format for every lcerl process, written to stderr:
//   2026-12-13 14:00:00.123 info  [learner:host-1234] message
// Call InitLogging once at start-up, before other threads log. After that, use spdlog::info(...) etc.
#pragma once

#include <string>
#include <string_view>

#include "common/util/status.h"

namespace lcerl {

// level: trace|debug|info|warn|error. role: "learner", "worker", ... id: defaults to <hostname>-<pid>.
Status InitLogging(std::string_view role, std::string_view level, std::string_view id = {});

// From now on, every log line also goes to path (appended to; the directory must exist), in the same format
// without colours: a run directory's logs/<role>.log. IOError if it cannot be opened.
Status AlsoLogToFile(const std::string& path);

// "<hostname>-<pid>": the default process id in logs and status topics; of this process, or of the process pid
// on this host (a child the launcher started).
std::string DefaultProcessId();
std::string DefaultProcessId(int pid);

}  // namespace lcerl
