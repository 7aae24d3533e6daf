#include "main_window.h"

#include "campaign_dialog.h"

#include <functional>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDoubleValidator>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QProgressDialog>
#include <QPushButton>
#include <QSlider>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <cmath>
#include <utility>

#include "inspector_panel.h"
#include "pillar/errors.h"
#include "pillar/preset.h"
#include "parameter_panel.h"
#include "plot_panel.h"

// The presets are compiled into this static library: register them once (outside any namespace).
static void init_resources() { Q_INIT_RESOURCE(resources); }

namespace ui {

MainWindow::MainWindow(const pillar::Params& initial, const QString& trajectory, bool play_trajectory,
                       QWidget* parent)
    : QMainWindow(parent) {
  init_resources();
  setWindowTitle("PillarLab");
  setAcceptDrops(true);  // a trajectory dropped on the window opens for playback
  resize(1280, 800);
  worker_ = new sim::SimWorker(this);
  viewport_ = new ViewportWidget(worker_->snapshots(), this);
  // The view with the timeline under it: scrub through the recorded frames, or go live.
  auto* centre = new QWidget;
  auto* column = new QVBoxLayout(centre);
  column->setContentsMargins(0, 0, 0, 0);
  column->addWidget(viewport_, 1);
  auto* row = new QHBoxLayout;
  timeline_ = new QSlider(Qt::Horizontal);
  timeline_->setToolTip("Recorded frames of this run: drag to look back, or click the stress-strain curve");
  timeline_label_ = new QLabel("live");
  timeline_label_->setMinimumWidth(140);
  live_ = new QPushButton("Live");
  live_->setToolTip("Back to the running simulation");
  row->addWidget(new QLabel(" timeline"));
  row->addWidget(timeline_, 1);
  row->addWidget(timeline_label_);
  row->addWidget(live_);
  column->addLayout(row);
  setCentralWidget(centre);
  plots_ = new PlotPanel;
  parameters_ = new ParameterPanel;
  inspector_ = new InspectorPanel;
  auto* tabs = panels_tabs_ = new QTabWidget;
  tabs->addTab(plots_, "Plots");
  tabs->addTab(parameters_, "Parameters");
  tabs->addTab(inspector_, "Inspector");
  auto* dock = panels_dock_ = new QDockWidget("Panels", this);
  dock->setObjectName("panels");
  dock->setWidget(tabs);
  dock->setMinimumWidth(380);
  addDockWidget(Qt::RightDockWidgetArea, dock);
  status_ = new QLabel;
  progress_ = new QProgressBar;
  progress_->setMaximumWidth(220);
  progress_->setVisible(false);
  statusBar()->addWidget(status_, 1);
  statusBar()->addPermanentWidget(progress_);
  // A Cancel button beside the progress bar, shown while its kind of work runs.
  auto cancel_button = [this](const char* name, const QString& tip, std::function<void()> cancel, QString said) {
    auto* b = new QPushButton("Cancel");
    b->setObjectName(name);
    b->setToolTip(tip);
    b->setVisible(false);
    statusBar()->addPermanentWidget(b);
    connect(b, &QPushButton::clicked, this, [this, cancel, said] {
      cancel();
      show_progress_text(said);
    });
    return b;
  };
  cancel_packing_ = cancel_button("cancel_packing", "Stop the new packing; the run goes on as it was",
                                  [this] { worker_->cancel_packing(); }, "packing: cancelling...");
  cancel_file_ = cancel_button("cancel_file",
                               "Stop saving or opening; nothing changes (an existing file and the run on screen stay as they were)",
                               [this] { worker_->cancel_file(); }, "cancelling...");
  build_toolbar();
  build_menus();

  // Engine -> GUI: queued signals (the worker lives on its own thread).
  connect(worker_, &sim::SimWorker::samples_ready, plots_, &PlotPanel::add);
  connect(worker_, &sim::SimWorker::run_reset, this, [this](double, double) {
    plots_->keep_as_previous();
    parameters_->show_params(worker_->params());
    viewport_->fit_view();
  });
  connect(worker_, &sim::SimWorker::run_swapped, this, [this](double, double) {
    play_->setChecked(false);  // the worker paused: the run is back where it was left
    plots_->swap_with_previous();
    parameters_->show_params(worker_->params());
    viewport_->fit_view();
  });
  connect(worker_, &sim::SimWorker::undo_changed, this, [this](const QString& text) {
    undo_->setEnabled(!text.isEmpty());
    undo_->setText(text.isEmpty() ? "Undo restart" : text);
  });
  connect(worker_, &sim::SimWorker::packing_progress, this, [this](double f, const QString& s) {
    progress_->setVisible(f < 1.0);
    cancel_packing_->setVisible(f < 1.0);
    progress_->setValue(int(100 * f));
    show_progress_text("packing: " + s);
    // Seen only while no pillar is drawn (the first packing).
    viewport_->set_placeholder(f < 1.0 ? QString("Generating the packing (%1 %): %2").arg(int(100 * f)).arg(s) : QString());
  });
  connect(worker_, &sim::SimWorker::no_run, this, [this](const QString& why) {
    viewport_->set_placeholder("No pillar: " + why + ".\n"
                               "Apply and restart (Parameters panel) packs one; File > Open trajectory opens a run.");
  });
  connect(worker_, &sim::SimWorker::playing_stopped, this, [this] { play_->setChecked(false); });
  connect(worker_, &sim::SimWorker::run_described, this, [this](const QString& d) { setWindowTitle("PillarLab — " + d); });
  connect(worker_, &sim::SimWorker::message, this, [this](const QString& m) {
    statusBar()->showMessage(m, 15000);
  });
  // One coalesced repaint at a time, however fast snapshots arrive.
  connect(worker_, &sim::SimWorker::snapshot_published, this, [this] {
    if (repaint_pending_) return;
    repaint_pending_ = true;
    QTimer::singleShot(15, this, [this] {
      repaint_pending_ = false;
      viewport_->update();
    });
  });
  connect(viewport_, &ViewportWidget::frame_shown, this, &MainWindow::update_status);
  connect(timeline_, &QSlider::valueChanged, this, [this](int v) {
    if (timeline_->isSliderDown() || timeline_->hasFocus()) show_frame(v);
  });
  connect(timeline_, &QSlider::sliderMoved, this, [this](int v) { show_frame(v); });
  connect(live_, &QPushButton::clicked, this, [this] { show_frame(-1); });
  connect(worker_, &sim::SimWorker::timeline_changed, this, [this](const QVector<double>& strains) {
    timeline_strains_ = strains;
    const QSignalBlocker block(timeline_);
    timeline_->setRange(0, std::max(0, int(strains.size()) - 1));
    if (timeline_label_->text() == "live") timeline_->setValue(timeline_->maximum());
  });
  connect(worker_, &sim::SimWorker::shown_frame_changed, this, [this](int k) {
    const QSignalBlocker block(timeline_);
    if (k < 0) {
      timeline_label_->setText("live");
      timeline_->setValue(timeline_->maximum());
    } else {
      timeline_->setValue(k);
      timeline_label_->setText(k < timeline_strains_.size() ? QString("frame %1, strain %2").arg(k).arg(timeline_strains_[k], 0, 'f', 4)
                                                            : QString("frame %1").arg(k));
    }
  });
  connect(plots_, &PlotPanel::strain_clicked, this, [this](double strain) {
    int best = -1;
    for (int k = 0; k < timeline_strains_.size(); ++k)
      if (best < 0 || std::abs(timeline_strains_[k] - strain) < std::abs(timeline_strains_[best] - strain)) best = k;
    if (best >= 0) {
      play_->setChecked(false);
      show_frame(best);
    }
  });
  connect(plots_, &PlotPanel::crossover_requested, this, [this] { worker_->post(sim::ComputeCrossover{}); });
  connect(worker_, &sim::SimWorker::crossover_ready, plots_, &PlotPanel::show_crossover);
  connect(worker_, &sim::SimWorker::unsaved_frames_changed, this, [this](int n) { unsaved_frames_ = n; });
  connect(worker_, &sim::SimWorker::file_progress, this, [this](const QString& action, double f) {
    progress_->setVisible(f < 1.0);
    cancel_file_->setVisible(f < 1.0);
    progress_->setValue(int(100 * f));
    show_progress_text(f < 1.0 ? QString("%1: %2 %").arg(action).arg(int(100 * f)) : QString());
  });
  connect(worker_, &sim::SimWorker::saved, this, [this](const QString& path, const QString& error, bool cancelled) {
    progress_->setVisible(false);  // also when it failed midway
    cancel_file_->setVisible(false);
    const bool closing = std::exchange(close_after_save_, false);
    if (error.isEmpty()) statusBar()->showMessage("saved the run to " + path, 10000);
    else if (cancelled) statusBar()->showMessage("Save run " + path + ": " + error, 10000);
    else QMessageBox::warning(this, "Save run", "Could not save " + path + ":\n" + error);
    if (closing && error.isEmpty()) close();
  });
  connect(viewport_, &ViewportWidget::grain_selected, this, [this, tabs](int i) {
    worker_->post(sim::SetInspector{i});
    if (i >= 0) tabs->setCurrentWidget(inspector_);
    update_status();
  });
  connect(parameters_, &ParameterPanel::apply_requested, this, [this](pillar::Params p) {
    worker_->post(sim::SetParams{p});
  });
  parameters_->show_params(initial);
  if (trajectory.isEmpty()) {
    worker_->post(sim::SetParams{initial});
  } else {
    viewport_->set_placeholder("Opening " + trajectory + "...");
    open_trajectory(trajectory, play_trajectory);  // no packing is made for it
  }
  send_field();
  worker_->start();
}

MainWindow::~MainWindow() {
  worker_->request_stop();
  worker_->wait();
}

void MainWindow::set_pause_strain(double strain) { pause_at_->setValue(strain); }

// Long work's progress in the status line. A temporary message still showing would be drawn
// over by it (seen while opening a file: "opening run.h5..." under "opening run.h5: 62 %"), so
// the progress replaces it.
void MainWindow::show_progress_text(const QString& text) {
  statusBar()->clearMessage();
  status_->setText(text);
}

void MainWindow::open_trajectory(const QString& path, bool play) {
  show_progress_text("opening " + QFileInfo(path).fileName() + "...");
  play_->setChecked(play);
  worker_->post(sim::OpenTrajectory{path.toStdString(), play});  // refused with the reason if it is not ours
}

namespace {
// The one local .h5 file being dragged, or empty.
QString dropped_trajectory(const QMimeData* mime) {
  if (!mime || !mime->hasUrls() || mime->urls().size() != 1 || !mime->urls().front().isLocalFile()) return {};
  const QString path = mime->urls().front().toLocalFile();
  return path.endsWith(".h5", Qt::CaseInsensitive) ? path : QString();
}
}  // namespace

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!dropped_trajectory(event->mimeData()).isEmpty()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QString path = dropped_trajectory(event->mimeData());
  if (path.isEmpty()) return;
  event->acceptProposedAction();
  open_trajectory(path);
}

