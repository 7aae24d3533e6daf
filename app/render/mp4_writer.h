// MP4 (H.264, yuv420p) through the FFmpeg libraries: frames are QImages of one even size.
#pragma once
#include <QImage>
#include <memory>
#include <string>

namespace render {

class Mp4Writer {
 public:
  // Throws std::runtime_error with FFmpeg's reason if the file or the encoder cannot be opened.
  Mp4Writer(const std::string& path, int width, int height, int fps);
  ~Mp4Writer();  // finishes the file
  void add(const QImage& frame);
  void finish();
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
