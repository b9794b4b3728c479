// `lcerl render` run as a user runs it, its videos decoded again with FFmpeg's libraries: the stated frame count
// and size, frames that change as the hopper moves, the same bytes from two renders of one actor and seed, and
// clear usage errors for a task with no scene (MEMG-v0) and an unknown video type.
#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <chrono>
#include <string>
#include <vector>

#include "common/nn/actor_file.h"
#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"
#include "tests/support/paths.h"
#include "tests/support/run_files.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

using namespace std::chrono_literals;
using testing::BinPath;
using testing::Subprocess;

struct Decoded {
  int width = 0, height = 0;
  std::vector<std::vector<uint8_t>> frames;  // RGB24, rows top to bottom
};

// Every frame of the file's video stream, converted to RGB.
Decoded Decode(const std::string& path) {
  Decoded out;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) return ADD_FAILURE() << path, out;
  avformat_find_stream_info(format, nullptr);
  const AVCodec* decoder = nullptr;
  const int stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (stream < 0) return avformat_close_input(&format), ADD_FAILURE() << path << ": no video stream", out;
  AVCodecContext* codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(codec, format->streams[stream]->codecpar);
  codec->thread_count = 1;
  EXPECT_EQ(avcodec_open2(codec, decoder, nullptr), 0);
  out.width = codec->width, out.height = codec->height;
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  SwsContext* to_rgb = nullptr;
  const auto drain = [&] {
    while (avcodec_receive_frame(codec, frame) == 0) {
      to_rgb = sws_getCachedContext(to_rgb, frame->width, frame->height, AVPixelFormat(frame->format), frame->width,
                                    frame->height, AV_PIX_FMT_RGB24, SWS_POINT, nullptr, nullptr, nullptr);
      std::vector<uint8_t> rgb(size_t(frame->width) * frame->height * 3);
      uint8_t* planes[1] = {rgb.data()};
      const int strides[1] = {3 * frame->width};
      sws_scale(to_rgb, frame->data, frame->linesize, 0, frame->height, planes, strides);
      out.frames.push_back(std::move(rgb));
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == stream) avcodec_send_packet(codec, packet), drain();
    av_packet_unref(packet);
  }
  avcodec_send_packet(codec, nullptr);
  drain();
  sws_freeContext(to_rgb);
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&codec);
  avformat_close_input(&format);
  return out;
}

// The text after "key": in a JSON line, up to the next comma or brace.
std::string Member(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size() + 3;
  return json.substr(begin, json.find_first_of(",}", begin) - begin);
}

// Mean absolute difference of two frames, per byte.
double Difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / double(a.size());
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshTempDir("render", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    // An untrained Hopper actor (11 -> 3) is enough to move the body: its actions are far from zero. It falls within
  // about 20 steps, so the tests ask for several episodes, which follow each other in one video.
    const nn::MlpShape shape = nn::ActorShape(11, 3, 1.0f, {32, 32});
    std::vector<float> params(nn::ParamCount(shape));
    Rng rng(7);
    nn::InitPyTorchDefault(shape, rng, params.data());
    ASSERT_TRUE(nn::SaveActor(dir_ + "/actor.pb", shape, params.data()).ok());
  }

  // Runs lcerl render; returns its exit code, with stdout's first line in *json.
  int Render(std::vector<std::string> args, std::string* json = nullptr) {
    args.insert(args.begin(), {BinPath("lcerl"), "render", "--actor", dir_ + "/actor.pb"});
    Subprocess tool(std::move(args), /*merge_stderr=*/true);
    EXPECT_TRUE(tool.started());
    std::string first;
    while (auto line = tool.ReadLine(60s)) first += first.empty() ? *line : "\n" + *line;
    if (json != nullptr) *json = first;
    return tool.Wait();
  }

  std::string dir_;
};

