// The desktop app's command line: every bad value is refused before a window opens, with a
// message naming the option, what it got and what is allowed; good values reach the options.
#include <QtTest>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>

#include "launch_options.h"
#include "x_display_probe.h"

namespace {
// A listening socket on an abstract unix name, as an X server opens; -1 if it cannot.
int listening_abstract_socket(const std::string& name) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path + 1, name.data(), name.size());
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  const socklen_t len = socklen_t(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), len) != 0 || ::listen(fd, 4) != 0) return -1;
  return fd;
}

// A listening TCP socket on 127.0.0.1:port, as an X server for a remote display opens; -1 if not.
int listening_tcp_socket(int port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(std::uint16_t(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 4) != 0) return -1;
  return fd;
}

// Parses `args` (without the program name) as pillarlab would.
std::variant<ui::LaunchOptions, QString> read(const QStringList& args) {
  QCommandLineParser parser;
  ui::add_launch_options(parser);
  if (!parser.parse(QStringList{"pillarlab"} + args)) return "parse error: " + parser.errorText();
  return ui::read_launch_options(parser, pillar::Params{});
}

QString refusal(const QStringList& args) {
  const auto r = read(args);
  const QString* why = std::get_if<QString>(&r);
  return why ? *why : QString();
}
}  // namespace

class TstLaunchOptions : public QObject {
  Q_OBJECT
 private slots:
  void defaultsAreTheStudysPillar() {
    const auto r = read({});
    QVERIFY(std::holds_alternative<ui::LaunchOptions>(r));
    const auto& o = std::get<ui::LaunchOptions>(r);
    QCOMPARE(o.params.n_grains, 1000);
    QCOMPARE(o.params.seed, std::uint64_t(1));
    QCOMPARE(o.field, render::Field::Speed);
    QCOMPARE(o.panel, QString("plots"));
    QCOMPARE(o.inspect_grain, -1);
    QVERIFY(o.screenshot_file.isEmpty() && !o.play && !o.presentation);
    QCOMPARE(o.pause_strain, 0.2);  // the study's end
  }

  // `pillarlab run.h5` names a trajectory to open; two are refused.
  void aTrajectoryMayBeNamed() {
    QCOMPARE(std::get<ui::LaunchOptions>(read({})).trajectory, QString());
    QCOMPARE(std::get<ui::LaunchOptions>(read({"runs/a.h5", "--field", "j2"})).trajectory, QString("runs/a.h5"));
    const QString two = refusal({"a.h5", "b.h5"});
    QVERIFY2(two.contains("one trajectory at a time") && two.contains("a.h5, b.h5"), qPrintable(two));
  }

  // A screenshot's steps must run: it pauses at no strain unless asked to.
  void pauseStrainOfAScreenshot() {
    const auto plain = read({"--screenshot", "a.png"});
    const auto asked = read({"--screenshot", "a.png", "--pause-at", "0.05"});
    const auto live = read({"--pause-at", "0"});
    QCOMPARE(std::get<ui::LaunchOptions>(plain).pause_strain, 0.0);
    QCOMPARE(std::get<ui::LaunchOptions>(asked).pause_strain, 0.05);
    QCOMPARE(std::get<ui::LaunchOptions>(live).pause_strain, 0.0);
  }

  void goodValuesReachTheOptions() {
    const auto r = read({"--n", "2000", "--seed", "7", "--speedup", "30", "--dt", "2e-5", "--field", "D2min",
                         "--panel", "Inspector", "--inspect", "1999", "--screenshot", "a.png", "--after-steps", "0",
                         "--play", "--presentation"});
    QVERIFY2(std::holds_alternative<ui::LaunchOptions>(r), qPrintable(refusal({})));
    const auto& o = std::get<ui::LaunchOptions>(r);
    QCOMPARE(o.params.n_grains, 2000);
    QCOMPARE(o.params.seed, std::uint64_t(7));
    QCOMPARE(o.params.bar_speedup, 30.0);
    QCOMPARE(o.params.dt_s, 2e-5);
    QCOMPARE(o.field, render::Field::D2min);
    QCOMPARE(o.panel, QString("inspector"));
    QCOMPARE(o.inspect_grain, 1999);
    QCOMPARE(o.screenshot_file, QString("a.png"));
    QCOMPARE(o.screenshot_after_steps, 0L);
    QVERIFY(o.play && o.presentation);
  }

