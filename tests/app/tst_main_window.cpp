// The real window under Xvfb (QOpenGLWidget needs a display: docs/architecture.md): it runs a few hundred
// steps and draws them; the screenshot is not blank; a bad parameter is refused in the panel.
#include <QFileDialog>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QToolBar>
#include <QtTest>
#include <set>

#include "main_window.h"
#include "parameter_panel.h"
#include "pillar/packing.h"
#include "pillar/trajectory.h"
#include "pillar/world.h"
#include "plot_panel.h"
#include "campaign_dialog.h"
#include "campaign_folder.h"
#include <QTableWidget>

namespace {
pillar::Params small_run() {
  pillar::Params p;
  p.n_grains = 200;
  p.bar_speedup = 100;
  return p;
}
// A trajectory of `frames` frames of the small run, 200 steps apart.
void write_small_trajectory(const QString& file, int frames) {
  const pillar::Params p = small_run();
  pillar::World world(p, pillar::generate_packing(pillar::packing_options_for(p), p.diameter_large_m));
  pillar::TrajectoryWriter out(file.toStdString(), world);
  for (int f = 0; f < frames; ++f) {
    out.write_frame(world);
    world.advance(200);
  }
}
// Calls `act` on the next modal dialog of type T once it is shown and its own event loop runs
// (seen on two polls in a row: accepting it between show() and exec() would be lost).
template <class T>
void when_shown(std::function<void(T*)> act) {
  auto* poll = new QTimer;
  auto seen = std::make_shared<int>(0);
  QObject::connect(poll, &QTimer::timeout, [poll, act, seen] {
    auto* dialog = qobject_cast<T*>(QApplication::activeModalWidget());
    if (!dialog || !dialog->isVisible()) {
      *seen = 0;
      return;
    }
    if (++*seen < 2) return;
    poll->stop();
    poll->deleteLater();
    act(dialog);
  });
  poll->start(50);
}
}  // namespace

class TstMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void runsAndDraws() {
    pillar::Params p;
    p.n_grains = 300;
    p.bar_speedup = 100;
    ui::MainWindow w(p);
    w.resize(1200, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.toggle_play();
    QVERIFY(QTest::qWaitFor([&] { return w.viewport().current() && w.viewport().current()->step > 500; }, 90000));
    w.toggle_play();
    QVERIFY(QTest::qWaitFor([&] { return w.viewport().frames_drawn() > 2 && w.plots().sample_count() > 0; }, 30000));
    const QImage shot = w.grab().toImage();
    std::set<QRgb> colours;
    for (int y = 0; y < shot.height(); y += 5)
      for (int x = 0; x < shot.width(); x += 5) colours.insert(shot.pixel(x, y));
    QVERIFY2(colours.size() > 50, qPrintable(QString("only %1 colours: blank?").arg(colours.size())));
    const QImage view = w.viewport().grab_with_overlay();
    QVERIFY(!view.isNull());
    // The GL view itself has the viridis colours of the grains, not just the background.
    int coloured = 0;
    for (int y = 0; y < view.height(); y += 4)
      for (int x = 0; x < view.width(); x += 4) {
        const QColor c = view.pixelColor(x, y);
        coloured += c.saturation() > 80;
      }
    QVERIFY2(coloured > 100, "the grains were not drawn");
    QVERIFY(w.export_view(QDir::tempPath() + "/pillarlab_view_test.png", 1600, 1000));
    // The live plots as SVG (also PDF and PNG): a vector file with the stress axis label in it.
    QVERIFY(w.plots().save(QDir::tempPath() + "/pillarlab_plots_test", "svg"));
    QFile svg(QDir::tempPath() + "/pillarlab_plots_test_stress.svg");
    QVERIFY(svg.open(QIODevice::ReadOnly));
    const QByteArray text = svg.readAll();
    QVERIFY(text.contains("<svg") && text.size() > 2000);
  }

