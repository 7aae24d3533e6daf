#include "parameter_panel.h"

#include "work_precision_table.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>

#include "pillar/errors.h"
#include "pillar/packing.h"
#include "pillar/param_info.h"

namespace ui {

ParameterPanel::ParameterPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  for (const pillar::ParamInfo& info : pillar::param_table()) {
    auto* edit = new QLineEdit;
    const QString unit = QString::fromStdString(info.unit);
    edit->setToolTip(QString("%1\nallowed %2 .. %3 %4").arg(QString::fromStdString(info.help)).arg(info.min_value).arg(info.max_value).arg(unit));
    edit->setPlaceholderText(QString("%1 .. %2").arg(info.min_value).arg(info.max_value));
    connect(edit, &QLineEdit::textChanged, this, &ParameterPanel::revalidate);
    fields_[info.key] = edit;
    form->addRow(QString::fromStdString(info.name) + (unit.isEmpty() ? "" : " [" + unit + "]"), edit);
  }
  lever_ = new QComboBox;
  lever_->addItems({"half distance r/2 (study)", "radius R_i (LAMMPS)"});
  form->addRow("tangential lever arm", lever_);
  layout->addLayout(form);
  // k_n from Hertz for parallel cylinders: k_n = (pi/4) E* l, 1/E* = 2 (1 - nu^2) / E.
  auto* hertz = new QFormLayout;
  youngs_ = new QLineEdit("2.8e9");
  poisson_ = new QLineEdit("0.35");
  length_ = new QLineEdit("1.905e-2");
  hertz->addRow("Young's modulus E [Pa]", youngs_);
  hertz->addRow("Poisson ratio nu", poisson_);
  hertz->addRow("contact length l [m]", length_);
  auto* from_hertz = new QPushButton("Set k_n from E, nu, l");
  connect(from_hertz, &QPushButton::clicked, this, [this] {
    const double E = youngs_->text().toDouble(), nu = poisson_->text().toDouble(), l = length_->text().toDouble();
    if (!(E > 0 && nu > -1 && nu < 0.5 && l > 0)) {
      status_->setText("E, nu and l: E > 0, -1 < nu < 0.5, l > 0");
      return;
    }
    const double e_star = E / (2 * (1 - nu * nu));
    fields_["kn"]->setText(QString::number(M_PI / 4 * e_star * l, 'g', 6));
  });
  hertz->addRow(from_hertz);
  layout->addLayout(hertz);
  quasistatic_ = new QLabel;
  packing_note_ = new QLabel;
  status_ = new QLabel;
  status_->setWordWrap(true);
  status_->setStyleSheet("color: #b00020");
  packing_note_->setWordWrap(true);
  quasistatic_->setWordWrap(true);
  error_estimate_ = new QLabel;
  error_estimate_->setWordWrap(true);
  error_estimate_->setObjectName("error_estimate");
  error_estimate_->setToolTip("From bench_work_precision on the N = 1000 pillar (resources/work_precision.csv): the largest "
                              "relative error of the stress-strain curve, the flow stress, the boundary shape and the mean "
                              "D2min against replicas of the study's settings");
  apply_ = new QPushButton("Apply and restart");
  connect(apply_, &QPushButton::clicked, this, [this] {
    if (auto p = edited()) emit apply_requested(*p);
  });
  layout->addWidget(quasistatic_);
  layout->addWidget(error_estimate_);
  layout->addWidget(packing_note_);
  layout->addWidget(status_);
  layout->addWidget(apply_);
  layout->addStretch();
  connect(lever_, &QComboBox::currentIndexChanged, this, &ParameterPanel::revalidate);
}

void ParameterPanel::show_params(const pillar::Params& p) {
  current_ = p;
  for (const pillar::ParamInfo& info : pillar::param_table())
    fields_[info.key]->setText(QString::number(info.get(p), 'g', info.integer ? 17 : 8));
  lever_->setCurrentIndex(p.lever_arm == pillar::LeverArm::Radius ? 1 : 0);
  revalidate();
}

void ParameterPanel::load(const pillar::Params& p) {
  for (const pillar::ParamInfo& info : pillar::param_table())
    fields_[info.key]->setText(QString::number(info.get(p), 'g', info.integer ? 17 : 8));
  lever_->setCurrentIndex(p.lever_arm == pillar::LeverArm::Radius ? 1 : 0);
  revalidate();
}

void ParameterPanel::set_text(const QString& key, const QString& text) {
  auto it = fields_.find(key.toStdString());
  if (it != fields_.end()) it->second->setText(text);
}

bool ParameterPanel::apply_enabled() const { return apply_->isEnabled(); }

std::optional<pillar::Params> ParameterPanel::edited(QString* why) const {
  pillar::Params p = current_;
  for (const pillar::ParamInfo& info : pillar::param_table()) {
    bool ok = false;
    const double v = fields_.at(info.key)->text().toDouble(&ok);
    if (!ok) {
      if (why) *why = QString::fromStdString(info.name) + ": not a number";
      return std::nullopt;
    }
    info.set(p, v);
  }
  p.lever_arm = lever_->currentIndex() == 1 ? pillar::LeverArm::Radius : pillar::LeverArm::HalfDistance;
  try {
    pillar::validate(p);
    // validate() allows a few grains (a given packing, e.g. an opened trajectory); a new N or
    // seed means a new packing, and the generator needs more.
    if (p.n_grains != current_.n_grains || p.seed != current_.seed) pillar::check_packing_size(p.n_grains);
  } catch (const pillar::ParamError& e) {
    if (why) *why = e.what();
    return std::nullopt;
  }
  return p;
}

void ParameterPanel::revalidate() {
  for (const pillar::ParamInfo& info : pillar::param_table()) {
    QLineEdit* e = fields_[info.key];
    bool ok = false;
    const double v = e->text().toDouble(&ok);
    const bool in_range = ok && v >= info.min_value && v <= info.max_value && (!info.integer || v == std::floor(v));
    e->setStyleSheet(in_range ? "" : "background: #ffd6d6");
  }
  QString why;
  const auto p = edited(&why);
  apply_->setEnabled(bool(p));
  status_->setText(p ? "" : why);
  // Also mark the field a combined check names (e.g. dt against the stability limit).
  for (const pillar::ParamInfo& info : pillar::param_table())
    if (!p && why.contains(QString("(--%1)").arg(QString::fromStdString(info.key))))
      fields_[info.key]->setStyleSheet("background: #ffd6d6");
  if (!p) {
    quasistatic_->clear();
    error_estimate_->clear();
    packing_note_->clear();
  }
  if (p) {
    const double q = p->quasistatic_ratio();
    const double limit = pillar::Params::kQuasistaticLimit;
    const QString over = q > limit ? QString("  (above %1: not quasistatic)").arg(limit) : QString();
    quasistatic_->setText(QString("quasistatic ratio 2 k_n v dt / (m g mu) = %1%2").arg(q, 0, 'g', 3).arg(over));
    error_estimate_->setText(sim::WorkPrecisionTable::builtin().describe(p->dt_s, p->bar_speedup));
    const bool repack = p->n_grains != current_.n_grains || p->seed != current_.seed;
    packing_note_->setText(repack ? "N or the seed changed: Apply generates a new packing (progress in the status bar)." : "");
  }
}

}  // namespace ui
