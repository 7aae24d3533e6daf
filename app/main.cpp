// pillarlab: the desktop app. Options (all optional):
//   --n N --seed S --speedup S     the first run (default: the study's N = 1000 pillar, S = 100)
//   --play                         start compressing at once
//   --field NAME                   species, v, j2, d2min, fn, ft, friction
//   --screenshot FILE --after-steps K   grab the window once K steps have run, then quit
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>

#include "main_window.h"
#include "pillar/errors.h"
#include "scene_builder.h"

int main(int argc, char** argv) {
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
                     {"speedup", "bar speed-up", "S", "100"}, {"play", "start compressing at once"},
                     {"field", "colour field", "NAME", "v"}, {"screenshot", "grab the window to FILE", "FILE"},
                     {"after-steps", "steps before the screenshot", "K", "300"}});
  parser.process(app);
  pillar::Params p;
  p.n_grains = parser.value("n").toInt();
  p.seed = parser.value("seed").toULongLong();
  p.bar_speedup = parser.value("speedup").toDouble();
  try {
    pillar::validate(p);
  } catch (const pillar::ParamError& e) {
    qCritical("%s", e.what());
    return 1;
  }
  ui::MainWindow window(p);
  if (auto f = render::field_from_name(parser.value("field"))) window.set_field(*f);
  window.show();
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
