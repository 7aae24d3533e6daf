// The renderer in an OSMesa context: a Scene in, a QImage with the overlay out. Same GL code,
// colours, colour bar and scale bar as the window.
#pragma once
#include <QImage>
#include <memory>

#include "grain_renderer.h"
#include "osmesa_context.h"

namespace render {

class HeadlessRenderer {
 public:
  HeadlessRenderer(int width, int height);  // throws std::runtime_error without OSMesa
  ~HeadlessRenderer();
  // Draws the scene, fitted into the frame unless `camera` is given, and paints the overlay.
  QImage render(const Scene& scene, const ColourScale& colours, const QString& caption, bool chains,
                const Camera2D* camera = nullptr, bool overlay = true);
  const GlApi& gl() const { return context_.gl(); }

 private:
  OsMesaContext context_;
  GrainRenderer renderer_;
};

}  // namespace render
