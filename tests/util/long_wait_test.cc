// LongWait: a wait logs what it waits for once per period, not on every try and not before the first period.
#include "common/util/long_wait.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace lcerl {
namespace {

// The default logger writes into a string while it lives.
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    auto logger = std::make_shared<spdlog::logger>("captured", std::make_shared<spdlog::sinks::ostream_sink_mt>(out_));
    logger->set_pattern("%l %v");
    spdlog::set_default_logger(logger);
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
  std::shared_ptr<spdlog::logger> previous_;
};

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(LongWait, LogsWhatIsMissingOncePerPeriod) {
  CapturedLog log;
  const auto start = LongWait::Clock::now();
  LongWait wait(0.2);
  std::vector<double> asked_at;  // seconds since start at which missing() was asked
  const auto missing = [&] {
    asked_at.push_back(std::chrono::duration<double>(LongWait::Clock::now() - start).count());
    return std::string("the learner's reader of lcerl/learner_commands");
  };
  // Tries every 5 ms until the second warning.
  while (asked_at.size() < 2 && LongWait::Clock::now() - start < std::chrono::seconds(10)) {
    wait.Tick(missing);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(asked_at.size(), 2u);
  EXPECT_GE(asked_at[0], 0.2);
  // At least a period apart, less what a descheduled thread may add between Tick's clock and missing()'s.
  EXPECT_GE(asked_at[1] - asked_at[0], 0.15);
  const std::string text = log.text();
  EXPECT_EQ(Count(text, "warning still waiting after "), 2) << text;
  EXPECT_EQ(Count(text, " s for the learner's reader of lcerl/learner_commands\n"), 2) << text;
}

TEST(LongWait, RestartPutsTheNextWarningAPeriodAway) {
  CapturedLog log;
  LongWait wait(1.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  wait.Restart();  // what it waited for came
  wait.Tick([] { return std::string("anything"); });
  EXPECT_EQ(log.text(), "") << "a warning right after Restart()";
  EXPECT_LT(wait.seconds(), 1.0);
}

TEST(LongWait, AWaitShorterThanAPeriodSaysNothing) {
  CapturedLog log;
  LongWait wait(30);
  for (int i = 0; i < 100; ++i) wait.Tick([] { return std::string("anything"); });
  EXPECT_EQ(log.text(), "");
}

}  // namespace
}  // namespace lcerl
