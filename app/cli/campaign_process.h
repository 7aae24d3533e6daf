// A campaign's run as a process of its own: `pillarlab-cli run` for a new run, `resume` for one
// with frames on disk, its messages appended to the run's log.
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

#include "campaign_folder.h"

namespace cli {

// The pillarlab-cli arguments that make (status NotStarted) or continue (Partial) the run.
std::vector<std::string> run_arguments(const CampaignFolder& folder, const CampaignRun& r, RunStatus s, int threads);

// Starts this program with `args`, its output appended to `log`; returns the pid. The child
// dies with its parent (PR_SET_PDEATHSIG), also when the parent is killed, and is in its own
// process group, so that a terminal's Ctrl-C reaches the parent alone, which decides.
pid_t start_run_process(const std::vector<std::string>& args, const std::string& log);

}  // namespace cli
