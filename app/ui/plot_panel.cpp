#include "plot_panel.h"

#include <QPushButton>
#include <QTabWidget>
#include <QVBoxLayout>
#include <cmath>

#include "plot_figure.h"
#include <qcustomplot.h>

#include "pillar/measure.h"

namespace ui {

namespace {
QCustomPlot* make_plot(const QString& x, const QString& y) {
  auto* p = new QCustomPlot;
  p->xAxis->setLabel(x);
  p->yAxis->setLabel(y);
  p->setMinimumHeight(150);
  p->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  return p;
}
}  // namespace

PlotPanel::PlotPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  stress_ = make_plot("strain", "stress [m g mu / D]");
  force_ = make_plot("strain", "F_bar [m g mu]");
  kappa_ = make_plot("strain", "kappa = P_gs / P_in");
  asleep_ = make_plot("strain", "grains asleep");
  asleep_->setToolTip("Fraction of grains that sleep: stuck to the substrate and touching only stuck grains. The engine skips them when its clock finds that faster (the exact saving)");
  // Live curves on one tab, the crossover cloud (computed on request) on the other.
  auto* tabs = new QTabWidget;
  auto* live = new QWidget;
  auto* live_layout = new QVBoxLayout(live);
  live_layout->addWidget(stress_, 2);
  live_layout->addWidget(force_, 1);
  live_layout->addWidget(kappa_, 1);
  live_layout->addWidget(asleep_, 1);
  tabs->addTab(live, "Curves");
  auto* cross = new QWidget;
  auto* cross_layout = new QVBoxLayout(cross);
  crossover_ = make_plot("eta_s", "D2min / R^2");
  for (QCPAxis* axis : {crossover_->xAxis, crossover_->yAxis}) {
    axis->setScaleType(QCPAxis::stLogarithmic);
    axis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  }
  auto* compute = new QPushButton("Compute from the timeline");
  compute->setToolTip("Affine fits of the recorded frames at intervals 2/15 ... 128/15 R/v_c, then the fit of Theta and eta_c");
  connect(compute, &QPushButton::clicked, this, &PlotPanel::crossover_requested);
  cross_layout->addWidget(crossover_, 1);
  cross_layout->addWidget(compute);
  tabs->addTab(cross, "Crossover");
  layout->addWidget(tabs);
  stress_graph_ = stress_->addGraph();
  stress_graph_->setPen(QPen(QColor(0, 114, 178), 1.5));
  current_ = stress_->addGraph();
  current_->setLineStyle(QCPGraph::lsNone);
  current_->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(213, 94, 0), 9));
  force_graph_ = force_->addGraph();
  force_graph_->setPen(QPen(QColor(0, 158, 115), 1.5));
  connect(stress_, &QCustomPlot::mousePress, this, [this](QMouseEvent* e) {
    if (e->button() == Qt::LeftButton && e->modifiers() == Qt::NoModifier)
      emit strain_clicked(stress_->xAxis->pixelToCoord(e->position().x()));
  });
  kappa_graph_ = kappa_->addGraph();
  kappa_graph_->setPen(QPen(QColor(204, 121, 167), 1.5));
  asleep_graph_ = asleep_->addGraph();
  asleep_graph_->setPen(QPen(QColor(86, 180, 233), 1.5));
}

QList<QCPGraph*> PlotPanel::curves() const { return {stress_graph_, current_, force_graph_, kappa_graph_, asleep_graph_}; }

void PlotPanel::keep_as_previous() {
  previous_.clear();
  for (QCPGraph* g : curves()) {
    previous_.push_back(g->data());
    g->setData(QSharedPointer<QCPGraphDataContainer>::create());
  }
  previous_count_ = count_;
  count_ = 0;
  clear_crossover();
  for (QCustomPlot* p : {stress_, force_, kappa_, asleep_}) p->replot();
}

void PlotPanel::swap_with_previous() {
  if (previous_.size() != curves().size()) {  // nothing kept (the first run): start empty
    keep_as_previous();
    return;
  }
  const QList<QCPGraph*> graphs = curves();
  for (int k = 0; k < graphs.size(); ++k) {
    QSharedPointer<QCPGraphDataContainer> shown = graphs[k]->data();
    graphs[k]->setData(previous_[k]);
    previous_[k] = shown;
  }
  std::swap(count_, previous_count_);
  clear_crossover();
  fit_curves(false);
}

