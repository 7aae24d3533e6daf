#include "campaign_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

namespace cli {

std::vector<std::string> run_arguments(const CampaignFolder& folder, const CampaignRun& r, RunStatus s, int threads) {
  char strain[32];
  std::snprintf(strain, sizeof strain, "%.17g", r.strain);
  if (s == RunStatus::Partial)
    return {"resume", folder.trajectory(r), "--strain", strain, "--threads", std::to_string(threads), "--quiet"};
  std::vector<std::string> a{"run", "--out", folder.trajectory(r), "--csv", folder.table(r), "--threads",
                             std::to_string(threads), "--quiet"};
  for (const auto& [key, value] : r.settings) {
    a.push_back("--" + key);
    a.push_back(value);
  }
  return a;
}

pid_t start_run_process(const std::vector<std::string>& args, const std::string& log) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(137);  // the parent died before the line above
  setpgid(0, 0);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  std::vector<char*> argv{const_cast<char*>("pillarlab-cli")};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv("/proc/self/exe", argv.data());
  std::perror("pillarlab-cli campaign: cannot start a run");
  _exit(127);
}

}  // namespace cli
