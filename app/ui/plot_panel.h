// Live plots in the study's units: stress-strain with the current point marked, F_bar, kappa,
// and the fraction of grains asleep (the exact saving of docs/model.md §5) against strain.
// Samples arrive in batches (~10 per second); one coalesced replot per batch.
#pragma once
#include <QWidget>

#include "sim_worker.h"

#include <QList>
#include <QSharedPointer>

class QCustomPlot;
class QCPGraph;
class QCPGraphData;
template <class T> class QCPDataContainer;
using QCPGraphDataContainer = QCPDataContainer<QCPGraphData>;

namespace ui {

class PlotPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlotPanel(QWidget* parent = nullptr);
  // A restart replaced the run: its curves are kept aside (for undo) and the plots start empty.
  void keep_as_previous();
  // Undo or redo of a restart: the curves kept aside and the shown ones change places.
  void swap_with_previous();
  void add(const QVector<sim::Sample>& samples);
  void show_crossover(const sim::CrossoverResult& r);
  int sample_count() const { return count_; }
  // Writes the live plots as <base>_stress.<ext>, _bar_force, _kappa and _asleep; ext png, pdf or svg.
  bool save(const QString& base, const QString& ext);

 signals:
  void strain_clicked(double strain);  // a click on the stress-strain plot: jump there
  void crossover_requested();

 private:
  QCustomPlot *stress_, *force_, *kappa_, *asleep_, *crossover_;
  QCPGraph *stress_graph_, *current_, *force_graph_, *kappa_graph_, *asleep_graph_;
  void clear_crossover();  // its fit belongs to the run that was shown
  // Fits the four curves' axes (one strain range for all) and repaints them (queued: at the
  // next event loop pass, as live batches do).
  void fit_curves(bool queued);
  QList<QCPGraph*> curves() const;
  QList<QSharedPointer<QCPGraphDataContainer>> previous_;  // one per curve, in curves() order
  int count_ = 0, previous_count_ = 0;
};

}  // namespace ui