TEST_F(RenderTest, A50StepMp4HasItsFramesAndSizeAndTwoRendersAreTheSameFile) {
  const std::vector<std::string> flags = {"--task", "Hopper-v4", "--seed", "3", "--episodes", "10", "--max-steps", "50",
                                          "--frame-every", "1", "--fps", "25", "--width", "160", "--height", "120"};
  std::vector<std::string> first = flags, second = flags;
  first.insert(first.end(), {"--out", dir_ + "/a.mp4"});
  second.insert(second.end(), {"--out", dir_ + "/b.mp4"});
  std::string json;
  ASSERT_EQ(Render(first, &json), 0) << json;
  EXPECT_NE(json.find("\"frames\":50,\"width\":160,\"height\":120,\"fps\":25,\"frame_every\":1"), std::string::npos)
      << json;
  ASSERT_EQ(Render(second), 0);

  const Decoded video = Decode(dir_ + "/a.mp4");
  EXPECT_EQ(video.width, 160);
  EXPECT_EQ(video.height, 120);
  ASSERT_EQ(video.frames.size(), 50u);
  // The body moves and the return and step in the corner change: no two frames ten steps apart are alike.
  for (size_t i = 0; i + 10 < video.frames.size(); i += 10)
    EXPECT_GT(Difference(video.frames[i], video.frames[i + 10]), 0.05) << "frames " << i << " and " << i + 10;
  // Not a blank picture: floor, sky and body are different colours.
  const std::vector<uint8_t>& f = video.frames.front();
  EXPECT_GT(*std::max_element(f.begin(), f.end()) - *std::min_element(f.begin(), f.end()), 100);
  EXPECT_EQ(testing::ReadFile(dir_ + "/a.mp4"), testing::ReadFile(dir_ + "/b.mp4"))
      << "same actor, seed and flags: the same bytes";
}

TEST_F(RenderTest, GifAndPngHoldTheFramesAsked) {
  std::string json;
  ASSERT_EQ(Render({"--task", "Hopper-v4", "--episodes", "10", "--max-steps", "24", "--frame-every", "4", "--width",
                    "96", "--height", "64", "--out", dir_ + "/a.gif"},
                   &json),
            0);
  const Decoded gif = Decode(dir_ + "/a.gif");
  EXPECT_EQ(gif.width, 96);
  EXPECT_EQ(gif.height, 64);
  // Frames at every 4th step of each episode; the untrained hopper falls after about 20 steps, so the JSON's count
  // (not 24 / 4) is the one to match.
  EXPECT_EQ(gif.frames.size(), size_t(std::stoi(Member(json, "frames"))));
  EXPECT_GE(gif.frames.size(), 4u);
  ASSERT_EQ(Render({"--task", "Hopper-v4", "--max-steps", "30", "--width", "96", "--height", "64", "--out",
                    dir_ + "/still.png"}),
            0);
  const Decoded png = Decode(dir_ + "/still.png");
  EXPECT_EQ(png.width, 96);
  EXPECT_EQ(png.frames.size(), 1u) << "a still: the last frame";
}

TEST_F(RenderTest, TasksWithoutASceneAndUnknownFileTypesAreUsageErrors) {
  std::string out;
  EXPECT_EQ(Render({"--task", "MEMG-v0", "--out", dir_ + "/memg.mp4"}, &out), 2);
  EXPECT_NE(out.find("actor is 11 -> 3, task MEMG-v0 needs"), std::string::npos) << out;
  const nn::MlpShape memg_shape = nn::ActorShape(11, 4, 1.0f, {8});
  std::vector<float> params(nn::ParamCount(memg_shape), 0.01f);
  ASSERT_TRUE(nn::SaveActor(dir_ + "/memg.pb", memg_shape, params.data()).ok());
  Subprocess memg({BinPath("lcerl"), "render", "--actor", dir_ + "/memg.pb", "--task", "MEMG-v0", "--out",
                   dir_ + "/memg.mp4"},
                  true);
  std::string memg_out;
  while (auto line = memg.ReadLine(30s)) memg_out += *line;
  EXPECT_EQ(memg.Wait(), 2);
  EXPECT_NE(memg_out.find("MEMG-v0 is not a physical scene"), std::string::npos) << memg_out;

  EXPECT_EQ(Render({"--task", "Hopper-v4", "--out", dir_ + "/video.avi"}, &out), 2);
  EXPECT_NE(out.find("must end in .mp4, .gif or .png"), std::string::npos) << out;
  EXPECT_EQ(Render({"--task", "Hopper-v4", "--width", "161", "--out", dir_ + "/odd.mp4"}, &out), 2);
  EXPECT_NE(out.find("even width and height"), std::string::npos) << out;
  EXPECT_EQ(Render({"--task", "Hopper-v4", "--out", dir_ + "/x.mp4", "--fps", "0"}, &out), 2);
  EXPECT_NE(out.find("--fps must be in 1..240"), std::string::npos) << out;
}

}  // namespace
}  // namespace lcerl
