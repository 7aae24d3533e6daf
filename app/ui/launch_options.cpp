#include "launch_options.h"

#include <QStringList>
#include <cstdlib>
#include <optional>

#include "pillar/errors.h"
#include "pillar/packing.h"
#include "x_display_probe.h"

namespace ui {

namespace {
const QStringList kPanels{"plots", "parameters", "inspector"};

// Whole numbers only: "1e3" or "12.5" grains would otherwise become 0 or be cut silently.
std::optional<long long> whole_number(const QString& text) {
  bool ok = false;
  const long long v = text.trimmed().toLongLong(&ok);
  if (!ok) return std::nullopt;
  return v;
}

std::optional<double> real_number(const QString& text) {
  bool ok = false;
  const double v = text.trimmed().toDouble(&ok);
  if (!ok) return std::nullopt;
  return v;
}

QString not_a_number(const QString& option, const QString& got, const QString& wanted) {
  return QString("--%1: '%2' is not %3").arg(option, got, wanted);
}
}  // namespace

void add_launch_options(QCommandLineParser& parser) {
  parser.setApplicationDescription("PillarLab: a granular pillar compressed by a bar, simulated and drawn live.\n"
                                   "`pillarlab --headless <command> ...` runs pillarlab-cli instead (no display).");
  parser.addHelpOption();
  parser.addPositionalArgument("trajectory", "a trajectory (.h5) to open for playback instead of a new packing", "[run.h5]");
  parser.addOptions({
      {"n", QString("number of grains (%1 to %2; the study's pillar has 1000)").arg(pillar::kPackingMinGrains).arg(pillar::kPackingMaxGrains), "N", "1000"},
      {"seed", "packing seed (a whole number from 0)", "S", "1"},
      {"speedup", "bar speed-up S over v_c (default: the fastest within the noise floor)", "S"},
      {"dt", "time step in s (default: the fastest within the noise floor)", "DT"},
      {"play", "start compressing at once"},
      {"field", "colour field: " + render::field_names().join(", "), "NAME", "v"},
      {"panel", "the side panel to show: " + kPanels.join(", "), "NAME", "plots"},
      {"inspect", "select grain K (0 to N-1) for the inspector", "K"},
      {"presentation", "start in presentation mode (full screen, view and curve side by side)"},
      {"screenshot", "grab the window to FILE once --after-steps steps have run, then quit", "FILE"},
      {"after-steps", "steps before the screenshot (a whole number from 0)", "K", "300"},
      {"pause-at", QString("Play pauses at this strain (0: never; default %1, where the study stops)").arg(sim::kDefaultPauseStrain),
       "E", QString::number(sim::kDefaultPauseStrain)},
      {"check-display", "only say whether a window can open here: exit 0 if so, else why (exit 2)"},
  });
}

std::variant<LaunchOptions, QString> read_launch_options(const QCommandLineParser& parser,
                                                         const pillar::Params& defaults) {
  LaunchOptions o;
  o.params = defaults;
  const auto n = whole_number(parser.value("n"));
  if (!n)
    return not_a_number("n", parser.value("n"),
                        QString("a whole number of grains (%1 to %2)").arg(pillar::kPackingMinGrains).arg(pillar::kPackingMaxGrains));
  try {
    pillar::check_packing_size(*n);  // the app always packs its first pillar
  } catch (const pillar::ParamError& e) {
    return QString::fromUtf8(e.what());
  }
  o.params.n_grains = int(*n);
  const auto seed = whole_number(parser.value("seed"));
  if (!seed || *seed < 0) return not_a_number("seed", parser.value("seed"), "a whole number from 0");
  o.params.seed = std::uint64_t(*seed);
  if (parser.isSet("speedup")) {
    const auto s = real_number(parser.value("speedup"));
    if (!s) return not_a_number("speedup", parser.value("speedup"), "a number (the bar speed over v_c, e.g. 100)");
    o.params.bar_speedup = *s;
  }
  if (parser.isSet("dt")) {
    const auto dt = real_number(parser.value("dt"));
    if (!dt) return not_a_number("dt", parser.value("dt"), "a time step in seconds (e.g. 1e-5)");
    o.params.dt_s = *dt;
  }
  try {
    pillar::validate(o.params);  // the other ranges and the dt limit, with the engine's own messages
  } catch (const pillar::ParamError& e) {
    return QString::fromUtf8(e.what());
  }
  const auto field = render::field_from_name(parser.value("field"));
  if (!field) return QString("--field: unknown colour field '%1'; one of: %2").arg(parser.value("field"), render::field_names().join(", "));
  o.field = *field;
  const QString panel = parser.value("panel").toLower();
  if (!kPanels.contains(panel)) return QString("--panel: unknown panel '%1'; one of: %2").arg(parser.value("panel"), kPanels.join(", "));
  o.panel = panel;
  if (parser.isSet("inspect")) {
    const auto k = whole_number(parser.value("inspect"));
    if (!k) return not_a_number("inspect", parser.value("inspect"), "a grain index");
    if (*k < 0 || *k >= o.params.n_grains)
      return QString("--inspect: grain %1 does not exist; allowed: 0 to %2").arg(*k).arg(o.params.n_grains - 1);
    o.inspect_grain = int(*k);
  }
  const auto after = whole_number(parser.value("after-steps"));
  if (!after || *after < 0) return not_a_number("after-steps", parser.value("after-steps"), "a whole number of steps from 0");
  o.screenshot_after_steps = long(*after);
  o.screenshot_file = parser.value("screenshot");
  if (parser.isSet("screenshot") && o.screenshot_file.isEmpty()) return QString("--screenshot needs a file name (e.g. view.png)");
  const auto pause = real_number(parser.value("pause-at"));
  if (!pause || *pause < 0 || *pause > sim::kMaxPauseStrain)
    return not_a_number("pause-at", parser.value("pause-at"), QString("a strain from 0 (never) to %1").arg(sim::kMaxPauseStrain));
  o.pause_strain = (o.screenshot_file.isEmpty() || parser.isSet("pause-at")) ? *pause : 0.0;
  const QStringList files = parser.positionalArguments();
  if (files.size() > 1) return QString("one trajectory at a time, got %1 files: %2").arg(files.size()).arg(files.join(", "));
  if (!files.isEmpty()) o.trajectory = files.front();
  o.play = parser.isSet("play");
  o.presentation = parser.isSet("presentation");
  return o;
}

std::optional<QString> no_display_reason(bool argv_has_platform) {
  const auto value = [](const char* name) {
    const char* v = std::getenv(name);
    return std::string(v ? v : "");
  };
  if (argv_has_platform || !value("QT_QPA_PLATFORM").empty() || !value("WAYLAND_DISPLAY").empty()) return std::nullopt;
  const std::string display = value("DISPLAY");
  const QString instead =
      "  Start it from a desktop session, or under a virtual one: xvfb-run -a pillarlab\n"
      "  Without any display: pillarlab --headless run --n 1000 --strain 0.05 --speedup 100 --out pillar.h5\n"
      "  (the same as pillarlab-cli; `pillarlab --headless --help` lists its commands).";
  if (display.empty())
    return "pillarlab: no display to open the window on ($DISPLAY and $WAYLAND_DISPLAY are not set).\n" + instead;
  if (probe_x_display(display) == XAnswer::Silent)
    return QString("pillarlab: $DISPLAY is '%1', but no X server answers there (a closed ssh -X session or a "
                   "stopped Xvfb?).\n").arg(QString::fromStdString(display)) + instead;
  return std::nullopt;
}

}  // namespace ui
