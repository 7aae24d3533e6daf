// A campaign's folder: each run's trajectory, table and log (<run>.h5, .csv, .log), the
// campaign as it was first run (campaign.txt, so that a changed file is told from the one whose
// runs are on disk), and the manifest (manifest.csv: each run's status).
#pragma once
#include <string>
#include <vector>

#include "campaign_file.h"

namespace cli {

enum class RunStatus { NotStarted, Partial, Running, Done, Failed };
const char* status_name(RunStatus s);

struct RunState {
  RunStatus status = RunStatus::NotStarted;
  double strain = 0;     // reached by the last complete frame
  std::string problem;   // why a run failed, for the manifest and the user
};

class CampaignFolder {
 public:
  CampaignFolder(std::string dir, const Campaign& campaign);
  const std::string& dir() const { return dir_; }
  std::string trajectory(const CampaignRun& r) const { return dir_ + "/" + r.name + ".h5"; }
  std::string table(const CampaignRun& r) const { return dir_ + "/" + r.name + ".csv"; }
  std::string log(const CampaignRun& r) const { return dir_ + "/" + r.name + ".log"; }

  // Creates the folder and campaign.txt, or checks that campaign.txt describes the same runs;
  // throws CampaignError listing the differences if it does not.
  void open_or_check() const;
  // What is on disk for the run: not started, partial (resumable), done, or a file that cannot
  // be read. A trajectory with no complete frame (a run killed while it made its packing) and a
  // table without its trajectory are removed: they hold nothing.
  RunState inspect(const CampaignRun& r) const;
  // The last strain in the run's table (cheap: read while the run writes it); 0 if none.
  double table_strain(const CampaignRun& r) const;
  // manifest.csv, written whole to a temporary file and renamed into place.
  void write_manifest(const std::vector<RunState>& states, const std::vector<double>& wall_s) const;
  std::vector<double> manifest_wall_s() const;  // per run, 0 where unknown

 private:
  std::string snapshot_text() const;
  std::string dir_;
  const Campaign& campaign_;
};

// The folder a campaign uses by default: its name, in the current directory.
std::string default_campaign_dir(const Campaign& c);

}  // namespace cli
