// VideoWriter: RGB frames into a video file with FFmpeg's libraries (libavformat, libavcodec, libswscale):
// H.264 in MP4 for a path ending .mp4, an animated GIF for .gif (frames reduced to 3-3-2 bit colour), or for
// .png one picture, the last frame (a still for a README). The encoders run single-threaded with FFmpeg's
// bit-exact flags, so the same frames give the same file byte for byte. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace lcerl {

class VideoWriter {
 public:
  // InvalidArgument for another extension, an odd size for MP4 (H.264's 4:2:0 needs even sides) or fps outside
  // 1..240; IOError naming the path when it cannot be written; Unavailable when FFmpeg lacks the encoder.
  static StatusOr<std::unique_ptr<VideoWriter>> Open(const std::string& path, int width, int height, int fps);
  // Open's argument checks alone (the InvalidArgument cases), for a command to check its flags before any work.
  static Status CheckSettings(const std::string& path, int width, int height, int fps);
  ~VideoWriter();  // an unclosed writer closes its file without checking
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // One frame: width * height * 3 bytes, RGB, rows top to bottom.
  Status AddFrame(const std::vector<uint8_t>& rgb);
  // Flushes the encoder and writes the file's trailer; the file is complete only after an OK Close.
  Status Close();
  int64_t frames() const;

 private:
  struct Impl;
  explicit VideoWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcerl
