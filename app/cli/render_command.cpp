// `render`: frames of a saved trajectory through OSMesa (no display) to PNG files and/or an MP4,
// with the same renderer, colours, colour bar and scale bar as the window.
#include <QApplication>
#include <QDir>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli_args.h"
#include "output_paths.h"
#include "commands.h"
#include "headless_renderer.h"
#include "mp4_writer.h"
#include "pillar/errors.h"
#include "progress_bar.h"
#include "scene_builder.h"
#include "stop_signals.h"
#include "trajectory_index.h"

namespace cli {

namespace {
const char* kRenderHelp = R"(usage: pillarlab-cli render <run.h5> [options]

Renders every frame of a trajectory with no display (OSMesa, llvmpipe), to PNG and/or MP4.

  --field <name>       species, v (mean speed, v_c), j2 (v_c/R), d2min (R^2), fn, ft (m g mu),
                       friction (m_i g mu); default v
  --frames <dir>       write frame_00000.png, ... into this folder
  --movie <file.mp4>   write an H.264 movie
  --fps <n>            movie frame rate (default 25)
  --width <px> --height <px>   frame size (default 1920 x 1080; even numbers for movies)
  --colormap <name>    viridis (default), magma, gray
  --range <lo,hi>      fixed colour range (default: automatic, from the middle frame)
  --log                logarithmic colour scale (default for d2min)
  --chains             draw force chains (width proportional to F_n)
  --interval <tau>     interval of v, j2 and d2min in R/v_c (default 2/15)
)";
}  // namespace

void ensure_gui_application();  // report_command.cpp

int render_command(const std::vector<std::string>& words) {
  Args args(words, {"help", "quiet", "log", "chains"});
  if (args.flag("help")) {
    std::cout << kRenderHelp;
    return 0;
  }
  args.check_known({"field", "frames", "movie", "fps", "width", "height", "colormap", "range", "interval"}, false);
  if (args.positional().size() != 1) throw UsageError("render takes one trajectory file (see --help)");
  if (!args.has("frames") && !args.has("movie")) throw UsageError("render needs --frames <dir> and/or --movie <file.mp4>");
  const auto field = render::field_from_name(QString::fromStdString(args.get("field").value_or("v")));
  if (!field)
    throw UsageError("unknown --field '" + args.get("field").value_or("") + "'; one of: " +
                     render::field_names().join(", ").toStdString());
  const int width = args.whole_number("width", 1920, 64, 8192), height = args.whole_number("height", 1080, 64, 8192);
  const int fps = args.whole_number("fps", 25, 1, 120);
  refuse_clashing_paths({{"trajectory", args.positional()[0]}},
                        {{"--movie", args.get("movie").value_or("")}, {"--frames", args.get("frames").value_or("")}});
  ensure_gui_application();
  TrajectoryIndex index(args.positional()[0]);
  const double tau = args.has("interval") ? parse_fraction(*args.get("interval")) : 2.0 / 15;
  std::int64_t m = 0;
  if (*field == render::Field::Speed || render::field_needs_interval(*field)) {
    try {
      m = index.frames_apart(tau, "this field");
    } catch (const pillar::ParamError& e) {
      if (render::field_needs_interval(*field)) throw;
      m = 0;  // the speed falls back to the instantaneous |v|
      std::cerr << "note: " << e.what() << "; using the instantaneous speed\n";
    }
  }
  const std::int64_t last = index.frame_count() - 1 - m;
  if (last < 0) throw pillar::ParamError("the trajectory is shorter than one interval of this field");
  auto scene_at = [&](std::int64_t k) {
    return render::build_scene(index.frame(k), m > 0 ? &index.frame(k + m) : nullptr, *field, args.flag("chains"));
  };
  const bool log = args.flag("log") || render::field_prefers_log(*field);
  const auto cmap = report::colormap_from_name(QString::fromStdString(args.get("colormap").value_or("viridis")));
  render::ColourScale colours = render::auto_colours(scene_at(last / 2), *field, cmap, log);
  if (auto range = args.get("range")) {
    const auto v = parse_list(*range);
    if (v.size() != 2 || !(v[1] > v[0]) || (log && v[0] <= 0)) throw UsageError("--range takes lo,hi with hi > lo (and lo > 0 for --log)");
    colours.lo = float(v[0]);
    colours.hi = float(v[1]);
  }
  render::HeadlessRenderer renderer(width, height);
  std::unique_ptr<render::Mp4Writer> movie;
  if (auto path = args.get("movie")) movie = std::make_unique<render::Mp4Writer>(*path, width, height, fps);
  const QString dir = QString::fromStdString(args.get("frames").value_or(""));
  if (!dir.isEmpty() && !QDir().mkpath(dir)) throw pillar::FileError("cannot create folder '" + dir.toStdString() + "'");
  // One camera for the whole movie: fitted to the last frame, where the pillar is widest.
  render::Camera2D camera;
  camera.fit(scene_at(last), width, height, 0.08);
  ProgressBar bar("rendering", !args.flag("quiet"));
  install_stop_signals();  // Ctrl-C: the movie is closed with the frames so far, still playable
  std::int64_t rendered = 0;
  for (std::int64_t k = 0; k <= last && !stop_requested(); ++k, ++rendered) {
    const QString caption = QString("strain %1").arg(index.strain_of(k), 0, 'f', 4);
    const QImage image = renderer.render(scene_at(k), colours, caption, args.flag("chains"), &camera);
    if (!dir.isEmpty()) {
      const QString file = QString("%1/frame_%2.png").arg(dir).arg(k, 5, 10, QChar('0'));
      if (!image.save(file)) throw pillar::FileError("cannot write '" + file.toStdString() + "'");
    }
    if (movie) movie->add(image);
    bar.update(double(k + 1), double(last + 1));
  }
  if (movie) movie->finish();
  if (stop_requested()) {
    bar.finish();
    std::cerr << "interrupted after " << rendered << " of " << last + 1 << " frames"
              << (movie ? "; the movie '" + *args.get("movie") + "' holds them and plays" : std::string()) << "\n";
    return 130;
  }
  bar.finish(args.flag("quiet") ? "" : "rendered " + std::to_string(last + 1) + " frames");
  return 0;
}

}  // namespace cli
