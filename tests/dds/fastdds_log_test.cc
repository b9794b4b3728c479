// Fast DDS's own log lines reach this process's log (not stdout), each category's first 20 and then one in a
// thousand with its count. Its own binary: the route takes the default logger of the first call.
#include "common/dds/fastdds_log.h"

#include <fastdds/dds/log/Log.hpp>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>
#include <string>

namespace lcerl::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(FastDdsLog, ErrorsGoToTheProcessLogAndARepeatingCategoryIsThinned) {
  std::ostringstream out;
  auto logger = std::make_shared<spdlog::logger>("captured", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  logger->set_pattern("%l %v");
  spdlog::set_default_logger(logger);
  RouteFastDdsLogToSpdlog();
  RouteFastDdsLogToSpdlog();  // idempotent: one consumer, each line once

  testing::internal::CaptureStdout();
  const fdds::Log::Context handshake{__FILE__, __LINE__, __func__, "SECURITY"};
  for (int i = 1; i <= 2000; ++i) fdds::Log::QueueLog("handshake " + std::to_string(i) + " refused", handshake, fdds::Log::Error);
  fdds::Log::QueueLog("no route", {__FILE__, __LINE__, __func__, "RTPS_TRANSPORT"}, fdds::Log::Error);
  fdds::Log::Flush();
  const std::string stdout_text = testing::internal::GetCapturedStdout();

  const std::string text = out.str();
  EXPECT_EQ(stdout_text, "") << "Fast DDS still writes to stdout";
  EXPECT_EQ(Count(text, "warning Fast DDS [SECURITY]: handshake "), 20u) << text;
  EXPECT_NE(text.find("warning Fast DDS [SECURITY]: handshake 20 refused\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("handshake 21 refused"), std::string::npos) << text;
  // Then one in a thousand, with the count.
  EXPECT_NE(text.find("warning Fast DDS [SECURITY] (1000 such lines so far): handshake 1000 refused\n"), std::string::npos) << text;
  EXPECT_NE(text.find("warning Fast DDS [SECURITY] (2000 such lines so far): handshake 2000 refused\n"), std::string::npos) << text;
  EXPECT_EQ(Count(text, "[SECURITY]"), 22u) << text;
  // Another category has its own count.
  EXPECT_NE(text.find("warning Fast DDS [RTPS_TRANSPORT]: no route\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace lcerl::dds
