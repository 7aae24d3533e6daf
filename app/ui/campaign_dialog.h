// File > Open campaign: the runs of a campaign (campaigns/*.campaign) in a table, with their
// parameters, state on disk and flow stress; a run that has frames opens for playback.
#pragma once
#include <QDialog>
#include <QString>

#include "campaign_file.h"

class QTableWidget;
class QPushButton;

namespace ui {

class CampaignDialog : public QDialog {
  Q_OBJECT
 public:
  // `folder`: the campaign's folder (its runs' trajectories).
  CampaignDialog(const cli::Campaign& campaign, const QString& folder, QWidget* parent = nullptr);
  QTableWidget& table() { return *table_; }
  // The folder of a campaign file's runs, as `pillarlab-cli campaign run` makes it: the
  // campaign's name beside the file or in the current directory, whichever holds its
  // campaign.txt; empty if neither does.
  static QString find_folder(const cli::Campaign& campaign);

 signals:
  void open_run(const QString& trajectory);

 private:
  void open_selected();
  cli::Campaign campaign_;
  QString folder_;
  QTableWidget* table_;
  QPushButton* open_;
};

}  // namespace ui