void MainWindow::build_toolbar() {
  QToolBar* bar = addToolBar("Simulation");
  bar->setObjectName("simulation");
  play_ = bar->addAction("Play");
  play_->setCheckable(true);
  play_->setShortcut(Qt::Key_Space);
  play_->setToolTip("Play or pause the compression (Space)");
  connect(play_, &QAction::toggled, this, [this](bool on) {
    worker_->set_playing(on);
    play_->setText(on ? "Pause" : "Play");
    update_status();
  });
  QAction* step = bar->addAction("Step", this, &MainWindow::step_once);
  step->setShortcut(Qt::Key_S);
  step->setToolTip("Advance 100 steps (S)");
  QAction* reset = bar->addAction("Reset", this, &MainWindow::reset_run);
  reset->setShortcut(QKeySequence("Ctrl+R"));
  reset->setToolTip("Restart the run from the packing (Ctrl+R)");
  QAction* fit = bar->addAction("Fit", viewport_, &ViewportWidget::fit_view);
  fit->setShortcut(Qt::Key_F);
  fit->setToolTip("Fit the pillar into the view (F)");
  bar->addWidget(new QLabel(" pause at ε "));
  pause_at_ = new QDoubleSpinBox;
  pause_at_->setRange(0, sim::kMaxPauseStrain);
  pause_at_->setDecimals(3);
  pause_at_->setSingleStep(0.05);
  pause_at_->setSpecialValueText("never");  // shown at 0
  pause_at_->setValue(sim::kDefaultPauseStrain);
  pause_at_->setToolTip("Play pauses by itself when the strain reaches this (the study compresses to 0.2); "
                        "Play again goes on past it. 0: never");
  bar->addWidget(pause_at_);
  connect(pause_at_, &QDoubleSpinBox::valueChanged, this, [this](double e) { worker_->set_pause_strain(e); });
  bar->addSeparator();
  field_box_ = new QComboBox;
  field_box_->addItems({"species", "speed |v| [v_c]", "J2 [v_c/R]", "D2min [R^2]", "F_n [m g mu]", "F_t [m g mu]", "substrate friction [m_i g mu]"});
  field_box_->setCurrentIndex(1);
  field_box_->setToolTip("What colours the grains");
  bar->addWidget(field_box_);
  colormap_box_ = new QComboBox;
  colormap_box_->addItems(report::colormap_names());
  bar->addWidget(colormap_box_);
  log_box_ = new QCheckBox("log");
  chains_box_ = new QCheckBox("force chains");
  bar->addWidget(log_box_);
  bar->addWidget(chains_box_);
  // Colour range: automatic (2nd to 98th percentile of the frame) or fixed, e.g. for a movie.
  fixed_box_ = new QCheckBox("fixed range");
  fixed_box_->setToolTip("Keep the colour range fixed instead of following each frame");
  range_lo_ = new QLineEdit("0");
  range_hi_ = new QLineEdit("1");
  for (QLineEdit* e : {range_lo_, range_hi_}) {
    e->setMaximumWidth(70);
    e->setValidator(new QDoubleValidator(e));
  }
  bar->addWidget(fixed_box_);
  bar->addWidget(range_lo_);
  bar->addWidget(range_hi_);
  auto changed = [this] {
    DisplayOptions d;
    d.colormap = report::colormap_from_name(colormap_box_->currentText());
    d.log = log_box_->isChecked();
    d.chains = chains_box_->isChecked();
    d.fixed_range = fixed_box_->isChecked();
    d.lo = range_lo_->text().toFloat();
    d.hi = range_hi_->text().toFloat();
    const bool valid = d.hi > d.lo && (!d.log || d.lo > 0);
    for (QLineEdit* e : {range_lo_, range_hi_}) e->setStyleSheet(d.fixed_range && !valid ? "background: #ffd6d6" : "");
    if (d.fixed_range && !valid) {
      statusBar()->showMessage("fixed range: the upper value must exceed the lower (and both be > 0 on a log scale)", 8000);
      d.fixed_range = false;
    }
    viewport_->set_display(d);
    send_field();
  };
  connect(field_box_, &QComboBox::currentIndexChanged, this, [this, changed](int i) {
    log_box_->setChecked(render::field_prefers_log(render::Field(i)));
    changed();
  });
  connect(colormap_box_, &QComboBox::currentIndexChanged, this, changed);
  connect(log_box_, &QCheckBox::toggled, this, changed);
  connect(chains_box_, &QCheckBox::toggled, this, changed);
  connect(fixed_box_, &QCheckBox::toggled, this, changed);
  connect(range_lo_, &QLineEdit::editingFinished, this, changed);
  connect(range_hi_, &QLineEdit::editingFinished, this, changed);
}

