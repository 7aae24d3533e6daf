// The subcommands of pillarlab-cli. Each takes the words after its name and returns the exit code:
// 0 success, 1 bad input, 2 usage, 3 unstable simulation, 130 interrupted (the file stays valid).
#pragma once
#include <string>
#include <vector>

namespace cli {
int run_command(const std::vector<std::string>& words);
int resume_command(const std::vector<std::string>& words);
int pack_command(const std::vector<std::string>& words);
int analyze_command(const std::vector<std::string>& words);
int export_command(const std::vector<std::string>& words);
int report_command(const std::vector<std::string>& words);
int render_command(const std::vector<std::string>& words);
int campaign_command(const std::vector<std::string>& words);
}  // namespace cli