  // Reset (or Apply, or a preset) is undoable: Edit > Undo restart brings the run back with
  // its curves; the new run's curves come back with Redo.
  void resetIsUndoneWithItsCurves() {
    pillar::Params p;
    p.n_grains = 200;
    p.bar_speedup = 100;
    ui::MainWindow w(p);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(!w.undo_action().isEnabled());
    w.toggle_play();
    QVERIFY(QTest::qWaitFor([&] { return w.plots().sample_count() > 5; }, 90000));
    w.toggle_play();
    // The paused run's last snapshot and samples arrive: wait until neither changes for 0.5 s
    // (on a loaded machine the hand-over lags the pause).
    std::int64_t step = -1;
    int before = -1;
    for (int k = 0; k < 60 && (step != w.viewport().current()->step || before != w.plots().sample_count()); ++k) {
      step = w.viewport().current()->step;
      before = w.plots().sample_count();
      QTest::qWait(500);
    }
    w.reset_run();
    QVERIFY(QTest::qWaitFor([&] { return w.undo_action().isEnabled() && w.viewport().current()->step == 0; }, 30000));
    QCOMPARE(w.plots().sample_count(), 0);
    QVERIFY2(w.undo_action().text().startsWith("Undo restart"), qPrintable(w.undo_action().text()));
    w.undo_action().trigger();
    QVERIFY(QTest::qWaitFor([&] { return w.viewport().current()->step == step; }, 30000));
    QVERIFY(QTest::qWaitFor([&] { return w.plots().sample_count() == before; }, 5000));
    QVERIFY(w.undo_action().text().startsWith("Redo restart"));
    w.undo_action().trigger();
    QVERIFY(QTest::qWaitFor([&] { return w.viewport().current()->step == 0 && w.plots().sample_count() == 0; }, 30000));
  }

