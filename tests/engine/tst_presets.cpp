// Presets: every file in resources/presets parses and validates; bad ones are refused with the
// line and the reason.
#include <QDir>
#include <QtTest>

#include "pillar/errors.h"
#include "pillar/preset.h"

class TstPresets : public QObject {
  Q_OBJECT
 private slots:
  void shippedPresetsAreValid() {
    const QDir dir(PILLAR_PRESET_DIR);
    const QStringList files = dir.entryList({"*.preset"}, QDir::Files);
    QVERIFY(files.size() >= 5);
    for (const QString& file : files) {
      QFile f(dir.filePath(file));
      QVERIFY(f.open(QIODevice::ReadOnly));
      const pillar::Preset p = pillar::parse_preset(f.readAll().toStdString());
      QVERIFY2(!p.name.empty(), qPrintable(file + " has no name"));
    }
  }

  void valuesAreApplied() {
    const auto p = pillar::parse_preset("name = test\n# comment\nmu-g = 0   # off\nn = 2000\nlever-arm = radius\n");
    QCOMPARE(p.name, std::string("test"));
    QCOMPARE(p.params.mu_grain, 0.0);
    QCOMPARE(p.params.n_grains, 2000);
    QCOMPARE(p.params.lever_arm, pillar::LeverArm::Radius);
    QCOMPARE(p.params.mu_substrate, 0.23);  // untouched: the study's
  }

  void badPresetsAreExplained_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("says");
    QTest::newRow("unknown key") << "mu-g = 0.1\nfriction = 3" << "line 2: unknown parameter";
    QTest::newRow("not a number") << "kn = stiff" << "expects a number";
    QTest::newRow("no equals") << "kn 10" << "expected 'key = value'";
    QTest::newRow("out of range") << "mu-g = 9" << "allowed";
  }
  void badPresetsAreExplained() {
    QFETCH(QString, text);
    QFETCH(QString, says);
    try {
      pillar::parse_preset(text.toStdString());
      QFAIL("accepted");
    } catch (const pillar::ParamError& e) {
      QVERIFY2(QString(e.what()).contains(says), e.what());
    }
  }
};

QTEST_APPLESS_MAIN(TstPresets)
#include "tst_presets.moc"
