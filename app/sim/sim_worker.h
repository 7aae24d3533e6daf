// The engine thread: owns the World, steps it in time slices, applies queued commands between
// steps only, publishes a snapshot at most 60 times a second and sends plot samples in batches
// about 10 times a second. The GUI never touches the World (docs/architecture.md).
#pragma once
#include <QObject>
#include <QThread>
#include <QVector>
#include <atomic>
#include <memory>
#include <optional>

#include "commands.h"
#include "pause_strain.h"
#include "pillar/packing.h"
#include "pillar/world.h"
#include "snapshot.h"
#include "snapshot_buffer.h"

namespace sim {

struct CrossoverResult {
  QVector<double> eta_s, d2min_R2;          // the cloud, thinned to at most 20000 points
  QVector<double> bin_eta_s, bin_d2min_R2;  // the fitted bin means
  double theta = 0, theta_error = 0, eta_c = 0, eta_c_error = 0;
  int points = 0;
  QString note;  // what limited the protocol, if anything
};

struct Sample {
  double strain, stress_mgmu_per_D, bar_force_mgmu, kappa;  // kappa NaN until an interval exists
  double asleep_fraction = NAN;  // mean since the last sample; NaN for an opened file (not stored)
};

class SimWorker : public QThread {
  Q_OBJECT
 public:
  explicit SimWorker(QObject* parent = nullptr);
  ~SimWorker() override;

  // Thread-safe, from any thread.
  void post(Command c) { commands_.push(std::move(c)); }
  void set_playing(bool on) { playing_ = on; }
  // Play pauses by itself when the strain reaches this (exactly: at its step), once per
  // crossing; playing on from there goes past it. 0: never. The study compresses to 0.2.
  void set_pause_strain(double strain) { pause_strain_ = strain; }
  double pause_strain() const { return pause_strain_; }
  bool playing() const { return playing_; }
  void request_stop() { stop_ = true; }
  void cancel_export() { cancel_export_ = true; }
  // Stops a new packing (within a few dozen FIRE iterations); the run it would replace goes on.
  void cancel_packing() { cancel_packing_ = true; }
  // Stops a save or an open after the frame in hand: a save leaves no file (an existing one as
  // it was), an open leaves the run on screen as it was.
  void cancel_file() { cancel_file_ = true; }
  TripleBuffer<Snapshot>& snapshots() { return snapshots_; }
  std::uint64_t commands_applied() const { return applied_; }
  pillar::Params params() const;  // the parameters of the current run (copy, locked)

 signals:
  void samples_ready(QVector<sim::Sample> samples);  // batched, in order, nothing dropped
  void run_reset(double width0_D, double height0_D);  // a new run started (plots clear)
  void packing_progress(double fraction, QString status);  // 1.0 ends it, made or not
  // A command failed while there is no run at all (a first packing cancelled or refused, a
  // first file that would not open): why, for the empty view.
  void no_run(QString why);
  void message(QString text);                          // errors and warnings, for the status bar
  void playing_stopped();                              // the worker paused play (pause strain, blow-up)
  void snapshot_published();                           // coalesced by the GUI
  void timeline_changed(QVector<double> strains);      // recorded frames (their strains)
  void shown_frame_changed(int index);                 // -1: live
  // error empty on success; cancelled: cancel_file() stopped it (error says what was kept)
  void saved(QString path, QString error, bool cancelled);
  // While a save or an open runs: what ("saving the run", "opening run.h5") and the fraction of
  // its frames done; 1.0 when they are all written or read, and also when it stops short (an
  // error, a cancel), so that the progress bar goes.
  void file_progress(QString action, double fraction);
  void movie_progress(double fraction);
  void crossover_ready(sim::CrossoverResult result);
  void movie_done(QString path, QString error);        // error empty on success
  void run_swapped(double width0_D, double height0_D);  // SwapRuns brought the other run back
  // What SwapRuns would do now, e.g. "Undo restart (back to N = 1000 at strain 0.0240)"; empty:
  // nothing to undo.
  void undo_changed(QString action_text);
  // What the run on screen is, for the window title: "N = 1000, seed 1", or the opened file's
  // name; sent when a run starts, a file opens and an undo swaps them.
  void run_described(QString description);
  // Frames the current run recorded after its first that no save has written (0 for a file
  // opened for playback): what quitting now would lose.
  void unsaved_frames_changed(int frames);

