#include "run_movie.h"

#include <QString>

#include "cli_args.h"
#include "headless_renderer.h"
#include "mp4_writer.h"
#include "scene_builder.h"

namespace cli {

void ensure_gui_application();  // report_command.cpp

RunMovie::RunMovie(const std::string& path, const std::string& field, int fps) {
  const auto f = render::field_from_name(QString::fromStdString(field));
  if (!f) throw UsageError("unknown --field '" + field + "'; one of: species, v, fn, ft, friction");
  if (render::field_needs_interval(*f))
    throw UsageError("--field " + field + " needs an interval between frames: run first, then use 'pillarlab-cli render'");
  if (fps < 1 || fps > 120) throw UsageError("--fps must lie in 1 .. 120");
  field_ = int(*f);
  ensure_gui_application();
  renderer_ = std::make_unique<render::HeadlessRenderer>(1280, 720);
  movie_ = std::make_unique<render::Mp4Writer>(path, 1280, 720, fps);
}

RunMovie::~RunMovie() = default;

void RunMovie::add(const pillar::World& world) {
  const pillar::WorldState s = world.state();
  const render::Field field = render::Field(field_);
  const render::Scene scene = render::build_scene(s, nullptr, field, false);
  render::Camera2D cam;
  if (!camera_set_) {
    // Fit once, with room for the pillar to spread to twice its width.
    render::Scene wide = scene;
    const float w = wide.x_max - wide.x_min;
    wide.x_min -= 0.5f * w;
    wide.x_max += 0.5f * w;
    cam.fit(wide, 1280, 720, 0.05);
    camera_[0] = cam.centre_x;
    camera_[1] = cam.centre_y;
    camera_[2] = cam.px_per_D;
    camera_set_ = true;
  }
  cam.centre_x = camera_[0];
  cam.centre_y = camera_[1];
  cam.px_per_D = camera_[2];
  const render::ColourScale colours = render::auto_colours(scene, field, report::Colormap::Viridis, false);
  const QString caption = QString("strain %1").arg(world.strain(), 0, 'f', 4);
  movie_->add(renderer_->render(scene, colours, caption, false, &cam));
}

}  // namespace cli