  // Closing a run with unsaved frames asks first: Cancel keeps the window, Save writes the
  // trajectory (through the file dialog) and then closes, Discard closes.
  void closingAsksToSaveUnsavedFrames() {
    const QString path = QDir::tempPath() + "/pillarlab_close_save_test.h5";
    QFile::remove(path);
    {
      ui::MainWindow w(small_run());
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.close());  // nothing recorded after the packing: no question
    }
    ui::MainWindow w(small_run());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.toggle_play();
    QVERIFY(QTest::qWaitFor([&] { return w.unsaved_frames() >= 3; }, 90000));
    QString text;
    when_shown<QMessageBox>([&](QMessageBox* box) {
      text = box->text();
      box->button(QMessageBox::Cancel)->click();
    });
    QVERIFY(!w.close());
    QVERIFY2(text.contains("no save has written"), qPrintable(text));
    QVERIFY(w.isVisible() && !w.worker().playing());  // paused while asked, and still there
    const int frames = w.unsaved_frames();
    when_shown<QMessageBox>([](QMessageBox* box) {
      box->button(QMessageBox::Save)->click();
      when_shown<QFileDialog>([](QFileDialog* dialog) {  // then the file dialog, as a user types
        auto* name = dialog->findChild<QLineEdit*>("fileNameEdit");
        QVERIFY(name);
        name->setText(QDir::tempPath() + "/pillarlab_close_save_test.h5");
        QTest::keyClick(name, Qt::Key_Return);
      });
    });
    QVERIFY(!w.close());  // not yet: the engine saves first
    QVERIFY(QTest::qWaitFor([&] { return !w.isVisible(); }, 30000));
    pillar::TrajectoryReader saved(path.toStdString());
    QCOMPARE(int(saved.frame_count()), frames + 1);  // with the packing's frame
    QCOMPARE(w.unsaved_frames(), 0);
  }

  void discardClosesAtOnce() {
    ui::MainWindow w(small_run());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.toggle_play();
    QVERIFY(QTest::qWaitFor([&] { return w.unsaved_frames() >= 1; }, 90000));
    when_shown<QMessageBox>([](QMessageBox* box) { box->button(QMessageBox::Discard)->click(); });
    QVERIFY(w.close());
  }

  // With no pillar to draw, the view says why: while the first packing runs, and after it was
  // cancelled (with the Cancel button beside its progress bar) how to get one.
  void aViewWithoutAPillarSaysWhy() {
    pillar::Params p;
    p.n_grains = 64000;  // a long packing
    ui::MainWindow w(p);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(QTest::qWaitFor([&] { return w.viewport().placeholder().startsWith("Generating the packing"); }, 30000));
    auto* cancel = w.statusBar()->findChild<QPushButton*>("cancel_packing");
    QVERIFY(cancel && cancel->isVisible() && cancel->text() == "Cancel");
    QVERIFY(!w.statusBar()->findChild<QPushButton*>("cancel_file")->isVisible());  // a save's or an open's
    QTest::mouseClick(cancel, Qt::LeftButton);
    QVERIFY(QTest::qWaitFor([&] { return w.viewport().placeholder().startsWith("No pillar"); }, 10000));
    QVERIFY(w.viewport().placeholder().contains("Apply and restart"));
    QVERIFY(!cancel->isVisible());
    QVERIFY(!w.viewport().current());
  }

  // A trajectory dragged from a file manager onto the window opens for playback with every
  // frame; anything else dragged (two files, a text file) is not taken.
  void aDroppedTrajectoryOpens() {
    const QString file = QDir::tempPath() + "/pillarlab_drop_test.h5";
    write_small_trajectory(file, 4);
    ui::MainWindow w(small_run());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(QTest::qWaitFor([&] { return w.viewport().current(); }, 60000));
    auto drop = [&](const QList<QUrl>& urls) {
      QMimeData mime;
      mime.setUrls(urls);
      const QPoint at = w.rect().center();
      QDragEnterEvent enter(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(&w, &enter);
      if (!enter.isAccepted()) return false;
      QDropEvent dropped(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(&w, &dropped);
      return dropped.isAccepted();
    };
    QVERIFY(w.acceptDrops());  // else the window system never offers the drop
    QVERIFY(!drop({QUrl::fromLocalFile(file), QUrl::fromLocalFile(file)}));
    QVERIFY(!drop({QUrl::fromLocalFile(QDir::tempPath() + "/notes.txt")}));
    QVERIFY(QTest::qWaitFor([&] { return w.windowTitle() == "PillarLab — N = 200, seed 1"; }, 5000));
    w.toggle_play();  // a live run playing: the file opens paused, and the Play button says so
    QVERIFY(drop({QUrl::fromLocalFile(file)}));
    QVERIFY(QTest::qWaitFor([&] { return w.timeline_frames() == 4; }, 30000));
    QAction* play = nullptr;
    for (QToolBar* bar : w.findChildren<QToolBar*>())
      for (QAction* a : bar->actions())
        if (a->isCheckable() && (a->text() == "Play" || a->text() == "Pause")) play = a;
    QVERIFY(play);
    QVERIFY(QTest::qWaitFor([&] { return !play->isChecked() && play->text() == "Play"; }, 5000));
    // The open's progress bar and its Cancel button are gone with its end.
    QVERIFY(QTest::qWaitFor([&] { return !w.statusBar()->findChild<QPushButton*>("cancel_file")->isVisible(); }, 5000));
    QVERIFY(!w.statusBar()->findChild<QProgressBar*>()->isVisible());
    QVERIFY(!w.worker().playing());
    QFile::remove(file);
  }

  // File > Open campaign: the runs in a table with their state on disk; "Open run" plays one
  // back. A bad campaign file and a campaign without runs on disk are refused with the reason.
  void aCampaignShowsItsRunsAndOpensOne() {
    QTemporaryDir dir;
    const QString file = dir.path() + "/class.campaign";
    {
      QFile f(file);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("name = class\nstrain = 0.2\nn = 200\nspeedup = 100\nvary seed = 1, 2\n");
    }
    ui::MainWindow w(small_run());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QString error;
    QVERIFY(!w.show_campaign(file, {}, &error));
    QVERIFY2(error.contains("no folder of runs of campaign 'class'"), qPrintable(error));
    const cli::Campaign campaign = cli::read_campaign(file.toStdString());
    cli::CampaignFolder(dir.path().toStdString() + "/class", campaign).open_or_check();
    write_small_trajectory(dir.path() + "/class/seed1.h5", 4);
    ui::CampaignDialog* dialog = w.show_campaign(file, {}, &error);
    QVERIFY2(dialog, qPrintable(error));
    QTableWidget& table = dialog->table();
    QCOMPARE(table.rowCount(), 2);
    QCOMPARE(table.item(0, 0)->text(), QString("seed1"));
    QCOMPARE(table.item(0, 6)->text(), QString("partial"));
    QCOMPARE(table.item(1, 6)->text(), QString("not started"));
    QPushButton* open = nullptr;
    for (QPushButton* b : dialog->findChildren<QPushButton*>())
      if (b->text() == "Open run") open = b;
    QVERIFY(open);
    table.selectRow(1);
    QVERIFY(!open->isEnabled());  // nothing on disk to open
    table.selectRow(0);
    QVERIFY(open->isEnabled());
    open->click();
    QVERIFY(QTest::qWaitFor([&] { return w.timeline_frames() == 4; }, 30000));
    QCOMPARE(w.windowTitle(), QString("PillarLab — seed1.h5 (N = 200, playback)"));
    {
      QFile f(file);
      QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
      f.write("strain = 0.2\nvary seed =\n");
    }
    QVERIFY(!w.show_campaign(file, {}, &error));
    QVERIFY2(error.contains("class.campaign:2: 'vary seed' has no values"), qPrintable(error));
  }

  // `pillarlab run.h5`: the file opens for playback and no packing is made (N = 64000 here
  // would take minutes).
  void aTrajectoryNamedAtLaunchOpensWithoutAPacking() {
    const QString file = QDir::tempPath() + "/pillarlab_launch_test.h5";
    write_small_trajectory(file, 3);
    pillar::Params unused;
    unused.n_grains = 64000;
    ui::MainWindow w(unused, file);
    QSignalSpy packing(&w.worker(), &sim::SimWorker::packing_progress);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(QTest::qWaitFor([&] { return w.timeline_frames() == 3; }, 30000));
    QVERIFY(packing.isEmpty());
    QCOMPARE(w.worker().params().n_grains, 200);  // the file's
    QCOMPARE(w.windowTitle(), QString("PillarLab — pillarlab_launch_test.h5 (N = 200, playback)"));
    QFile::remove(file);
  }

  void presetsAreOffered() {
    ui::MainWindow w(pillar::Params{});
    QMenu* presets = nullptr;
    for (QAction* a : w.menuBar()->actions())
      if (a->text().contains("Presets")) presets = a->menu();
    QVERIFY(presets);
    int enabled = 0;
    for (QAction* a : presets->actions()) enabled += a->isEnabled();
    QCOMPARE(enabled, 5);
  }

  // Presentation mode: full screen, large fonts, the view and the curves in two halves.
  void presentationPutsViewAndCurveSideBySide() {
    ui::MainWindow w(pillar::Params{});
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QAction* presentation = nullptr;
    for (QAction* menu : w.menuBar()->actions())
      if (menu->menu())
        for (QAction* a : menu->menu()->actions())
          if (a->text().contains("Presentation")) presentation = a;
    QVERIFY(presentation);
    presentation->trigger();
    QVERIFY(QTest::qWaitFor([&] {
      const int total = w.width();
      return w.plots().isVisible() && w.viewport().width() > 0.4 * total && w.plots().width() > 0.4 * total;
    }, 5000));
    QVERIFY(QApplication::font().pointSizeF() >= 14);
    presentation->trigger();
    QVERIFY(QTest::qWaitFor([&] { return QApplication::font().pointSizeF() < 14; }, 5000));
  }

  void badInputIsRefusedInPlace() {
    ui::MainWindow w(pillar::Params{});
    ui::ParameterPanel& panel = w.parameters();
    panel.set_text("mu-g", "7");
    QString why;
    QVERIFY(!panel.edited(&why));
    QVERIFY2(why.contains("mu_g") && why.contains("allowed"), qPrintable(why));
    QVERIFY(!panel.apply_enabled());
    panel.set_text("mu-g", "0.1");
    QVERIFY(panel.apply_enabled());
    // validate() allows N = 10 (a given packing), but a new N means a new packing: refused here,
    // not later on the engine thread.
    panel.set_text("n", "10");
    QVERIFY(!panel.edited(&why));
    QVERIFY2(why.contains("50 to 200000"), qPrintable(why));
    QVERIFY(!panel.apply_enabled());
    panel.set_text("n", "1000");
    QVERIFY(panel.apply_enabled());
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat f;
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  QSurfaceFormat::setDefaultFormat(f);
  QApplication app(argc, argv);
  TstMainWindow t;
  return QTest::qExec(&t, argc, argv);
}
#include "tst_main_window.moc"