 protected:
  void run() override;

 private:
  void apply(Command& c);
  void start_run(const pillar::Params& p);
  // Play stops (pause strain, last frame of a playback, blow-up): the button is told, and `why`,
  // if any, goes to the status bar.
  void stop_playing(const QString& why);
  // The step at which the pause strain is reached in the current run; -1: no pause strain.
  std::int64_t steps_to_pause_strain() const;
  void publish();
  void publish_recorded(int index);
  void record_frame();
  void emit_timeline();
  void save(const std::string& path);
  void open(const std::string& path, bool play);
  void export_movie(const ExportMovie& m);
  void compute_crossover();
  void remember_positions();
  const std::vector<double>* positions_before() const;
  // The members of one run, for undo: swap_runs() exchanges them with the current run's.
  struct RunRecord {
    std::unique_ptr<pillar::World> world;
    pillar::Packing packing;
    pillar::Params params;
    std::vector<std::vector<double>> ring_x, ring_y;
    std::vector<std::int64_t> ring_step;
    std::vector<double> ring_bar_force;
    std::int64_t interval_steps = 1, sample_step = 0, sample_asleep_sum = 0;
    std::vector<pillar::WorldState> timeline;
    std::int64_t timeline_spacing = 1;
    size_t timeline_cap = 300;
    int shown = -1;
    bool playback = false;
    int unsaved_frames = 0;
    QString description;
  };
  void swap_runs(RunRecord& other);
  void keep_as_previous();  // before a restart or open replaces the current run
  void flush_samples();     // the current run's pending samples to its curves, now
  void apply_swap_runs();
  void emit_undo_state();

  std::atomic<bool> playing_{false}, stop_{false}, cancel_export_{false}, cancel_packing_{false},
      cancel_file_{false};
  std::atomic<double> pause_strain_{kDefaultPauseStrain};
  QString description_;  // of the current run (run_described)
  std::atomic<std::uint64_t> applied_{0};
  CommandQueue commands_;
  TripleBuffer<Snapshot> snapshots_;
  std::unique_ptr<pillar::World> world_;
  pillar::Packing packing_;
  pillar::Params params_;
  mutable std::mutex params_mutex_;
  render::Field field_ = render::Field::Speed;
  bool chains_ = false, inspector_ = false;
  int inspected_grain_ = -1;
  pillar::WorldState publish_state_, publish_earlier_;  // scratch of publish(), kept for its memory
  // Positions every interval/8 steps, for J2, D2min, mean speed and kappa one interval back.
  std::vector<std::vector<double>> ring_x_, ring_y_;
  std::vector<std::int64_t> ring_step_;
  std::vector<double> ring_bar_force_;
  std::int64_t interval_steps_ = 1;
  std::uint64_t sequence_ = 0;
  QVector<Sample> pending_;
  double steps_per_second_ = 0;
  std::int64_t sample_step_ = 0, sample_asleep_sum_ = 0;  // at the last sample: for its asleep fraction
  // The timeline: full states every timeline_spacing_ steps (at least the interval), thinned by
  // dropping every other frame when it would pass the memory budget.
  std::vector<pillar::WorldState> timeline_;
  std::int64_t timeline_spacing_ = 1;
  size_t timeline_cap_ = 300;
  int shown_ = -1;         // recorded frame on screen, -1: live
  bool playback_ = false;  // an opened trajectory: no stepping, play walks the timeline
  int unsaved_frames_ = 0;  // see unsaved_frames_changed()
  // The run that the last restart or open replaced (or, after an undo, the newer one), with its
  // timeline: up to the timeline's ~400 MB again.
  std::optional<RunRecord> other_run_;
  bool other_is_newer_ = false;
};

}  // namespace sim
