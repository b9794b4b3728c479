#include "deploy/cli/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cstring>

namespace lcerl {

struct VideoWriter::Impl {
  std::string path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* scaler = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  int width = 0, height = 0;
  int64_t frames = 0;
  bool header_written = false, closed = false;

  ~Impl() {
    if (header_written && !closed) av_write_trailer(format);
    if (format != nullptr && format->pb != nullptr) avio_closep(&format->pb);
    avformat_free_context(format);
    avcodec_free_context(&codec);
    sws_freeContext(scaler);
    av_frame_free(&frame);
    av_packet_free(&packet);
  }

  Status Error(const std::string& what, int code) const {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof(text));
    return Status::IOError(path + ": " + what + ": " + text);
  }

  // Sends frame (nullptr: the end) and writes every packet the encoder has ready.
  Status Encode(AVFrame* input) {
    if (int rc = avcodec_send_frame(codec, input); rc < 0) return Error("encoding a frame", rc);
    for (;;) {
      const int rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return Status::OK();
      if (rc < 0) return Error("encoding a frame", rc);
      // Every frame lasts one tick; without a duration MP4's edit list ends before the last frame, which players
      // then drop.
      if (packet->duration == 0) packet->duration = 1;
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      if (int w = av_interleaved_write_frame(format, packet); w < 0) return Error("writing", w);
    }
  }
};

namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Status VideoWriter::CheckSettings(const std::string& path, int width, int height, int fps) {
  const bool mp4 = EndsWith(path, ".mp4"), gif = EndsWith(path, ".gif"), png = EndsWith(path, ".png");
  if (!mp4 && !gif && !png) return Status::InvalidArgument(path + ": the video file must end in .mp4, .gif or .png");
  if (fps < 1 || fps > 240) return Status::InvalidArgument("fps " + std::to_string(fps) + ": must be in 1..240");
  if (width < 1 || height < 1) return Status::InvalidArgument("a video of " + std::to_string(width) + "x" + std::to_string(height) + " pixels");
  if (mp4 && (width % 2 != 0 || height % 2 != 0))
    return Status::InvalidArgument("MP4 (H.264) needs an even width and height, not " + std::to_string(width) +
                                   "x" + std::to_string(height));
  return Status::OK();
}

