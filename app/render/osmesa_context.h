// An offscreen OpenGL 3.3 core context in system memory (Mesa's llvmpipe), for headless rendering
// with no display. Create, use and destroy it on one thread, and keep it off the Qt GUI thread's
// own GL contexts (docs/architecture.md, "One renderer").
#pragma once
#include <QImage>
#include <memory>
#include <string>

#include "gl_api.h"

namespace render {

class OsMesaContext {
 public:
  // Throws std::runtime_error if no core context can be created.
  OsMesaContext(int width, int height);
  ~OsMesaContext();
  void make_current();
  const GlApi& gl() const { return gl_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // The buffer as an image, rows flipped (OSMesa's buffer is bottom-up).
  QImage image() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GlApi gl_;
  int width_, height_;
};

}  // namespace render
