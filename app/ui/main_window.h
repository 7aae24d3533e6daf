// The main window: the view, a toolbar (play, step, reset, fit, field, colormap, log, chains), docks
// for plots, parameters and the inspector, menus with shortcuts, and export of figures.
#pragma once
#include <QMainWindow>

#include "sim_worker.h"
#include "viewport_widget.h"

class QAction;
class QCloseEvent;
class QDragEnterEvent;
class QDropEvent;
class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QLineEdit;
class QLabel;
class QProgressBar;
class QSlider;
class QPushButton;
class QDockWidget;
class QTabWidget;

namespace ui {

class PlotPanel;
class ParameterPanel;
class InspectorPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // Starts with a new packing for `initial`, or with `trajectory` opened for playback if given
  // (playing at once if `play_trajectory`).
  explicit MainWindow(const pillar::Params& initial, const QString& trajectory = {}, bool play_trajectory = false,
                      QWidget* parent = nullptr);
  ~MainWindow() override;
  sim::SimWorker& worker() { return *worker_; }
  ViewportWidget& viewport() { return *viewport_; }
  void set_presentation(bool on);  // full screen, large fonts, view and curves side by side
  void show_panel(const QString& name);  // "plots", "parameters" or "inspector"
  PlotPanel& plots() { return *plots_; }
  ParameterPanel& parameters() { return *parameters_; }
  QAction& undo_action() { return *undo_; }  // Edit > Undo restart (Ctrl+Z)
  void set_field(render::Field f);
  void set_pause_strain(double strain);  // the toolbar's "pause at"; 0: never
  bool export_view(const QString& path, int width, int height);  // PNG with colour and scale bar
  int timeline_frames() const { return int(timeline_strains_.size()); }
  void show_frame(int index);  // -1: live
  // Opens a trajectory for playback (File > Open, or a .h5 file dropped on the window), paused
  // on its first frame unless `play`.
  void open_trajectory(const QString& path, bool play = false);
  // File > Open campaign: the campaign's runs in a dialog, whose "Open run" opens one for
  // playback. `folder` empty: the folder `campaign run` made for it. nullptr, with `error`,
  // if the file is no valid campaign or its runs' folder is not found.
  class CampaignDialog* show_campaign(const QString& file, const QString& folder, QString* error);
  // Closing with unsaved recorded frames asks to save them first (on by default; off for
  // --screenshot, which quits by itself).
  void set_prompt_on_close(bool on) { prompt_on_close_ = on; }
  int unsaved_frames() const { return unsaved_frames_; }

 public slots:
  void toggle_play();
  void step_once();
  void reset_run();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void send_field();
  void build_toolbar();
  void build_menus();
  void update_status();
  void show_progress_text(const QString& text);  // a packing's, a save's or an open's, in the status line

  sim::SimWorker* worker_;
  ViewportWidget* viewport_;
  PlotPanel* plots_;
  ParameterPanel* parameters_;
  InspectorPanel* inspector_;
  QDockWidget* panels_dock_;
  QTabWidget* panels_tabs_;
  QAction *play_, *presentation_, *undo_;
  QComboBox *field_box_, *colormap_box_;
  QDoubleSpinBox* pause_at_;  // strain where Play pauses by itself
  QCheckBox *log_box_, *chains_box_, *fixed_box_;
  QLineEdit *range_lo_, *range_hi_;
  QLabel* status_;
  QProgressBar* progress_;
  QSlider* timeline_;
  QLabel* timeline_label_;
  QPushButton* live_;
  QPushButton* cancel_packing_;  // beside the packing's progress bar
  QPushButton* cancel_file_;     // beside a save's or an open's progress bar
  QVector<double> timeline_strains_;
  bool repaint_pending_ = false;
  int unsaved_frames_ = 0;
  bool prompt_on_close_ = true, close_after_save_ = false;
};

}  // namespace ui