StatusOr<std::unique_ptr<VideoWriter>> VideoWriter::Open(const std::string& path, int width, int height, int fps) {
  if (Status s = CheckSettings(path, width, height, fps); !s.ok()) return s;
  const bool mp4 = EndsWith(path, ".mp4"), gif = EndsWith(path, ".gif"), png = EndsWith(path, ".png");
  av_log_set_level(AV_LOG_ERROR);  // not x264's statistics on every close
  auto impl = std::make_unique<Impl>();
  impl->path = path, impl->width = width, impl->height = height;
  const char* muxer = mp4 ? "mp4" : gif ? "gif" : "image2";
  if (int rc = avformat_alloc_output_context2(&impl->format, nullptr, muxer, path.c_str()); rc < 0)
    return impl->Error("no muxer", rc);
  impl->format->flags |= AVFMT_FLAG_BITEXACT;
  // A .png is one picture: each frame overwrites it, so the file holds the last.
  if (png) av_opt_set_int(impl->format->priv_data, "update", 1, 0);
  // libx264 by name: another H.264 encoder (a hardware one, say) would ignore the settings below and not be
  // bit-exact.
  const AVCodec* encoder = mp4 ? avcodec_find_encoder_by_name("libx264")
                               : avcodec_find_encoder(gif ? AV_CODEC_ID_GIF : AV_CODEC_ID_PNG);
  if (encoder == nullptr)
    return Status::Unavailable(std::string("FFmpeg has no ") + (mp4 ? "libx264" : gif ? "GIF" : "PNG") +
                               " encoder (libavcodec)");
  impl->stream = avformat_new_stream(impl->format, nullptr);
  impl->codec = avcodec_alloc_context3(encoder);
  if (impl->stream == nullptr || impl->codec == nullptr) return Status::Internal("FFmpeg: out of memory");
  AVCodecContext* c = impl->codec;
  c->width = width, c->height = height;
  c->time_base = AVRational{1, fps};
  c->framerate = AVRational{fps, 1};
  c->pix_fmt = mp4 ? AV_PIX_FMT_YUV420P : gif ? AV_PIX_FMT_RGB8 : AV_PIX_FMT_RGB24;
  c->thread_count = 1;  // the same bytes every time
  c->flags |= AV_CODEC_FLAG_BITEXACT;
  if (mp4) {
    c->gop_size = 2 * fps;
    // No B-frames: they make MP4 start with an edit list, and players that honour it drop the first frames.
    c->max_b_frames = 0;
    if (av_opt_set(c->priv_data, "preset", "medium", 0) < 0 || av_opt_set(c->priv_data, "crf", "20", 0) < 0)
      return Status::Unavailable("libx264 does not take preset medium and crf 20");
  }
  if (impl->format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (int rc = avcodec_open2(c, encoder, nullptr); rc < 0) return impl->Error("opening the encoder", rc);
  if (int rc = avcodec_parameters_from_context(impl->stream->codecpar, c); rc < 0)
    return impl->Error("stream parameters", rc);
  impl->stream->time_base = c->time_base;
  if (!(impl->format->oformat->flags & AVFMT_NOFILE))
    if (int rc = avio_open(&impl->format->pb, path.c_str(), AVIO_FLAG_WRITE); rc < 0)
      return impl->Error("cannot open for writing", rc);
  if (int rc = avformat_write_header(impl->format, nullptr); rc < 0) return impl->Error("writing the header", rc);
  impl->header_written = true;
  impl->scaler = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, c->pix_fmt, SWS_BICUBIC, nullptr,
                                nullptr, nullptr);
  impl->frame = av_frame_alloc();
  impl->packet = av_packet_alloc();
  if (impl->scaler == nullptr || impl->frame == nullptr || impl->packet == nullptr)
    return Status::Internal("FFmpeg: cannot set up the colour conversion");
  impl->frame->format = c->pix_fmt;
  impl->frame->width = width, impl->frame->height = height;
  if (int rc = av_frame_get_buffer(impl->frame, 0); rc < 0) return impl->Error("frame buffer", rc);
  return std::unique_ptr<VideoWriter>(new VideoWriter(std::move(impl)));
}

VideoWriter::VideoWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VideoWriter::~VideoWriter() = default;
int64_t VideoWriter::frames() const { return impl_->frames; }

Status VideoWriter::AddFrame(const std::vector<uint8_t>& rgb) {
  Impl& v = *impl_;
  if (v.closed) return Status::InvalidArgument(v.path + ": AddFrame after Close");
  if (rgb.size() != static_cast<size_t>(v.width) * v.height * 3)
    return Status::InvalidArgument(v.path + ": a frame of " + std::to_string(rgb.size()) + " bytes, not " +
                                   std::to_string(v.width) + "x" + std::to_string(v.height) + "x3");
  if (int rc = av_frame_make_writable(v.frame); rc < 0) return v.Error("frame buffer", rc);
  const uint8_t* source[1] = {rgb.data()};
  const int source_stride[1] = {3 * v.width};
  sws_scale(v.scaler, source, source_stride, 0, v.height, v.frame->data, v.frame->linesize);
  v.frame->pts = v.frames++;
  return v.Encode(v.frame);
}

Status VideoWriter::Close() {
  Impl& v = *impl_;
  if (v.closed) return Status::OK();
  v.closed = true;
  if (Status s = v.Encode(nullptr); !s.ok()) return s;
  if (int rc = av_write_trailer(v.format); rc < 0) return v.Error("writing the trailer", rc);
  if (v.format->pb != nullptr)
    if (int rc = avio_closep(&v.format->pb); rc < 0) return v.Error("closing", rc);
  return Status::OK();
}

}  // namespace lcerl
