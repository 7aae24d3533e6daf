// The desktop app's command line: the options, their reading and their checks. Kept apart from
// main() so that every refusal can be tested without a window.
#pragma once
#include <QCommandLineParser>
#include <QString>
#include <variant>

#include "pillar/params.h"
#include "scene_builder.h"

namespace ui {

struct LaunchOptions {
  pillar::Params params;  // the first run, validated
  render::Field field = render::Field::Speed;
  QString panel = "plots";  // plots, parameters or inspector
  bool play = false;
  bool presentation = false;
  int inspect_grain = -1;  // -1: none selected
  QString screenshot_file;  // empty: no screenshot
  long screenshot_after_steps = 300;
};

// Declares every option (and --help) on `parser`.
void add_launch_options(QCommandLineParser& parser);

// Reads the options of a parser that has parsed the command line. `defaults` holds the first
// run's parameters before any option (the work-precision table's fastest setting). Returns the
// options, or a message that names the bad option, what it got and what is allowed.
std::variant<LaunchOptions, QString> read_launch_options(const QCommandLineParser& parser,
                                                         const pillar::Params& defaults);

// Whether Qt can open a window here: a platform named by QT_QPA_PLATFORM or -platform, or an X11
// or Wayland display. `argv_has_platform` says whether -platform is on the command line.
bool display_available(bool argv_has_platform);

// The message for a start without a display: what is missing and what to run instead.
QString no_display_message();

}  // namespace ui