  void badNumbersAreNamed_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QStringList>("expected");  // every one of these in the message
    QTest::newRow("n text") << QStringList{"--n", "abc"} << QStringList{"--n", "'abc'", "whole number", "50 to 200000"};
    QTest::newRow("n not whole") << QStringList{"--n", "1e3"} << QStringList{"--n", "'1e3'", "whole number"};
    QTest::newRow("n too few to pack") << QStringList{"--n", "10"} << QStringList{"(--n) = 10", "50 to 200000"};
    QTest::newRow("n too many") << QStringList{"--n", "300000"} << QStringList{"(--n) = 300000", "50 to 200000"};
    QTest::newRow("seed negative") << QStringList{"--seed", "-1"} << QStringList{"--seed", "'-1'", "from 0"};
    QTest::newRow("speedup text") << QStringList{"--speedup", "fast"} << QStringList{"--speedup", "'fast'", "number"};
    QTest::newRow("speedup range") << QStringList{"--speedup", "0"} << QStringList{"speed-up", "allowed"};
    QTest::newRow("dt text") << QStringList{"--dt", "1us"} << QStringList{"--dt", "'1us'", "seconds"};
    QTest::newRow("dt unstable") << QStringList{"--dt", "1e-2"} << QStringList{"dt"};
    QTest::newRow("field") << QStringList{"--field", "temperature"}
                           << QStringList{"--field", "'temperature'", "species, v, j2, d2min, fn, ft, friction"};
    QTest::newRow("panel") << QStringList{"--panel", "forces"} << QStringList{"--panel", "'forces'", "plots, parameters, inspector"};
    QTest::newRow("inspect past N") << QStringList{"--n", "100", "--inspect", "100"} << QStringList{"--inspect", "allowed: 0 to 99"};
    QTest::newRow("inspect text") << QStringList{"--inspect", "first"} << QStringList{"--inspect", "'first'"};
    QTest::newRow("after-steps negative") << QStringList{"--after-steps", "-5"} << QStringList{"--after-steps", "'-5'"};
    QTest::newRow("pause-at past 0.9") << QStringList{"--pause-at", "1.5"} << QStringList{"--pause-at", "'1.5'", "0 (never) to 0.9"};
    QTest::newRow("pause-at text") << QStringList{"--pause-at", "end"} << QStringList{"--pause-at", "'end'"};
    QTest::newRow("screenshot empty") << QStringList{"--screenshot", ""} << QStringList{"--screenshot", "file name"};
  }
  void badNumbersAreNamed() {
    QFETCH(QStringList, args);
    QFETCH(QStringList, expected);
    const QString why = refusal(args);
    QVERIFY2(!why.isEmpty(), qPrintable(args.join(' ') + " was accepted"));
    for (const QString& e : expected) QVERIFY2(why.contains(e), qPrintable(QString("'%1' not in: %2").arg(e, why)));
  }

  void displayIsFoundFromTheEnvironment() {
    const QByteArray saved[] = {qgetenv("DISPLAY"), qgetenv("WAYLAND_DISPLAY"), qgetenv("QT_QPA_PLATFORM")};
    qunsetenv("DISPLAY");
    qunsetenv("WAYLAND_DISPLAY");
    qunsetenv("QT_QPA_PLATFORM");
    const auto none = ui::no_display_reason(false);
    const auto with_platform_option = ui::no_display_reason(true);
    // An X server stands in: a socket listening where display :4711 would be.
    const int server = listening_abstract_socket("/tmp/.X11-unix/X4711");
    qputenv("DISPLAY", ":4711.0");
    const auto answering = ui::no_display_reason(false);
    qputenv("DISPLAY", ":4712");  // nobody there
    const auto stale = ui::no_display_reason(false);
    qputenv("WAYLAND_DISPLAY", "wayland-0");
    const auto wayland = ui::no_display_reason(false);
    qunsetenv("WAYLAND_DISPLAY");
    qunsetenv("DISPLAY");
    qputenv("QT_QPA_PLATFORM", "offscreen");
    const auto offscreen = ui::no_display_reason(false);
    const char* names[] = {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"};
    for (int k = 0; k < 3; ++k) saved[k].isNull() ? qunsetenv(names[k]) : qputenv(names[k], saved[k]);
    ::close(server);
    QVERIFY(server >= 0);
    QVERIFY(none && none->contains("$DISPLAY and $WAYLAND_DISPLAY are not set") && none->contains("--headless"));
    QVERIFY(!with_platform_option && !answering && !wayland && !offscreen);
    QVERIFY(stale);
    QVERIFY2(stale->contains("$DISPLAY is ':4712', but no X server answers there") && stale->contains("xvfb-run"), qPrintable(*stale));
  }

  void xDisplaysAreProbedWhereTheyListen() {
    const int server = listening_abstract_socket("/tmp/.X11-unix/X4713");
    QVERIFY(server >= 0);
    QCOMPARE(ui::probe_x_display(":4713"), ui::XAnswer::Answers);
    QCOMPARE(ui::probe_x_display("unix:4713.1"), ui::XAnswer::Answers);
    ::close(server);
    QCOMPARE(ui::probe_x_display(":4713"), ui::XAnswer::Silent);
    QCOMPARE(ui::probe_x_display("127.0.0.1:4714", 500), ui::XAnswer::Silent);  // TCP 10714: nothing
    const int remote = listening_tcp_socket(6000 + 4714);
    QVERIFY(remote >= 0);
    QCOMPARE(ui::probe_x_display("127.0.0.1:4714.0", 500), ui::XAnswer::Answers);
    QCOMPARE(ui::probe_x_display("localhost:4714", 500), ui::XAnswer::Answers);
    ::close(remote);
    QCOMPARE(ui::probe_x_display("/private/tmp/launch-x/org.xquartz:0"), ui::XAnswer::Unknown);
    QCOMPARE(ui::probe_x_display("garbage"), ui::XAnswer::Unknown);
    QCOMPARE(ui::probe_x_display(":99999999999"), ui::XAnswer::Unknown);
  }
};

QTEST_GUILESS_MAIN(TstLaunchOptions)
#include "tst_launch_options.moc"
