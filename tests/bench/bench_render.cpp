// bench_render: the headless renderer (OSMesa, llvmpipe here) drawing N grains fitted into
// 1920 x 1080, coloured by a random field. Prints CSV: n,width,height,ms_per_frame, where a frame
// is the GL draw until glFinish (the best of 10 after 2 warm-ups). Read-back to an image with the
// overlay is timed too and reported on stderr.
#include <QGuiApplication>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "bench_common.h"
#include "headless_renderer.h"
#include "pillar/random.h"

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QGuiApplication app(argc, argv);
  bench::check_options(argc, argv, {});  // after Qt took its own options
  const int w = 1920, h = 1080;
  render::HeadlessRenderer renderer(w, h);
  std::printf("n,width,height,ms_per_frame\n");
  for (int n : {1000, 16000, 64000}) {
    pillar::Random rng(1);
    render::Scene s;
    const int cols = int(std::sqrt(n / 2.0));
    for (int k = 0; k < n; ++k) {
      const int r = k / cols, c = k % cols;
      s.xy.push_back(float(0.88 * (c + 0.5 * (r % 2))));
      s.xy.push_back(float(0.88 * r * std::sqrt(3.0) / 2));
      s.radius.push_back(rng.uniform() < 0.5 ? 0.375f : 0.5f);
      s.value.push_back(float(rng.uniform()));
    }
    s.x_min = -0.5f;
    s.x_max = float(0.88 * cols + 0.5);
    s.bar_bottom = -0.5f;
    s.bar_top = s.xy.back() + 0.5f;
    render::ColourScale colours{report::Colormap::Viridis, 0, 1, false, "value"};
    render::Camera2D cam;
    cam.fit(s, w, h, 0.08);
    double best = INFINITY, best_image = INFINITY;
    for (int k = 0; k < 12; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      renderer.render(s, colours, "", false, &cam, false);  // includes the read-back
      const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (k >= 2) best_image = std::min(best_image, total);
    }
    // GL alone: draw + glFinish, no read-back (a second render on the same uploaded scene), with
    // the default path (point sprites for small discs) and, for comparison, quads always.
    render::GrainRenderer gr;
    std::string error;
    gr.init(renderer.gl(), &error);
    gr.upload(s);
    auto time_draw = [&] {
      double b = INFINITY;
      for (int k = 0; k < 12; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        gr.draw(cam, w, h, colours, false);
        renderer.gl().Finish();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (k >= 2) b = std::min(b, ms);
      }
      return b;
    };
    best = time_draw();
    const float default_points = gr.point_sprite_max_px;
    gr.point_sprite_max_px = 0;
    const double quads = time_draw();
    gr.point_sprite_max_px = default_points;
    gr.release();
    std::printf("%d,%d,%d,%.2f\n", n, w, h, best);
    std::fprintf(stderr, "N = %d: quads only %.2f ms (default / quads = %.2f); with upload and read-back %.2f ms; disc %.1f px\n",
                 n, quads, best / quads, best_image, 2 * 0.5 * cam.px_per_D);
    std::fflush(stdout);
  }
  return 0;
}
