#include "common/util/log.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <memory>

namespace lcerl {

namespace {
// InitLogging's line format without the colour markers.
std::string& FilePattern() {
  static std::string pattern = "%Y-%m-%d %H:%M:%S.%e %-5l %v";
  return pattern;
}
}  // namespace


std::string DefaultProcessId() { return DefaultProcessId(static_cast<int>(getpid())); }

std::string DefaultProcessId(int pid) {
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  return std::string(host) + "-" + std::to_string(pid);
}

Status InitLogging(std::string_view role, std::string_view level, std::string_view id) {
  spdlog::level::level_enum lvl;
  if (level == "trace") lvl = spdlog::level::trace;
  else if (level == "debug") lvl = spdlog::level::debug;
  else if (level == "info") lvl = spdlog::level::info;
  else if (level == "warn") lvl = spdlog::level::warn;
  else if (level == "error") lvl = spdlog::level::err;
  else return Status::InvalidArgument("--log-level: '" + std::string(level) +
                                      "' is not one of trace|debug|info|warn|error");
  const std::string who = std::string(role) + ":" + (id.empty() ? DefaultProcessId() : std::string(id));
  auto logger = spdlog::stderr_color_mt("lcerl-" + who);
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%-5l%$ [" + who + "] %v");
  FilePattern() = "%Y-%m-%d %H:%M:%S.%e %-5l [" + who + "] %v";
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(std::move(logger));
  return Status::OK();
}

Status AlsoLogToFile(const std::string& path) {
  try {
    auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, /*truncate=*/false);
    auto logger = spdlog::default_logger();
    file->set_pattern(FilePattern());
    file->set_level(logger->level());
    logger->sinks().push_back(std::move(file));
  } catch (const spdlog::spdlog_ex& e) {
    return Status::IOError(path + ": cannot open for logging: " + e.what());
  }
  return Status::OK();
}

}  // namespace lcerl
