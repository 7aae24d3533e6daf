#include "campaign_dialog.h"

#include <QDialogButtonBox>
#include <QDir>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

#include "campaign_folder.h"
#include "pillar/errors.h"
#include "pillar/measure.h"
#include "pillar/trajectory.h"
#include "pillar/units.h"

namespace ui {

namespace {

// The flow stress of a run's trajectory in m g mu / D, or NaN.
double flow_stress(const std::string& trajectory) {
  try {
    pillar::TrajectoryReader in(trajectory);
    const pillar::StudyUnits units(in.params());
    return pillar::measure::average_flow_stress_N_per_m(in.samples()) / units.stress_N_per_m;
  } catch (const pillar::FileError&) {
    return NAN;
  }
}

}  // namespace

QString CampaignDialog::find_folder(const cli::Campaign& campaign) {
  const QString name = QString::fromStdString(campaign.name);
  for (const QString& dir : {QFileInfo(QString::fromStdString(campaign.path)).absolutePath() + "/" + name,
                             QDir::currentPath() + "/" + name})
    if (QFileInfo::exists(dir + "/campaign.txt")) return dir;
  return {};
}

CampaignDialog::CampaignDialog(const cli::Campaign& campaign, const QString& folder, QWidget* parent)
    : QDialog(parent), campaign_(campaign), folder_(folder) {
  setWindowTitle("Campaign " + QString::fromStdString(campaign.name));
  auto* layout = new QVBoxLayout(this);
  auto* where = new QLabel(QString("%1 runs of %2, in %3").arg(campaign.runs.size())
                               .arg(QString::fromStdString(campaign.path), folder));
  where->setWordWrap(true);
  layout->addWidget(where);
  table_ = new QTableWidget(int(campaign.runs.size()), 9, this);
  table_->setHorizontalHeaderLabels({"run", "N", "seed", "μ_g", "k_n [N/m]", "S", "status", "strain",
                                     "flow stress [m g μ / D]"});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  const cli::CampaignFolder disk(folder.toStdString(), campaign_);
  for (int k = 0; k < int(campaign_.runs.size()); ++k) {
    const cli::CampaignRun& r = campaign_.runs[size_t(k)];
    const cli::RunState s = disk.inspect(r);
    const double fs = s.status == cli::RunStatus::Done ? flow_stress(disk.trajectory(r)) : NAN;
    const QStringList cells{QString::fromStdString(r.name), QString::number(r.params.n_grains),
                            QString::number(r.params.seed), QString::number(r.params.mu_grain),
                            QString::number(r.params.k_n_N_per_m), QString::number(r.params.bar_speedup),
                            cli::status_name(s.status), QString::number(s.strain, 'f', 4),
                            std::isfinite(fs) ? QString::number(fs, 'f', 2) : QString("–")};
    for (int c = 0; c < cells.size(); ++c) table_->setItem(k, c, new QTableWidgetItem(cells[c]));
    if (!s.problem.empty()) table_->item(k, 6)->setToolTip(QString::fromStdString(s.problem));
  }
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  open_ = buttons->addButton("Open run", QDialogButtonBox::AcceptRole);
  open_->setEnabled(false);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(open_, &QPushButton::clicked, this, &CampaignDialog::open_selected);
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int, int) { open_selected(); });
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    const auto rows = table_->selectionModel()->selectedRows();
    open_->setEnabled(!rows.isEmpty() && QFileInfo::exists(folder_ + "/" + table_->item(rows.front().row(), 0)->text() + ".h5"));
  });
  resize(820, 420);
}

void CampaignDialog::open_selected() {
  const auto rows = table_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return;
  const QString path = folder_ + "/" + table_->item(rows.front().row(), 0)->text() + ".h5";
  if (!QFileInfo::exists(path)) return;  // not started: nothing to open
  emit open_run(path);
  accept();
}

}  // namespace ui
