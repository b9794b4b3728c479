// report.html as a person sees it: rendered by headless Chromium (Debian's chromium, installed by deploy/test.sh),
// its screenshot is a picture (not blank), and the browser's DOM holds every chart as a parsed SVG element (the
// charts are inline, so there is no image that could fail to load: the DOM shows each one arrived).
#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "deploy/cli/report.h"
#include "tests/support/run_files.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string Chromium() {
  for (const char* name : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(name)) return name;
  return "";
}

// The picture in a PNG, as RGB24 rows.
std::vector<uint8_t> DecodePng(const std::string& path, int* width, int* height) {
  std::vector<uint8_t> rgb;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) return rgb;
  avformat_find_stream_info(format, nullptr);
  const AVCodec* decoder = nullptr;
  const int stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  AVCodecContext* codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(codec, format->streams[stream]->codecpar);
  avcodec_open2(codec, decoder, nullptr);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  if (av_read_frame(format, packet) >= 0 && avcodec_send_packet(codec, packet) >= 0 &&
      avcodec_receive_frame(codec, frame) >= 0) {
    *width = frame->width, *height = frame->height;
    SwsContext* to_rgb = sws_getContext(frame->width, frame->height, AVPixelFormat(frame->format), frame->width,
                                        frame->height, AV_PIX_FMT_RGB24, SWS_POINT, nullptr, nullptr, nullptr);
    rgb.resize(size_t(frame->width) * frame->height * 3);
    uint8_t* planes[1] = {rgb.data()};
    const int strides[1] = {3 * frame->width};
    sws_scale(to_rgb, frame->data, frame->linesize, 0, frame->height, planes, strides);
    sws_freeContext(to_rgb);
  }
  av_packet_free(&packet);
  av_frame_free(&frame);
  avcodec_free_context(&codec);
  avformat_close_input(&format);
  return rgb;
}

size_t Count(const std::string& haystack, const std::string& needle) {
  size_t n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) ++n;
  return n;
}

TEST(ReportHtml, RendersInHeadlessChromiumWithEveryChart) {
  const std::string chromium = Chromium();
  ASSERT_NE(chromium, "") << "no chromium: deploy/test.sh installs Debian's chromium package";
  const std::string dir = testing::FreshTempDir("report_html", "chromium");
  // Two arms, two seeds, with learner metrics: a learning-curve chart and the two Fig. 9 charts.
  for (const char* algorithm : {"TD3", "LCERL"})
    for (int seed = 0; seed < 2; ++seed) {
      const std::string run = dir + "/runs/" + algorithm + std::to_string(seed);
      fs::create_directories(run + "/metrics");
      std::ofstream(run + "/config.pbtxt") << "seed: " << seed << "\nalgorithm: " << algorithm
                                           << "\ntask { name: \"Hopper-v4\" }\n";
      std::ofstream curve(run + "/curve.csv");
      curve << "counted_steps,total_env_steps,wall_seconds,rl_return_mean,rl_return_std,best_archive_return_mean,"
               "best_archive_return_std\n";
      for (int k = 0; k <= 10; ++k) curve << k * 1000 << "," << k * 1000 << ",1," << k * (100 + 30 * seed) << ",5,,\n";
      std::ofstream metrics(run + "/metrics/reference.csv");
      metrics << "wall_time,step,tag,value\n";
      for (int k = 1; k <= 10; ++k)
        metrics << "1," << k * 1000 << ",learner/mean_q," << 10 * k + seed << "\n1," << k * 1000
                << ",learner/critic_loss," << 1.0 / k << "\n";
    }
  ReportOptions options;
  options.dirs = {dir + "/runs"};
  options.out_dir = dir + "/report";
  options.bootstrap_replicates = 200;
  options.print_markdown = false;
  ASSERT_EQ(RunReport(options), 0);
  const std::string html = "file://" + options.out_dir + "/report.html";

  // The DOM after the browser parsed the page: three SVG charts, no <img> whose loading could fail.
  const std::vector<std::string> headless = {chromium, "--headless=new", "--no-sandbox", "--disable-gpu",
                                             "--disable-dev-shm-usage", "--force-color-profile=srgb",
                                             "--user-data-dir=" + dir + "/profile", "--timeout=30000"};
  std::vector<std::string> dump = headless;
  dump.insert(dump.end(), {"--dump-dom", html});
  testing::Subprocess dom(dump);
  std::string parsed;
  while (auto line = dom.ReadLine(60s)) parsed += *line + "\n";
  EXPECT_EQ(dom.Wait(), 0);
  EXPECT_EQ(Count(parsed, "<svg "), 3u) << parsed.substr(0, 2000);
  EXPECT_EQ(Count(parsed, "<img"), 0u);
  EXPECT_NE(parsed.find("data-label=\"LCERL (2 seeds)\""), std::string::npos);

  // The screenshot: a page with a table and charts, not a blank one.
  const std::string shot = dir + "/shot.png";
  std::vector<std::string> capture = headless;
  capture.insert(capture.end(), {"--hide-scrollbars", "--window-size=1000,1800", "--screenshot=" + shot, html});
  testing::Subprocess screenshot(capture);
  while (screenshot.ReadLine(60s)) {
  }
  EXPECT_EQ(screenshot.Wait(), 0);
  int width = 0, height = 0;
  const std::vector<uint8_t> rgb = DecodePng(shot, &width, &height);
  ASSERT_EQ(width, 1000) << shot;
  ASSERT_GE(height, 1700);
  std::set<uint32_t> colours;
  size_t inked = 0;
  for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
    colours.insert(uint32_t(rgb[i]) << 16 | uint32_t(rgb[i + 1]) << 8 | rgb[i + 2]);
    inked += rgb[i] < 200 || rgb[i + 1] < 200 || rgb[i + 2] < 200;
  }
  EXPECT_GT(colours.size(), 50u) << "text, lines and bands in several colours";
  EXPECT_GT(double(inked) / (width * height), 0.01) << "something is drawn";
  // The charts are drawn, not just the table: the palette's first colour (#0072B2) is on the page, give or take
  // the browser's colour management.
  const bool first_series_colour = std::any_of(colours.begin(), colours.end(), [](uint32_t c) {
    return std::abs(int(c >> 16) - 0x00) <= 3 && std::abs(int(c >> 8 & 0xff) - 0x72) <= 3 &&
           std::abs(int(c & 0xff) - 0xB2) <= 3;
  });
  EXPECT_TRUE(first_series_colour) << "the first series' line colour";
}

}  // namespace
}  // namespace lcerl
