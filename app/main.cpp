// pillarlab: the desktop app. Its options are declared in ui/launch_options.cpp (`pillarlab
// --help` lists them, with or without a display); every value is checked there before a window
// opens. `pillarlab --headless <command> ...` is pillarlab-cli (run, render, ...): no display.
#include <QApplication>
#include <QCoreApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>
#include <filesystem>
#include <initializer_list>
#include <variant>
#include <unistd.h>

#include "launch_options.h"
#include "main_window.h"
#include "pillar/errors.h"
#include "pillar/trajectory.h"
#include "qt_messages.h"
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

// Whether any of `options` is on the command line (read before QApplication takes its own).
bool argv_has(int argc, char** argv, std::initializer_list<const char*> options) {
  for (int k = 1; k < argc; ++k)
    for (const char* o : options)
      if (std::string(argv[k]) == o) return true;
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--headless") return exec_headless(argc, argv);
  const auto no_display = ui::no_display_reason(argv_has(argc, argv, {"-platform", "--platform"}));
  if (argv_has(argc, argv, {"--check-display"})) {  // for scripts: pillarlab.sh run picks the GUI or the headless job
    if (no_display) std::fprintf(stderr, "%s\n", qPrintable(*no_display));
    return no_display ? 2 : 0;
  }
  if (const auto& why = no_display) {
    // Without a display QApplication would abort with Qt's plugin message; --help needs none.
    if (argv_has(argc, argv, {"-h", "--help", "--help-all", "-?"})) {
      QCoreApplication core(argc, argv);
      QCommandLineParser parser;
      ui::add_launch_options(parser);
      parser.process(core);  // prints the help and exits
    }
    std::fprintf(stderr, "%s\n", qPrintable(*why));
    return 2;
  }
  QSurfaceFormat format;  // before QApplication (docs/architecture.md)
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
  report::drop_qt_runtime_dir_note();
  QApplication app(argc, argv);
  QApplication::setApplicationName("PillarLab");
  QCommandLineParser parser;
  ui::add_launch_options(parser);
  parser.process(app);  // --help, and unknown options refused with Qt's message
  // Defaults: the fastest setting whose error bench_work_precision found within the noise floor
  // of the study's own settings (docs/model.md §5), or the next tier if none is (WorkPrecisionTable::
  // default_setting: 2 x the floor, 2 %, 5 %); S = 100 without a table.
  pillar::Params defaults;
  defaults.bar_speedup = 100;
  if (const auto best = sim::WorkPrecisionTable::builtin().default_setting()) {
    defaults.bar_speedup = best->speedup;
    defaults.dt_s = best->dt_s;
  }
  const auto read = ui::read_launch_options(parser, defaults);
  if (const auto* why = std::get_if<QString>(&read)) {
    std::fprintf(stderr, "pillarlab: %s\n", qPrintable(*why));
    return 2;
  }
  const ui::LaunchOptions& o = std::get<ui::LaunchOptions>(read);
  if (!o.trajectory.isEmpty()) {
    // Said here, with the reader's reason, rather than after a window has opened on nothing.
    try {
      if (pillar::TrajectoryReader(o.trajectory.toStdString()).frame_count() == 0)
        throw pillar::FileError("'" + o.trajectory.toStdString() + "' has no complete frame");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pillarlab: %s\n", e.what());
      return 2;
    }
  }
  const bool play = o.play || !o.screenshot_file.isEmpty();  // a screenshot's steps must run
  ui::MainWindow window(o.params, o.trajectory, play);
  window.set_field(o.field);
  window.set_pause_strain(o.pause_strain);
  window.show();
  if (o.inspect_grain >= 0) window.viewport().select_grain(o.inspect_grain);
  if (o.presentation) window.set_presentation(true);
  window.show_panel(o.panel);
  if (play && o.trajectory.isEmpty()) window.toggle_play();  // (an opened file plays once it is read)
  if (!o.screenshot_file.isEmpty()) {
    const QString file = o.screenshot_file;
    const long steps = o.screenshot_after_steps;
    window.set_prompt_on_close(false);  // it quits by itself once the picture is taken
    auto* poll = new QTimer(&window);
    QObject::connect(poll, &QTimer::timeout, &window, [&window, file, steps, poll] {
      if (!window.viewport().gl_error().isEmpty()) {  // no frame will ever be drawn: say why, do not wait
        poll->stop();
        window.grab().save(file);  // the window, with the reason in its view
        std::fprintf(stderr, "pillarlab: no screenshot of the grains: OpenGL 3.3 is not available (use pillarlab --headless, which renders without it)\n");
        QApplication::exit(1);
        return;
      }
      const sim::Snapshot* s = window.viewport().current();
      // Taken at the step, or where play stopped short of it (the end of a file's playback, the
      // pause strain, the watchdog).
      if (!s || (s->step < steps && window.worker().playing())) return;
      poll->stop();
      QTimer::singleShot(300, &window, [&window, file] {  // one more repaint with the newest frame
        if (!window.grab().save(file)) std::fprintf(stderr, "pillarlab: cannot write the screenshot %s\n", qPrintable(file));
        if (qEnvironmentVariableIsSet("PILLARLAB_DEBUG_VIEW")) window.viewport().grab_with_overlay().save(file + ".view.png");
        QApplication::quit();
      });
    });
    poll->start(100);
  }
  return app.exec();
}