void PlotPanel::fit_curves(bool queued) {
  for (QCustomPlot* p : {stress_, force_, kappa_, asleep_}) p->rescaleAxes();
  // One strain axis for the four curves (κ starts an interval late), so that they read
  // against each other straight down the column.
  for (QCustomPlot* p : {force_, kappa_, asleep_}) p->xAxis->setRange(stress_->xAxis->range());
  asleep_->yAxis->setRange(0, 1);
  for (QCustomPlot* p : {stress_, force_, kappa_, asleep_})
    p->replot(queued ? QCustomPlot::rpQueuedReplot : QCustomPlot::rpRefreshHint);
}

void PlotPanel::clear_crossover() {
  crossover_->clearGraphs();
  crossover_->clearItems();
  crossover_->replot();
}

void PlotPanel::add(const QVector<sim::Sample>& samples) {
  for (const sim::Sample& s : samples) {
    stress_graph_->addData(s.strain, s.stress_mgmu_per_D);
    force_graph_->addData(s.strain, s.bar_force_mgmu);
    if (std::isfinite(s.kappa)) kappa_graph_->addData(s.strain, s.kappa);
    if (std::isfinite(s.asleep_fraction)) asleep_graph_->addData(s.strain, s.asleep_fraction);
  }
  count_ += samples.size();
  if (!samples.isEmpty()) {
    current_->data()->clear();
    current_->addData(samples.back().strain, samples.back().stress_mgmu_per_D);
  }
  fit_curves(true);
}

void PlotPanel::show_crossover(const sim::CrossoverResult& r) {
  crossover_->clearGraphs();
  crossover_->clearItems();
  QCPGraph* cloud = crossover_->addGraph();
  cloud->setLineStyle(QCPGraph::lsNone);
  cloud->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(150, 150, 150), 2));
  cloud->setData(r.eta_s, r.d2min_R2);
  QCPGraph* bins = crossover_->addGraph();
  bins->setLineStyle(QCPGraph::lsNone);
  bins->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, Qt::black, 6));
  bins->setData(r.bin_eta_s, r.bin_d2min_R2);
  if (r.theta > 0 && !r.bin_eta_s.isEmpty()) {
    QCPGraph* model = crossover_->addGraph();
    model->setPen(QPen(QColor(213, 94, 0), 2));
    QVector<double> x, y;
    for (int k = 0; k <= 100; ++k) {
      const double e = r.bin_eta_s.front() * std::pow(r.bin_eta_s.back() / r.bin_eta_s.front(), k / 100.0);
      x << e;
      y << pillar::measure::crossover_model(e, r.theta, r.eta_c);
    }
    model->setData(x, y);
  }
  auto* text = new QCPItemText(crossover_);
  text->setPositionAlignment(Qt::AlignTop | Qt::AlignLeft);
  text->position->setType(QCPItemPosition::ptAxisRectRatio);
  text->position->setCoords(0.03, 0.04);
  text->setTextAlignment(Qt::AlignLeft);
  text->setText(QString("Theta = %1 +- %2\neta_c = %3 +- %4\n%5 points%6")
                    .arg(r.theta, 0, 'g', 3).arg(r.theta_error, 0, 'g', 2).arg(r.eta_c, 0, 'g', 3)
                    .arg(r.eta_c_error, 0, 'g', 2).arg(r.points).arg(r.note.isEmpty() ? "" : "\n" + r.note));
  crossover_->rescaleAxes();
  crossover_->replot();
}

bool PlotPanel::save(const QString& base, const QString& ext) {
  bool ok = true;
  const std::pair<QCustomPlot*, const char*> plots[] = {{stress_, "stress"}, {force_, "bar_force"}, {kappa_, "kappa"}, {asleep_, "asleep"}};
  for (auto [p, name] : plots) {
    const QString file = base + "_" + name + "." + ext;
    if (ext == "pdf") ok = ok && p->savePdf(file, 800, 600);
    else if (ext == "svg") ok = ok && report::save_svg(*p, file, 800, 600);
    else ok = ok && p->savePng(file, 800, 600, 2.0);
  }
  return ok;
}

}  // namespace ui