CampaignDialog* MainWindow::show_campaign(const QString& file, const QString& folder, QString* error) {
  try {
    const cli::Campaign campaign = cli::read_campaign(file.toStdString());
    const QString dir = folder.isEmpty() ? CampaignDialog::find_folder(campaign) : folder;
    if (dir.isEmpty() || !QFileInfo::exists(dir + "/campaign.txt")) {
      if (error)
        *error = QString("no folder of runs of campaign '%1' was found%2 (pillarlab-cli campaign run %3 makes one)")
                     .arg(QString::fromStdString(campaign.name), dir.isEmpty() ? QString() : " in " + dir, file);
      return nullptr;
    }
    auto* dialog = new CampaignDialog(campaign, dir, this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(dialog, &CampaignDialog::open_run, this, [this](const QString& path) { open_trajectory(path); });
    dialog->show();
    return dialog;
  } catch (const cli::CampaignError& e) {
    if (error) *error = QString::fromStdString(e.what());
    return nullptr;
  }
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("Open trajectory...", QKeySequence::Open, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Open trajectory", QString(), "PillarLab trajectory (*.h5)");
    if (!path.isEmpty()) open_trajectory(path);
  });
  file->addAction("Open campaign...", this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Open campaign", QString(), "PillarLab campaign (*.campaign)");
    if (path.isEmpty()) return;
    QString error;
    if (show_campaign(path, {}, &error)) return;
    if (error.contains("folder")) {  // its runs are elsewhere: ask where
      const QString dir = QFileDialog::getExistingDirectory(this, "The campaign's folder of runs");
      if (!dir.isEmpty() && show_campaign(path, dir, &error)) return;
    }
    QMessageBox::warning(this, "Open campaign", error);
  });
  file->addAction("Save run as trajectory...", QKeySequence::Save, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Save run", "run.h5", "PillarLab trajectory (*.h5)");
    if (!path.isEmpty()) worker_->post(sim::SaveRun{path.toStdString()});
  });
  file->addSeparator();
  file->addAction("Export view as PNG...", this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Export view", "pillar.png", "PNG (*.png)");
    if (path.isEmpty()) return;
    bool ok = false;
    const int width = QInputDialog::getInt(this, "Export view", "width in pixels", 2400, 320, 8000, 1, &ok);
    if (ok && !export_view(path, width, int(width * double(viewport_->height()) / viewport_->width())))
      QMessageBox::warning(this, "Export view", "Could not write " + path);
  });
  file->addAction("Export movie of the timeline...", this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Export movie", "pillar.mp4", "MP4 (*.mp4)");
    if (path.isEmpty()) return;
    play_->setChecked(false);
    auto* dialog = new QProgressDialog("Rendering the movie (the current field, every recorded frame)...", "Cancel", 0, 1000, this);
    dialog->setWindowModality(Qt::WindowModal);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(worker_, &sim::SimWorker::movie_progress, dialog, [dialog](double f) { dialog->setValue(int(1000 * f)); });
    connect(dialog, &QProgressDialog::canceled, this, [this] { worker_->cancel_export(); });
    connect(worker_, &sim::SimWorker::movie_done, dialog, [this, dialog](const QString& p, const QString& error) {
      dialog->close();
      if (error.isEmpty()) statusBar()->showMessage("movie written to " + p, 10000);
      else QMessageBox::warning(this, "Export movie", "No movie: " + error);
    });
    dialog->show();
    worker_->post(sim::ExportMovie{path.toStdString()});
  });
  file->addAction("Export plots...", this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Export plots", "plots.pdf", "PDF (*.pdf);;SVG (*.svg);;PNG (*.png)");
    if (path.isEmpty()) return;
    const QString ext = path.endsWith(".png", Qt::CaseInsensitive) ? "png" : path.endsWith(".svg", Qt::CaseInsensitive) ? "svg" : "pdf";
    if (!plots_->save(path.left(path.lastIndexOf('.')), ext)) QMessageBox::warning(this, "Export plots", "Could not write the plots");
  });
  file->addSeparator();
  file->addAction("Quit", QKeySequence::Quit, this, &QWidget::close);
  QMenu* edit = menuBar()->addMenu("&Edit");
  // A restart (Apply, Reset, a preset) or an opened file keeps the run it replaced, timeline and
  // curves too; this brings it back, and again forward.
  undo_ = edit->addAction("Undo restart", QKeySequence::Undo, this, [this] { worker_->post(sim::SwapRuns{}); });
  undo_->setEnabled(false);
  QMenu* sim_menu = menuBar()->addMenu("&Simulation");
  sim_menu->addAction(play_);
  sim_menu->addAction("Step 100", this, &MainWindow::step_once);
  sim_menu->addAction("Reset", this, &MainWindow::reset_run);
  // Presets for class, embedded from resources/presets/: load into the panel and restart.
  QMenu* presets = menuBar()->addMenu("&Presets");
  const QDir dir(":/presets");
  for (const QString& file : dir.entryList({"*.preset"}, QDir::Files, QDir::Name)) {
    QFile f(dir.filePath(file));
    if (!f.open(QIODevice::ReadOnly)) continue;
    try {
      const pillar::Preset preset = pillar::parse_preset(f.readAll().toStdString());
      presets->addAction(QString::fromStdString(preset.name), this, [this, preset] {
        parameters_->load(preset.params);
        worker_->post(sim::SetParams{preset.params});
        statusBar()->showMessage("preset: " + QString::fromStdString(preset.name), 5000);
      });
    } catch (const pillar::ParamError& e) {
      presets->addAction(file + ": " + e.what())->setEnabled(false);
    }
  }
  QMenu* view = menuBar()->addMenu("&View");
  view->addAction("Fit view", viewport_, &ViewportWidget::fit_view);
  presentation_ = view->addAction("Presentation mode");
  presentation_->setCheckable(true);
  presentation_->setShortcut(Qt::Key_F11);
  connect(presentation_, &QAction::toggled, this, &MainWindow::set_presentation);
  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("About PillarLab", this, [this] {
    QMessageBox::about(this, "PillarLab",
                       "PillarLab: quasistatic compression of a 2D granular pillar (Li et al., PRE 91, 062212, 2015).\n"
                       "Space plays/pauses, S steps, Ctrl+R resets (Ctrl+Z brings the run back), F fits; wheel zooms, right-drag pans, "
                       "double-click inspects a grain.");
  });
}

