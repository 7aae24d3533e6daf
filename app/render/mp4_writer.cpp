#include "mp4_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <stdexcept>

namespace render {

namespace {
std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}
}  // namespace

struct Mp4Writer::Impl {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  int width = 0, height = 0, count = 0;
  bool finished = false;

  void drain(AVFrame* f) {
    int r = avcodec_send_frame(codec, f);
    if (r < 0 && r != AVERROR_EOF) throw std::runtime_error("FFmpeg: cannot encode a frame: " + av_error(r));
    while ((r = avcodec_receive_packet(codec, packet)) >= 0) {
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->duration = av_rescale_q(1, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      av_interleaved_write_frame(format, packet);
    }
  }
};

Mp4Writer::Mp4Writer(const std::string& path, int width, int height, int fps) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  av_log_set_level(AV_LOG_ERROR);  // no encoder statistics on the terminal
  m.width = width & ~1;  // yuv420p needs even sizes
  m.height = height & ~1;
  int r = avformat_alloc_output_context2(&m.format, nullptr, "mp4", path.c_str());
  if (r < 0) throw std::runtime_error("FFmpeg: cannot set up '" + path + "': " + av_error(r));
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!codec) throw std::runtime_error("FFmpeg has no H.264 encoder (install libavcodec with libx264)");
  m.stream = avformat_new_stream(m.format, nullptr);
  m.codec = avcodec_alloc_context3(codec);
  m.codec->width = m.width;
  m.codec->height = m.height;
  m.codec->time_base = AVRational{1, fps};
  m.codec->framerate = AVRational{fps, 1};
  m.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  m.codec->gop_size = 2 * fps;
  if (m.format->oformat->flags & AVFMT_GLOBALHEADER) m.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(m.codec->priv_data, "preset", "medium", 0);
  av_opt_set(m.codec->priv_data, "crf", "20", 0);
  if ((r = avcodec_open2(m.codec, codec, nullptr)) < 0) throw std::runtime_error("FFmpeg: cannot open H.264: " + av_error(r));
  avcodec_parameters_from_context(m.stream->codecpar, m.codec);
  m.stream->time_base = m.codec->time_base;
  if ((r = avio_open(&m.format->pb, path.c_str(), AVIO_FLAG_WRITE)) < 0)
    throw std::runtime_error("cannot write '" + path + "': " + av_error(r));
  if ((r = avformat_write_header(m.format, nullptr)) < 0) throw std::runtime_error("FFmpeg: " + av_error(r));
  m.frame = av_frame_alloc();
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = m.width;
  m.frame->height = m.height;
  av_frame_get_buffer(m.frame, 0);
  m.packet = av_packet_alloc();
  m.sws = sws_getContext(m.width, m.height, AV_PIX_FMT_BGRA, m.width, m.height, AV_PIX_FMT_YUV420P, SWS_BICUBIC,
                         nullptr, nullptr, nullptr);
}

void Mp4Writer::add(const QImage& image) {
  Impl& m = *impl_;
  const QImage src = image.convertToFormat(QImage::Format_RGB32).scaled(m.width, m.height);  // BGRA bytes
  av_frame_make_writable(m.frame);
  const uint8_t* planes[1] = {src.constBits()};
  const int strides[1] = {int(src.bytesPerLine())};
  sws_scale(m.sws, planes, strides, 0, m.height, m.frame->data, m.frame->linesize);
  m.frame->pts = m.count++;
  m.drain(m.frame);
}

void Mp4Writer::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  m.drain(nullptr);
  av_write_trailer(m.format);
}

int Mp4Writer::frames() const { return impl_->count; }

Mp4Writer::~Mp4Writer() {
  Impl& m = *impl_;
  try {
    finish();
  } catch (...) {
  }
  sws_freeContext(m.sws);
  av_packet_free(&m.packet);
  av_frame_free(&m.frame);
  avcodec_free_context(&m.codec);
  if (m.format && m.format->pb) avio_closep(&m.format->pb);
  avformat_free_context(m.format);
}

}  // namespace render
