// `campaign plan|run|status FILE`: a sweep of runs as one command (campaign_file.h). `run` runs
// them on this machine, a few at a time, each as `pillarlab-cli run` (or `resume`) in a process
// of its own writing a normal trajectory and table into the campaign's folder. Started again it
// skips the finished runs and resumes the others from their last frame, bit for bit as if they
// had never stopped.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <numeric>
#include <thread>

#include "campaign_cost.h"
#include "campaign_file.h"
#include "campaign_folder.h"
#include "campaign_process.h"
#include "campaign_report.h"
#include "campaign_slurm.h"
#include "cli_args.h"
#include "commands.h"
#include "progress_bar.h"
#include "stop_signals.h"
#include "pillar/errors.h"
#include "pillar/trajectory.h"

namespace cli {

namespace {

const char* kCampaignHelp = R"(usage: pillarlab-cli campaign <plan|run|submit|status|collect|report> <file.campaign> [options]

A campaign is a sweep of runs in one file (docs/file-formats.md, "Campaigns"; examples in
campaigns/): base parameters, axes (vary n = 1000, 4000), the target strain, the frame interval,
the accuracy (exact, or the fastest setting within the noise floor) and per-run overrides.

  plan     the runs, each with its estimated wall time, memory and disk, and the totals
  run      runs them on this machine, --jobs at a time; started again, it skips finished runs
           and resumes interrupted ones from their last frame (the same bits as uninterrupted).
           Ctrl-C stops every run at once; each resumes from its last frame next time.
  submit   sends the runs not yet done to a Slurm cluster as one job array (a task per run,
           each `campaign task FILE INDEX`, which resumes from the run's last frame), and
           records the job id in the folder; needs --slurm
  status   each run's state in the campaign's folder, with its Slurm task's state if submitted
  report   the study's comparison figures across the runs done, with their CSVs, in
           <folder>/report (--out): flow stress against W0 with its linear fit, W/W0 against
           strain, stress-strain over seeds, kappa, the crossover fit and the shear-line width
           against N and mu_g, the yield point against k_n and mu_g
  collect  checks that every run is complete and every frame reads back (exit 0 if so)
  task     (run by the Slurm job) one run, by its index, to its end

options:
  --dir <folder>        the campaign's folder (default: the campaign's name, in this directory)
  --jobs <j>            run and plan: runs at a time, each on cores / j threads (default: the
                        count the cost model finishes soonest)
  --slurm               submit: to Slurm, with sbatch
  --partition <p>       submit: the Slurm partition (default: the cluster's)
  --time <limit>        submit: each task's time limit (Slurm's forms: M, H:M:S, D-H, ...); the
                        task writes a last frame shortly before it and requeues itself
  --account <a>         submit: the Slurm account
  --max-running <m>     submit: at most m tasks at once (the array's %m)
  --cpus-per-task <c>   submit: threads per run (default 2 when a run has 16000 grains or more,
                        else 1)
)";

int cores() { return std::max(1, int(std::thread::hardware_concurrency())); }

std::string seconds_text(double s) { return format_duration(s); }

std::string megabytes_text(double mb) {
  char buf[32];
  if (mb >= 1000) std::snprintf(buf, sizeof buf, "%.1f GB", mb / 1000);
  else std::snprintf(buf, sizeof buf, "%.0f MB", mb);
  return buf;
}

// The runs at a time (each on cores / jobs threads) that the cost model finishes soonest: many
// small runs side by side, a few large ones with all the threads.
int fastest_jobs(const Campaign& c) {
  int best = 1;
  double best_wall = INFINITY;
  for (int jobs = 1; jobs <= std::min(cores(), int(c.runs.size())); ++jobs) {
    std::vector<RunCost> costs;
    for (const CampaignRun& r : c.runs) costs.push_back(estimate_cost(r, std::max(1, cores() / jobs)));
    const double wall = campaign_wall_s(costs, jobs);
    if (wall < best_wall * 0.999) {
      best = jobs;
      best_wall = wall;
    }
  }
  return best;
}

struct Options {
  Campaign campaign;
  std::string dir;
  int jobs = 1, threads = 1;
};

Options read_options(const Args& args, const std::string& verb) {
  if (verb == "submit") args.check_known({"dir", "partition", "time", "account", "max-running", "cpus-per-task"}, false);
  else if (verb == "run" || verb == "plan") args.check_known({"dir", "jobs"}, false);
  else if (verb == "task") args.check_known({"dir", "threads"}, false);
  else if (verb == "report") args.check_known({"dir", "out"}, false);
  else args.check_known({"dir"}, false);
  if (args.positional().size() != (verb == "task" ? 3u : 2u))
    throw UsageError(verb == "task" ? "campaign task takes the campaign file and a run's index"
                                    : "campaign " + verb + " takes one campaign file (see pillarlab-cli campaign --help)");
  Options o;
  o.campaign = read_campaign(args.positional()[1]);
  o.dir = args.get("dir").value_or(default_campaign_dir(o.campaign));
  o.jobs = args.whole_number("jobs", fastest_jobs(o.campaign), 1, 256);
  o.threads = std::max(1, cores() / o.jobs);
  return o;
}

int plan(const Options& o) {
  const Campaign& c = o.campaign;
  std::printf("campaign '%s' (%s): %zu runs, %d at a time on %d thread%s each\n", c.name.c_str(), c.path.c_str(),
              c.runs.size(), o.jobs, o.threads, o.threads > 1 ? "s" : "");
  if (!c.accuracy_note.empty()) std::printf("%s\n", c.accuracy_note.c_str());
  std::printf("%-28s %8s %7s %9s %8s %12s %10s %9s %9s\n", "run", "N", "S", "dt (s)", "strain", "steps", "wall",
              "memory", "disk");
  std::vector<RunCost> costs;
  double disk = 0, memory = 0;
  for (const CampaignRun& r : c.runs) {
    const RunCost cost = estimate_cost(r, o.threads);
    costs.push_back(cost);
    disk += cost.disk_mb;
    memory = std::max(memory, cost.memory_mb);
    std::printf("%-28s %8d %7g %9.3g %8g %12.4g %10s %9s %9s\n", r.name.c_str(), r.params.n_grains,
                r.params.bar_speedup, r.params.dt_s, r.strain, cost.steps, seconds_text(cost.wall_s).c_str(),
                megabytes_text(cost.memory_mb).c_str(), megabytes_text(cost.disk_mb).c_str());
  }
  const double cpu = std::accumulate(costs.begin(), costs.end(), 0.0,
                                     [](double s, const RunCost& k) { return s + k.wall_s; });
  std::printf("total: %s of run time; %s wall with %d at a time; memory up to %s at once; disk %s in '%s'\n",
              seconds_text(cpu).c_str(), seconds_text(campaign_wall_s(costs, o.jobs)).c_str(), o.jobs,
              megabytes_text(memory * std::min<size_t>(size_t(o.jobs), c.runs.size())).c_str(),
              megabytes_text(disk).c_str(), o.dir.c_str());
  std::printf("(estimates from the benchmark figures of docs/benchmarks.md on a 2-core machine)\n");
  return 0;
}

int status(const Options& o) {
  CampaignFolder folder(o.dir, o.campaign);
  const std::vector<double> wall = folder.manifest_wall_s();
  const std::vector<std::string> slurm = slurm_states(o.campaign, folder);
  std::map<RunStatus, int> count;
  std::printf("%-28s %-12s %8s %10s %-10s\n", "run", "status", "strain", "wall", "slurm");
  for (size_t k = 0; k < o.campaign.runs.size(); ++k) {
    const CampaignRun& r = o.campaign.runs[k];
    const RunState s = folder.inspect(r);
    ++count[s.status];
    std::printf("%-28s %-12s %8.4f %10s %-10s%s%s\n", r.name.c_str(), status_name(s.status), s.strain,
                wall[k] > 0 ? seconds_text(wall[k]).c_str() : "", slurm[k].c_str(), s.problem.empty() ? "" : "  ",
                s.problem.c_str());
  }
  std::printf("%d done, %d partial, %d not started, %d failed\n", count[RunStatus::Done], count[RunStatus::Partial],
              count[RunStatus::NotStarted], count[RunStatus::Failed]);
  return count[RunStatus::Done] == int(o.campaign.runs.size()) ? 0 : 1;
}

int run(const Options& o) {
  const Campaign& c = o.campaign;
  CampaignFolder folder(o.dir, c);
  folder.open_or_check();
  const size_t n = c.runs.size();
  std::vector<RunState> state(n);
  std::vector<double> wall = folder.manifest_wall_s();
  std::vector<RunCost> cost(n);
  std::vector<size_t> queue;
  for (size_t k = 0; k < n; ++k) {
    state[k] = folder.inspect(c.runs[k]);
    cost[k] = estimate_cost(c.runs[k], o.threads);
    if (state[k].status == RunStatus::NotStarted || state[k].status == RunStatus::Partial) queue.push_back(k);
  }
  // The longest first, so that the last runs to finish are short ones.
  std::stable_sort(queue.begin(), queue.end(), [&](size_t a, size_t b) { return cost[a].wall_s > cost[b].wall_s; });
  const size_t done_before = size_t(std::count_if(state.begin(), state.end(), [](const RunState& s) { return s.status == RunStatus::Done; }));
  std::fprintf(stderr, "campaign '%s': %zu runs in '%s': %zu done, %zu to run, %d at a time on %d thread%s each\n",
               c.name.c_str(), n, o.dir.c_str(), done_before, queue.size(), o.jobs, o.threads, o.threads > 1 ? "s" : "");
  if (!c.accuracy_note.empty()) std::fprintf(stderr, "%s\n", c.accuracy_note.c_str());
  folder.write_manifest(state, wall);

  install_stop_signals();
  std::map<pid_t, size_t> running;
  std::map<size_t, std::chrono::steady_clock::time_point> started;
  const bool tty = isatty(STDERR_FILENO);
  auto last_line = std::chrono::steady_clock::now();
  const auto t0 = last_line;
  double total_work = 0;
  for (size_t k : queue) total_work += cost[k].wall_s;
  size_t next = 0;
  while ((next < queue.size() || !running.empty()) && !stop_requested()) {
    const size_t started_before = next;
    while (next < queue.size() && int(running.size()) < o.jobs) {
      const size_t k = queue[next++];
      const RunState now = folder.inspect(c.runs[k]);  // a run killed earlier may have left a shell
      const pid_t pid = start_run_process(run_arguments(folder, c.runs[k], now.status, o.threads), folder.log(c.runs[k]));
      if (pid < 0) throw CampaignError("cannot start a process for run '" + c.runs[k].name + "'");
      running[pid] = k;
      started[k] = std::chrono::steady_clock::now();
      state[k].status = RunStatus::Running;
    }
    if (next != started_before) folder.write_manifest(state, wall);
    int code = 0;
    const pid_t pid = waitpid(-1, &code, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const size_t k = running[pid];
      running.erase(pid);
      wall[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - started[k]).count();
      const int exit = WIFEXITED(code) ? WEXITSTATUS(code) : 128 + WTERMSIG(code);
      state[k] = folder.inspect(c.runs[k]);
      if (exit != 0 || state[k].status != RunStatus::Done) {
        state[k].status = RunStatus::Failed;
        state[k].problem = "exit code " + std::to_string(exit) + (exit == 3 ? " (unstable: the watchdog stopped it)" : "") +
                           "; see " + folder.log(c.runs[k]);
        std::fprintf(stderr, "%srun '%s' failed: %s\n", tty ? "\r\033[K" : "", c.runs[k].name.c_str(), state[k].problem.c_str());
      }
      folder.write_manifest(state, wall);
      continue;
    }
    // Progress: the finished runs' estimated work, and the running ones' by their tables' strain.
    const auto now = std::chrono::steady_clock::now();
    if (tty ? now - last_line > std::chrono::milliseconds(500) : now - last_line > std::chrono::seconds(60)) {
      last_line = now;
      double work = 0;
      size_t done = 0, failed = 0;
      for (size_t k : queue) {
        if (state[k].status == RunStatus::Done) work += cost[k].wall_s, ++done;
        if (state[k].status == RunStatus::Failed) ++failed;
      }
      for (const auto& [p, k] : running)
        work += cost[k].wall_s * std::clamp(folder.table_strain(c.runs[k]) / c.runs[k].strain, 0.0, 1.0);
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      const double left = work > 0 ? elapsed * (total_work - work) / work : NAN;
      std::fprintf(stderr, "%scampaign: %zu done, %zu running, %zu left%s; %.0f %% of the work, time left %s%s",
                   tty ? "\r\033[K" : "", done_before + done, running.size(), queue.size() - next,
                   failed ? (", " + std::to_string(failed) + " failed").c_str() : "", total_work > 0 ? 100 * work / total_work : 100.0,
                   seconds_text(left).c_str(), tty ? "" : "\n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (stop_requested()) {
    // Every run stops at once; each keeps its complete frames and resumes from the last one
    // with the same bits (a last frame written now would fall between the run's frames).
    for (const auto& [pid, k] : running) kill(pid, SIGKILL);
    for (const auto& [pid, k] : running) {
      waitpid(pid, nullptr, 0);
      wall[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - started[k]).count();
      state[k] = folder.inspect(c.runs[k]);
    }
    folder.write_manifest(state, wall);
    std::fprintf(stderr, "%scampaign stopped; every run resumes from its last frame with: pillarlab-cli campaign run %s%s\n",
                 tty ? "\r\033[K" : "", c.path.c_str(), o.dir == default_campaign_dir(c) ? "" : (" --dir " + o.dir).c_str());
    return 130;
  }
  const size_t failed = size_t(std::count_if(state.begin(), state.end(), [](const RunState& s) { return s.status == RunStatus::Failed; }));
  std::fprintf(stderr, "%scampaign '%s': %zu of %zu runs done in '%s'%s\n", tty ? "\r\033[K" : "", c.name.c_str(),
               n - failed, n, o.dir.c_str(), failed ? "; the failed ones are listed above and in manifest.csv" : "");
  return failed ? 1 : 0;
}

int submit(const Options& o, const Args& args) {
  if (!args.flag("slurm")) throw UsageError("campaign submit needs --slurm (the cluster it submits to)");
  const Campaign& c = o.campaign;
  CampaignFolder folder(o.dir, c);
  folder.open_or_check();
  SlurmOptions s;
  s.partition = args.get("partition").value_or("");
  s.account = args.get("account").value_or("");
  s.time = args.get("time").value_or("");
  if (!s.time.empty() && slurm_time_seconds(s.time) <= 0)
    throw UsageError("--time '" + s.time + "' is not a Slurm time limit (M, M:S, H:M:S, D-H, D-H:M or D-H:M:S)");
  s.max_running = args.whole_number("max-running", 0, 0, 100000);
  const bool large = std::any_of(c.runs.begin(), c.runs.end(), [](const CampaignRun& r) { return r.params.n_grains >= 16000; });
  s.cpus_per_task = args.whole_number("cpus-per-task", large ? 2 : 1, 1, 256);
  // The runs not done, but not those whose task is still queued or running (a requeued task,
  // say): two tasks would be two writers of one trajectory.
  const std::vector<std::string> queued = slurm_states(c, folder);
  std::vector<size_t> todo;
  std::vector<RunState> state(c.runs.size());
  size_t in_queue = 0, done = 0;
  for (size_t k = 0; k < c.runs.size(); ++k) {
    state[k] = folder.inspect(c.runs[k]);
    if (state[k].status == RunStatus::Done) ++done;
    if (state[k].status != RunStatus::NotStarted && state[k].status != RunStatus::Partial) continue;
    if (queued[k].empty()) todo.push_back(k);
    else ++in_queue;
  }
  folder.write_manifest(state, folder.manifest_wall_s());
  if (todo.empty()) {
    std::fprintf(stderr, "campaign '%s': nothing to submit: %zu runs done in '%s', %zu with a task in the queue, %zu failed\n",
                 c.name.c_str(), done, o.dir.c_str(), in_queue, c.runs.size() - done - in_queue);
    return 0;
  }
  char self[4096];
  const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) throw CampaignError("cannot find this program's path for the job script");
  self[len] = 0;
  const std::string id = submit_to_slurm(c, folder, todo, s, self);
  std::fprintf(stderr, "campaign '%s': submitted %zu of %zu runs as Slurm job %s (%s/campaign.sbatch); follow it with "
                       "pillarlab-cli campaign status %s\n",
               c.name.c_str(), todo.size(), c.runs.size(), id.c_str(), o.dir.c_str(), c.path.c_str());
  std::printf("%s\n", id.c_str());
  return 0;
}

int collect(const Options& o) {
  CampaignFolder folder(o.dir, o.campaign);
  int complete = 0;
  for (const CampaignRun& r : o.campaign.runs) {
    RunState s = folder.inspect(r);
    if (s.status == RunStatus::Done) {
      try {  // every frame reads back
        pillar::TrajectoryReader in(folder.trajectory(r));
        for (std::int64_t f = 0; f < in.frame_count(); ++f) in.state(f);
        ++complete;
        continue;
      } catch (const pillar::FileError& e) {
        s.problem = e.what();
      }
    }
    std::fprintf(stderr, "run '%s': %s%s%s\n", r.name.c_str(), status_name(s.status), s.problem.empty() ? "" : ": ",
                 s.problem.c_str());
  }
  std::fprintf(stderr, "campaign '%s': %d of %zu runs complete in '%s'\n", o.campaign.name.c_str(), complete,
               o.campaign.runs.size(), o.dir.c_str());
  return complete == int(o.campaign.runs.size()) ? 0 : 1;
}

}  // namespace

int campaign_command(const std::vector<std::string>& words) {
  Args args(words, {"help", "slurm", "quiet"});
  if (args.flag("help") || args.positional().empty()) {
    std::cout << kCampaignHelp;
    return args.flag("help") ? 0 : 2;
  }
  const std::string verb = args.positional()[0];
  if (verb != "plan" && verb != "run" && verb != "submit" && verb != "status" && verb != "collect" && verb != "task" &&
      verb != "report")
    throw UsageError("unknown campaign command '" + verb + "'; the commands are plan, run, submit, status, collect, report and task");
  try {
    const Options o = read_options(args, verb);
    if (verb == "plan") return plan(o);
    if (verb == "status") return status(o);
    if (verb == "submit") return submit(o, args);
    if (verb == "collect") return collect(o);
    if (verb == "report") {
      const CampaignFolder folder(o.dir, o.campaign);
      if (!std::filesystem::exists(o.dir + "/campaign.txt"))
        throw CampaignError("'" + o.dir + "' holds no runs of campaign '" + o.campaign.name +
                            "'; run it first (pillarlab-cli campaign run " + o.campaign.path + ")");
      folder.open_or_check();  // the runs on disk are this campaign's
      return campaign_report(o.campaign, folder, args.get("out").value_or(o.dir + "/report"), args.flag("quiet"));
    }
    if (verb == "task") {
      const std::string word = args.positional()[2];
      const size_t index = size_t(std::strtoul(word.c_str(), nullptr, 10));
      if (word.empty() || word.find_first_not_of("0123456789") != std::string::npos || index >= o.campaign.runs.size())
        throw UsageError("campaign task: '" + word + "' is not a run's index (0 to " +
                         std::to_string(o.campaign.runs.size() - 1) + ")");
      const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
      const int threads = args.whole_number("threads", cpus ? std::max(1, std::atoi(cpus)) : 1, 1, 256);
      const CampaignFolder folder(o.dir, o.campaign);
      folder.open_or_check();  // never a run of a campaign file changed since it was submitted
      return run_slurm_task(o.campaign, folder, index, threads);
    }
    return run(o);
  } catch (const CampaignError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace cli
