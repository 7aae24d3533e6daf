// The desktop app's command line: the options, their reading and their checks. Kept apart from
// main() so that every refusal can be tested without a window.
#pragma once
#include <QCommandLineParser>
#include <QString>
#include <optional>
#include <variant>

#include "pause_strain.h"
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
  // Play pauses at this strain (0: never); --screenshot alone means never, so that its steps run.
  double pause_strain = sim::kDefaultPauseStrain;
  // A trajectory named on the command line (`pillarlab run.h5`): opened for playback instead of
  // a new packing. Empty: none.
  QString trajectory;
};

// Declares every option (and --help) on `parser`.
void add_launch_options(QCommandLineParser& parser);

// Reads the options of a parser that has parsed the command line. `defaults` holds the first
// run's parameters before any option (the work-precision table's fastest setting). Returns the
// options, or a message that names the bad option, what it got and what is allowed.
std::variant<LaunchOptions, QString> read_launch_options(const QCommandLineParser& parser,
                                                         const pillar::Params& defaults);

// Why Qt cannot open a window here, with what to run instead; nothing when there is a display
// for Qt to try: a platform named by QT_QPA_PLATFORM or -platform (`argv_has_platform`), a
// Wayland display, or an X display whose server answers (x_display_probe.h).
std::optional<QString> no_display_reason(bool argv_has_platform);

}  // namespace ui
