#include "plot_panel.h"

#include <QVBoxLayout>
#include <cmath>
#include <qcustomplot.h>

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
  layout->addWidget(stress_, 2);
  layout->addWidget(force_, 1);
  layout->addWidget(kappa_, 1);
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
}

void PlotPanel::clear() {
  for (QCPGraph* g : {stress_graph_, current_, force_graph_, kappa_graph_}) g->data()->clear();
  count_ = 0;
  for (QCustomPlot* p : {stress_, force_, kappa_}) p->replot();
}

void PlotPanel::add(const QVector<sim::Sample>& samples) {
  for (const sim::Sample& s : samples) {
    stress_graph_->addData(s.strain, s.stress_mgmu_per_D);
    force_graph_->addData(s.strain, s.bar_force_mgmu);
    if (std::isfinite(s.kappa)) kappa_graph_->addData(s.strain, s.kappa);
  }
  count_ += samples.size();
  if (!samples.isEmpty()) {
    current_->data()->clear();
    current_->addData(samples.back().strain, samples.back().stress_mgmu_per_D);
  }
  for (QCustomPlot* p : {stress_, force_, kappa_}) {
    p->rescaleAxes();
    p->replot(QCustomPlot::rpQueuedReplot);
  }
}

bool PlotPanel::save(const QString& base, const QString& ext) {
  bool ok = true;
  const std::pair<QCustomPlot*, const char*> plots[] = {{stress_, "stress"}, {force_, "bar_force"}, {kappa_, "kappa"}};
  for (auto [p, name] : plots) {
    const QString file = base + "_" + name + "." + ext;
    ok = ok && (ext == "pdf" ? p->savePdf(file, 800, 600) : p->savePng(file, 800, 600, 2.0));
  }
  return ok;
}

}  // namespace ui