// For a lecture hall: full screen, large fonts, and the pillar and its stress-strain curve side
// by side in two equal halves (the curve tab in front, the other tabs one click away).
void MainWindow::show_panel(const QString& name) {
  if (name == "parameters") panels_tabs_->setCurrentWidget(parameters_);
  else if (name == "inspector") panels_tabs_->setCurrentWidget(inspector_);
  else panels_tabs_->setCurrentWidget(plots_);
}

void MainWindow::set_presentation(bool on) {
  QFont f = QApplication::font();
  f.setPointSizeF(on ? 16 : 10);
  QApplication::setFont(f);
  on ? showFullScreen() : showNormal();
  panels_dock_->show();
  panels_dock_->setFloating(false);
  if (on) panels_tabs_->setCurrentWidget(plots_);
  // After the window has its new size, split it: half for the view, half for the curves.
  QTimer::singleShot(0, this, [this, on] {
    resizeDocks({panels_dock_}, {on ? width() / 2 : 420}, Qt::Horizontal);
  });
}

void MainWindow::set_field(render::Field f) { field_box_->setCurrentIndex(int(f)); }

void MainWindow::show_frame(int index) { worker_->post(sim::ShowFrame{index}); }

void MainWindow::send_field() {
  worker_->post(sim::SetField{render::Field(field_box_->currentIndex()), chains_box_->isChecked()});
}

