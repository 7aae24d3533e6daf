// Golden-image tests of the headless renderer (OSMesa): known scenes in each colormap, a log
// scale, force chains and the overlay are compared with reference PNGs in tests/golden/.
// Tolerance: mean absolute channel difference <= 1.0 (of 255) and at most 0.3 % of pixels off by
// more than 48 in any channel (room for rasteriser or font differences between Mesa builds).
// PILLARLAB_REGENERATE_GOLDEN=1 rewrites the references and fails, so it never passes by itself.
#include <QImage>
#include <QtTest>

#include <cmath>

#include "headless_renderer.h"

namespace {
// A 6 x 4 block of alternating large and small grains with values 0 .. 1 (one NaN).
render::Scene block(bool with_chains) {
  render::Scene s;
  int k = 0;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 6; ++col, ++k) {
      const bool small = (row + col) % 2;
      s.xy.push_back(float(col + 0.5 + 0.05 * row));
      s.xy.push_back(float(row + 0.5));
      s.radius.push_back(small ? 0.375f : 0.5f);
      s.value.push_back(k == 7 ? NAN : float(k) / 23.0f);
    }
  s.x_min = 0;
  s.x_max = 6.2f;
  s.bar_bottom = 0;
  s.bar_top = 4;
  if (with_chains)
    for (int c = 0; c < 5; ++c) s.chains.insert(s.chains.end(), {float(c + 0.5), 1.5f, float(c + 1.5), 1.5f, 0.05f * (c + 1)});
  return s;
}

struct Case {
  const char* name;
  report::Colormap map;
  bool log, chains, overlay;
};
const Case kCases[] = {
    {"block_viridis", report::Colormap::Viridis, false, false, false},
    {"block_magma", report::Colormap::Magma, false, false, false},
    {"block_gray", report::Colormap::Gray, false, false, false},
    {"block_log", report::Colormap::Viridis, true, false, false},
    {"block_chains", report::Colormap::Viridis, false, true, false},
    {"block_overlay", report::Colormap::Viridis, false, false, true},
};

QString golden_path(const char* name) { return QString(PILLAR_GOLDEN_DIR) + "/" + name + ".png"; }
}  // namespace

class TstRenderGolden : public QObject {
  Q_OBJECT
 private slots:
  void scenesMatchReferences_data() {
    QTest::addColumn<int>("index");
    for (int k = 0; k < int(std::size(kCases)); ++k) QTest::newRow(kCases[k].name) << k;
  }
  void scenesMatchReferences() {
    QFETCH(int, index);
    const Case& c = kCases[index];
    render::HeadlessRenderer renderer(480, 320);
    render::ColourScale colours{c.map, c.log ? 0.01f : 0.0f, 1.0f, c.log, "value [unit]"};
    const QImage image = renderer.render(block(c.chains), colours, c.overlay ? "caption" : "", c.chains, nullptr, c.overlay);
    if (qEnvironmentVariableIntValue("PILLARLAB_REGENERATE_GOLDEN")) {
      QVERIFY(image.save(golden_path(c.name)));
      QFAIL("references rewritten: inspect them, then run again without PILLARLAB_REGENERATE_GOLDEN");
    }
    const QImage golden = QImage(golden_path(c.name)).convertToFormat(QImage::Format_RGB32);
    QVERIFY2(!golden.isNull(), qPrintable("missing reference " + golden_path(c.name)));
    QCOMPARE(image.size(), golden.size());
    double sum = 0;
    long off = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QRgb a = image.pixel(x, y), b = golden.pixel(x, y);
        const int dr = std::abs(qRed(a) - qRed(b)), dg = std::abs(qGreen(a) - qGreen(b)), db = std::abs(qBlue(a) - qBlue(b));
        sum += (dr + dg + db) / 3.0;
        off += std::max({dr, dg, db}) > 48;
      }
    const double mean = sum / (image.width() * image.height());
    const double fraction = double(off) / (image.width() * image.height());
    if (mean > 1.0 || fraction > 0.003) image.save(QDir::tempPath() + "/" + c.name + "_actual.png");
    QVERIFY2(mean <= 1.0, qPrintable(QString("mean difference %1").arg(mean)));
    QVERIFY2(fraction <= 0.003, qPrintable(QString("%1 % of pixels differ").arg(100 * fraction)));
  }

  // The renderer really draws what it is given: a grain's centre pixel has its colormap colour.
  void centrePixelHasTheColormapColour() {
    render::HeadlessRenderer renderer(200, 200);
    render::Scene s;
    s.xy = {0.0f, 0.0f};
    s.radius = {0.5f};
    s.value = {0.75f};
    s.x_min = -0.5f;
    s.x_max = 0.5f;
    s.bar_bottom = -3;
    s.bar_top = 3;
    render::Camera2D cam;
    cam.centre_x = 0;
    cam.centre_y = 0;
    cam.px_per_D = 60;
    const QImage image = renderer.render(s, {report::Colormap::Viridis, 0, 1, false, ""}, "", false, &cam, false);
    const QColor expected = report::colormap_color(report::Colormap::Viridis, 0.75);
    const QColor got = image.pixelColor(100, 100);
    QVERIFY2(std::abs(got.red() - expected.red()) <= 3 && std::abs(got.green() - expected.green()) <= 3 &&
                 std::abs(got.blue() - expected.blue()) <= 3,
             qPrintable(QString("got %1, expected %2").arg(got.name(), expected.name())));
    QCOMPARE(image.pixelColor(5, 100), QColor(Qt::white));  // background
    QVERIFY(image.pixelColor(100, 100 - 3 * 60 - 6) != QColor(Qt::white));  // the top bar
  }
};

QTEST_MAIN(TstRenderGolden)
#include "tst_render_golden.moc"
