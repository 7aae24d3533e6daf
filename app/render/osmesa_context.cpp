#include "osmesa_context.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

namespace render {

struct OsMesaContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
};

OsMesaContext::OsMesaContext(int width, int height)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl_->context) throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core context");
  impl_->buffer.assign(size_t(width) * height * 4, 0);
  make_current();
  std::string error;
  if (!gl_.load([](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }, &error))
    throw std::runtime_error("OSMesa: " + error);
}

OsMesaContext::~OsMesaContext() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OSMesaMakeCurrent failed");
}

QImage OsMesaContext::image() const {
  gl_.Finish();
  QImage img(width_, height_, QImage::Format_RGBA8888);
  for (int y = 0; y < height_; ++y)
    std::copy_n(impl_->buffer.data() + size_t(height_ - 1 - y) * width_ * 4, size_t(width_) * 4, img.scanLine(y));
  return img.convertToFormat(QImage::Format_RGB32);
}

}  // namespace render