void MainWindow::toggle_play() { play_->toggle(); }
void MainWindow::step_once() { worker_->post(sim::StepOnce{100}); }
void MainWindow::reset_run() { worker_->post(sim::Reset{}); }

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!prompt_on_close_ || unsaved_frames_ == 0 || close_after_save_) {
    event->setAccepted(!close_after_save_);  // while a save for closing runs, wait for it
    return;
  }
  play_->setChecked(false);  // no new frames while the user decides
  QMessageBox box(QMessageBox::Question, "Quit PillarLab",
                  QString("The run has %1 recorded frame%2 that no save has written.").arg(unsaved_frames_).arg(unsaved_frames_ == 1 ? "" : "s"),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setInformativeText("Save the run as a trajectory (it opens again in PillarLab, and pillarlab-cli resume continues it)?");
  box.setDefaultButton(QMessageBox::Save);
  const int answer = box.exec();
  if (answer == QMessageBox::Discard) {
    event->accept();
    return;
  }
  event->ignore();
  if (answer != QMessageBox::Save) return;
  const QString path = QFileDialog::getSaveFileName(this, "Save run", "run.h5", "PillarLab trajectory (*.h5)");
  if (path.isEmpty()) return;
  close_after_save_ = true;  // the window closes when the engine reports the save
  worker_->post(sim::SaveRun{path.toStdString()});
}

bool MainWindow::export_view(const QString& path, int width, int height) {
  // Rendered afresh at the asked size (not an enlarged screen grab), colour and scale bar burned in.
  const QImage image = viewport_->render_at(width & ~1, height & ~1);
  return !image.isNull() && image.save(path);
}

void MainWindow::update_status() {
  const sim::Snapshot* s = viewport_->current();
  if (!s) return;
  const QString pace = play_->isChecked() ? QString("%1 steps/s").arg(s->steps_per_second, 0, 'f', 0) : QString("paused");
  status_->setText(QString("step %1   strain %2   stress %3 m g mu/D   %4")
                       .arg(s->step).arg(s->strain, 0, 'f', 4).arg(s->stress_mgmu_per_D, 0, 'f', 2).arg(pace));
  const int g = viewport_->selected();
  inspector_->show_grain(s, g, field_box_->currentText(), g >= 0 && g < s->scene.size() ? s->scene.value[g] : NAN);
}

}  // namespace ui
