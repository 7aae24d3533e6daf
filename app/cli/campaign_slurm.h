// A campaign on a Slurm cluster: one job array, a task per run, each task
// `pillarlab-cli campaign task FILE INDEX`, which resumes from the run's last frame, so that
// requeues, preemption and the time limit cost no work.
#pragma once
#include <string>
#include <vector>

#include "campaign_folder.h"

namespace cli {

struct SlurmOptions {
  std::string partition, time, account;  // empty: the cluster's defaults
  int max_running = 0;                   // the array's %M throttle; 0: none
  int cpus_per_task = 1;
};

// Seconds in a Slurm time limit ("M", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S"); -1 if it is none.
double slurm_time_seconds(const std::string& limit);

// Writes <dir>/campaign.sbatch for the runs `indices` and submits it with sbatch; records the job
// id in <dir>/slurm_jobs.csv and returns it. Throws CampaignError with sbatch's words if it fails.
std::string submit_to_slurm(const Campaign& c, const CampaignFolder& folder, const std::vector<size_t>& indices,
                            const SlurmOptions& options, const std::string& program);

// Each run's task state from squeue (PENDING, RUNNING, ...) for the jobs this folder submitted;
// empty for a run with no task in the queue.
std::vector<std::string> slurm_states(const Campaign& c, const CampaignFolder& folder);

// `campaign task`: runs the campaign's run `index` to its end in this process's allocation. On
// SIGUSR1 (asked for before the time limit) the run writes a last frame and the task requeues
// itself; on SIGTERM (scancel, preemption) the run writes a last frame and the task ends.
int run_slurm_task(const Campaign& c, const CampaignFolder& folder, size_t index, int threads);

}  // namespace cli
