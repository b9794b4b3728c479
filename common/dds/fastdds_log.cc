#include "common/dds/fastdds_log.h"

#include <fastdds/dds/log/Log.hpp>
#include <spdlog/spdlog.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace lcerl::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

constexpr uint64_t kLinesKeptPerCategory = 20;
constexpr uint64_t kThenOneIn = 1000;

class SpdlogConsumer : public fdds::LogConsumer {
 public:
  // The logger is held: Fast DDS's log thread may outlive spdlog's registry at exit.
  explicit SpdlogConsumer(std::shared_ptr<spdlog::logger> logger) : logger_(std::move(logger)) {}

  void Consume(const fdds::Log::Entry& entry) override {
    const std::string category = entry.context.category != nullptr ? entry.context.category : "";
    uint64_t count = 0;
    {
      std::lock_guard<std::mutex> lock(mu_);
      count = ++lines_[category];
    }
    if (count > kLinesKeptPerCategory && count % kThenOneIn != 0) return;
    const spdlog::level::level_enum level = entry.kind == fdds::Log::Error     ? spdlog::level::warn
                                            : entry.kind == fdds::Log::Warning ? spdlog::level::info
                                                                               : spdlog::level::debug;
    if (count > kLinesKeptPerCategory)
      logger_->log(level, "Fast DDS [{}] ({} such lines so far): {}", category, count, entry.message);
    else
      logger_->log(level, "Fast DDS [{}]: {}", category, entry.message);
  }

 private:
  const std::shared_ptr<spdlog::logger> logger_;
  std::mutex mu_;
  std::map<std::string, uint64_t> lines_;
};

}  // namespace

void RouteFastDdsLogToSpdlog() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>(spdlog::default_logger()));
  });
}

}  // namespace lcerl::dds
