#include "campaign_slurm.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "campaign_process.h"

namespace cli {

namespace {

// Runs a command (no shell words from the user reach it unquoted) and returns its output.
std::string output_of(const std::string& command, int* status) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) {
    *status = -1;
    return "cannot start: " + command;
  }
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  *status = pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// Single quotes for sh.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string absolute(const std::string& path) {
  char* real = realpath(path.c_str(), nullptr);
  std::string r = real ? real : path;
  std::free(real);
  return r;
}

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_task_signal(int s) { g_signal = s; }

}  // namespace

double slurm_time_seconds(const std::string& limit) {
  if (limit.empty()) return -1;
  long days = 0;
  std::string rest = limit;
  const size_t dash = limit.find('-');
  if (dash != std::string::npos) {
    days = std::strtol(limit.substr(0, dash).c_str(), nullptr, 10);
    rest = limit.substr(dash + 1);
  }
  std::vector<long> parts;
  std::stringstream in(rest);
  for (std::string p; std::getline(in, p, ':');) {
    if (p.empty() || p.find_first_not_of("0123456789") != std::string::npos) return -1;
    parts.push_back(std::strtol(p.c_str(), nullptr, 10));
  }
  if (parts.empty() || parts.size() > 3) return -1;
  double s = 0;
  if (dash != std::string::npos) {  // D-H, D-H:M, D-H:M:S
    const long h = parts[0], m = parts.size() > 1 ? parts[1] : 0, sec = parts.size() > 2 ? parts[2] : 0;
    s = ((days * 24 + h) * 60 + m) * 60.0 + sec;
  } else if (parts.size() == 1) {  // M
    s = parts[0] * 60.0;
  } else if (parts.size() == 2) {  // M:S
    s = parts[0] * 60.0 + parts[1];
  } else {  // H:M:S
    s = (parts[0] * 60.0 + parts[1]) * 60.0 + parts[2];
  }
  return s > 0 ? s : -1;
}

std::string submit_to_slurm(const Campaign& c, const CampaignFolder& folder, const std::vector<size_t>& indices,
                            const SlurmOptions& o, const std::string& program) {
  const std::string dir = absolute(folder.dir());
  std::string array;
  for (size_t k : indices) array += (array.empty() ? "" : ",") + std::to_string(k);
  if (o.max_running > 0) array += "%" + std::to_string(o.max_running);
  const std::string script = dir + "/campaign.sbatch";
  {
    std::ofstream s(script);
    s << "#!/bin/bash\n"
      << "# Written by pillarlab-cli campaign submit: one array task per run of '" << c.name << "'.\n"
      << "#SBATCH --job-name=pillarlab-" << c.name << "\n"
      << "#SBATCH --array=" << array << "\n"
      << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
      << "#SBATCH --output=" << dir << "/slurm-%A_%a.out\n"
      << "#SBATCH --open-mode=append\n"
      << "#SBATCH --requeue\n";
    if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
    if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
    if (!o.time.empty()) {
      // The signal before the limit leaves the run time to write its last frame and requeue.
      const double limit = slurm_time_seconds(o.time);
      const int lead = int(std::min(300.0, std::max(30.0, limit / 10)));
      s << "#SBATCH --time=" << o.time << "\n#SBATCH --signal=B:USR1@" << lead << "\n";
    }
    s << "exec " << quoted(program) << " campaign task " << quoted(absolute(c.path)) << " \"$SLURM_ARRAY_TASK_ID\" --dir "
      << quoted(dir) << " --threads " << o.cpus_per_task << "\n";
    if (!s) throw CampaignError("cannot write '" + script + "'");
  }
  int status = 0;
  const std::string out = output_of("sbatch --parsable " + quoted(script), &status);
  if (status != 0) throw CampaignError("sbatch refused the campaign's job array: " + out);
  const std::string id = out.substr(0, out.find(';'));
  std::ofstream jobs(dir + "/slurm_jobs.csv", std::ios::app);
  if (jobs.tellp() == 0) jobs << "job_id,array\n";
  jobs << id << "," << array << "\n";
  return id;
}

std::vector<std::string> slurm_states(const Campaign& c, const CampaignFolder& folder) {
  std::vector<std::string> states(c.runs.size());
  std::ifstream jobs(folder.dir() + "/slurm_jobs.csv");
  std::string line, ids;
  std::getline(jobs, line);
  while (std::getline(jobs, line))
    if (!line.empty()) ids += (ids.empty() ? "" : ",") + line.substr(0, line.find(','));
  if (ids.empty()) return states;
  int status = 0;
  // -r: one line per array task, "<job>_<index> <state>".
  const std::string out = output_of("squeue -h -r -j " + quoted(ids) + " -o '%i %T'", &status);
  if (status != 0) return states;
  std::stringstream in(out);
  while (std::getline(in, line)) {
    const size_t under = line.find('_'), space = line.find(' ');
    if (under == std::string::npos || space == std::string::npos || space < under) continue;
    const size_t index = size_t(std::strtoul(line.substr(under + 1, space - under - 1).c_str(), nullptr, 10));
    if (index < states.size()) states[index] = line.substr(space + 1);
  }
  return states;
}

int run_slurm_task(const Campaign& c, const CampaignFolder& folder, size_t index, int threads) {
  const CampaignRun& r = c.runs[index];
  const RunState before = folder.inspect(r);
  if (before.status == RunStatus::Done) {
    std::fprintf(stderr, "run '%s' is done already\n", r.name.c_str());
    return 0;
  }
  if (before.status == RunStatus::Failed) {
    std::fprintf(stderr, "run '%s' cannot go on: %s\n", r.name.c_str(), before.problem.c_str());
    return 1;
  }
  std::signal(SIGUSR1, on_task_signal);
  std::signal(SIGTERM, on_task_signal);
  std::signal(SIGINT, on_task_signal);
  const pid_t child = start_run_process(run_arguments(folder, r, before.status, threads), folder.log(r));
  std::fprintf(stderr, "run '%s': %s with %d thread%s\n", r.name.c_str(),
               before.status == RunStatus::Partial ? "resumed from its last frame" : "started", threads, threads > 1 ? "s" : "");
  int code = 0;
  bool asked = false;
  while (waitpid(child, &code, WNOHANG) == 0) {
    if (g_signal && !asked) {
      kill(child, SIGTERM);  // the run writes a last frame and ends
      asked = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const int exit = WIFEXITED(code) ? WEXITSTATUS(code) : 128 + WTERMSIG(code);
  if (g_signal == SIGUSR1) {
    // The time limit is near: requeue this task, which resumes from the frame just written.
    const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
    const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
    const std::string id = job && task ? std::string(job) + "_" + task : std::getenv("SLURM_JOB_ID") ? std::getenv("SLURM_JOB_ID") : "";
    int status = 0;
    const std::string out = id.empty() ? "no SLURM_JOB_ID" : output_of("scontrol requeue " + quoted(id), &status);
    std::fprintf(stderr, "run '%s': stopped before the time limit at its last frame; %s\n", r.name.c_str(),
                 status == 0 && !id.empty() ? ("requeued " + id).c_str() : ("not requeued: " + out).c_str());
    return 0;
  }
  if (g_signal) std::fprintf(stderr, "run '%s': stopped at its last frame (signal %d)\n", r.name.c_str(), int(g_signal));
  else std::fprintf(stderr, "run '%s': %s (exit code %d)\n", r.name.c_str(), exit == 0 ? "done" : "failed", exit);
  return exit;
}

}  // namespace cli
