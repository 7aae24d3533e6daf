// Reads an MP4 back with libavformat, as a player would: the number of video frames it holds,
// or -1 if it does not open as a movie (a file cut off mid-write has no index and does not).
#pragma once
#include <QString>

extern "C" {
#include <libavformat/avformat.h>
}

inline int mp4_video_frames(const QString& path) {
  AVFormatContext* ctx = nullptr;
  if (avformat_open_input(&ctx, path.toLocal8Bit().constData(), nullptr, nullptr) != 0) return -1;
  int frames = -1;
  if (avformat_find_stream_info(ctx, nullptr) >= 0) {
    const int video = av_find_best_stream(ctx, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (video >= 0) {
      frames = 0;
      AVPacket* packet = av_packet_alloc();
      while (av_read_frame(ctx, packet) >= 0) {
        frames += packet->stream_index == video;
        av_packet_unref(packet);
      }
      av_packet_free(&packet);
    }
  }
  avformat_close_input(&ctx);
  return frames;
}
