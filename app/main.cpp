// pillarlab: the desktop app. Options (all optional):
//   --n N --seed S --speedup S --dt DT   the first run (default: the study's N = 1000 pillar, with
//                                  the fastest dt and S within the noise floor, see README)
//   --play                         start compressing at once
//   --field NAME                   species, v, j2, d2min, fn, ft, friction
//   --inspect K                    select grain K for the inspector
//   --presentation                 start in presentation mode
//   --panel NAME                   plots, parameters or inspector
//   --screenshot FILE --after-steps K   grab the window once K steps have run, then quit
// `pillarlab --headless <command> ...` is pillarlab-cli (run, render, ...): no display is opened.
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>
#include <filesystem>
#include <unistd.h>

#include "main_window.h"
#include "pillar/errors.h"
#include "scene_builder.h"
#include "work_precision_table.h"

namespace {
// Replaces this process with pillarlab-cli from the same directory, before any Qt display code.
int exec_headless(int argc, char** argv) {
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  const std::string cli = (self.parent_path() / "pillarlab-cli").string();
  std::vector<char*> args{const_cast<char*>(cli.c_str())};
  for (int k = 2; k < argc; ++k) args.push_back(argv[k]);
  args.push_back(nullptr);
  execv(cli.c_str(), args.data());
  std::fprintf(stderr, "pillarlab --headless: cannot start %s (%s)\n", cli.c_str(), std::strerror(errno));
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--headless") return exec_headless(argc, argv);
  QSurfaceFormat format;  // before QApplication (design.md)
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QApplication::setApplicationName("PillarLab");
  QCommandLineParser parser;
  parser.addHelpOption();
  parser.addOptions({{"n", "number of grains", "N", "1000"}, {"seed", "packing seed", "S", "1"},
                     {"speedup", "bar speed-up (default: the fastest within the noise floor)", "S"},
                     {"dt", "time step in s (default: the fastest within the noise floor)", "DT"},
                     {"play", "start compressing at once"},
                     {"field", "colour field", "NAME", "v"}, {"screenshot", "grab the window to FILE", "FILE"},
                     {"after-steps", "steps before the screenshot", "K", "300"},
                     {"inspect", "select grain K for the inspector", "K"},
                     {"presentation", "start in presentation mode (full screen, view and curve side by side)"},
                     {"panel", "the side panel to show: plots, parameters or inspector", "NAME", "plots"}});
  parser.process(app);
  pillar::Params p;
  p.n_grains = parser.value("n").toInt();
  p.seed = parser.value("seed").toULongLong();
  // Defaults: the fastest setting whose error bench_work_precision found within the noise floor
  // of the study's own settings (model.md §5), or the next tier if none is (WorkPrecisionTable::
  // default_setting: 2 x the floor, 2 %, 5 %); S = 100 without a table.
  p.bar_speedup = 100;
  if (const auto best = sim::WorkPrecisionTable::builtin().default_setting()) {
    p.bar_speedup = best->speedup;
    p.dt_s = best->dt_s;
  }
  if (parser.isSet("speedup")) p.bar_speedup = parser.value("speedup").toDouble();
  if (parser.isSet("dt")) p.dt_s = parser.value("dt").toDouble();
  try {
    pillar::validate(p);
  } catch (const pillar::ParamError& e) {
    qCritical("%s", e.what());
    return 1;
  }
  ui::MainWindow window(p);
  if (auto f = render::field_from_name(parser.value("field"))) window.set_field(*f);
  window.show();
  if (parser.isSet("inspect")) window.viewport().select_grain(parser.value("inspect").toInt());
  if (parser.isSet("presentation")) window.set_presentation(true);
  window.show_panel(parser.value("panel"));
  if (parser.isSet("play")) window.toggle_play();
  if (parser.isSet("screenshot")) {
    const QString file = parser.value("screenshot");
    const long steps = parser.value("after-steps").toLong();
    if (!parser.isSet("play")) window.toggle_play();
    auto* poll = new QTimer(&window);
    QObject::connect(poll, &QTimer::timeout, &window, [&window, file, steps, poll] {
      const sim::Snapshot* s = window.viewport().current();
      if (!s || s->step < steps) return;
      poll->stop();
      QTimer::singleShot(300, &window, [&window, file] {  // one more repaint with the newest frame
        window.grab().save(file);
        if (qEnvironmentVariableIsSet("PILLARLAB_DEBUG_VIEW")) window.viewport().grab_with_overlay().save(file + ".view.png");
        QApplication::quit();
      });
    });
    poll->start(100);
  }
  return app.exec();
}
