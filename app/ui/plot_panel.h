// Live plots in the study's units: stress-strain with the current point marked, F_bar, kappa,
// and the fraction of grains asleep (the exact saving of model.md §5) against strain.
// Samples arrive in batches (~10 per second); one coalesced replot per batch.
#pragma once
#include <QWidget>

#include "sim_worker.h"

class QCustomPlot;
class QCPGraph;

namespace ui {

class PlotPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlotPanel(QWidget* parent = nullptr);
  void clear();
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
  int count_ = 0;
};

}  // namespace ui
