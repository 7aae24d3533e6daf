#include "campaign_folder.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "pillar/errors.h"
#include "pillar/run_plan.h"
#include "pillar/trajectory.h"

namespace cli {

namespace fs = std::filesystem;

namespace {
constexpr const char* kSnapshotVersionLine = "# pillarlab-campaign folder format 1";

std::string settings_text(const CampaignRun& r) {
  std::string text;
  for (const auto& [key, value] : r.settings) text += (text.empty() ? "" : ", ") + key + " = " + value;
  return text;
}

// "run <name>: <settings>" lines of a campaign.txt, by run name.
std::map<std::string, std::string> runs_in(const std::string& text) {
  std::map<std::string, std::string> runs;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("run ", 0) != 0) continue;
    const size_t colon = line.find(": ");
    if (colon != std::string::npos) runs[line.substr(4, colon - 4)] = line.substr(colon + 2);
  }
  return runs;
}
}  // namespace

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::NotStarted: return "not started";
    case RunStatus::Partial: return "partial";
    case RunStatus::Running: return "running";
    case RunStatus::Done: return "done";
    case RunStatus::Failed: return "failed";
  }
  return "?";
}

CampaignFolder::CampaignFolder(std::string dir, const Campaign& campaign) : dir_(std::move(dir)), campaign_(campaign) {}

std::string CampaignFolder::snapshot_text() const {
  std::string text = std::string(kSnapshotVersionLine) + "\ncampaign = " + campaign_.name + "\n";
  for (const CampaignRun& r : campaign_.runs) text += "run " + r.name + ": " + settings_text(r) + "\n";
  return text;
}

void CampaignFolder::open_or_check() const {
  const std::string snapshot = dir_ + "/campaign.txt";
  std::error_code ec;
  if (fs::exists(dir_) && !fs::is_directory(dir_))
    throw CampaignError("'" + dir_ + "' is a file, not a campaign folder; choose another with --dir");
  if (!fs::exists(snapshot)) {
    if (fs::exists(dir_) && !fs::is_empty(dir_, ec))
      throw CampaignError("'" + dir_ + "' exists and holds no campaign.txt: it is not this campaign's folder; "
                          "choose another with --dir");
    fs::create_directories(dir_, ec);
    if (ec) throw CampaignError("cannot create the campaign folder '" + dir_ + "': " + ec.message());
    const std::string partial = snapshot + ".partial";
    {
      std::ofstream out(partial);
      out << snapshot_text();
      if (!out) throw CampaignError("cannot write '" + partial + "'");
    }
    fs::rename(partial, snapshot);
    return;
  }
  std::ifstream in(snapshot);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str() == snapshot_text()) return;
  const auto before = runs_in(text.str()), now = runs_in(snapshot_text());
  std::string differences;
  for (const auto& [name, settings] : before) {
    const auto it = now.find(name);
    if (it == now.end()) differences += "\n  removed: run " + name + " (" + settings + ")";
    else if (it->second != settings)
      differences += "\n  changed: run " + name + ": was " + settings + "; now " + it->second;
  }
  for (const auto& [name, settings] : now)
    if (!before.count(name)) differences += "\n  added: run " + name + " (" + settings + ")";
  if (differences.empty()) differences = "\n  the campaign's name";
  throw CampaignError("'" + campaign_.path + "' has changed since its runs in '" + dir_ +
                      "' started, and runs are never mixed:" + differences +
                      "\nRestore the file, or run it as a new campaign in another folder with --dir <folder>.");
}

RunState CampaignFolder::inspect(const CampaignRun& r) const {
  RunState s;
  const std::string h5 = trajectory(r);
  std::error_code ec;
  if (!fs::exists(h5)) {
    fs::remove(table(r), ec);  // a table without its trajectory holds nothing to keep
    return s;
  }
  try {
    pillar::TrajectoryReader reader(h5);
    if (reader.frame_count() == 0) {
      fs::remove(h5, ec);
      fs::remove(table(r), ec);
      return s;
    }
    const pillar::WorldState last = reader.state(reader.frame_count() - 1);
    const std::int64_t end = pillar::RunPlan::steps_for_strain(reader.params(), last.height0_m, r.strain);
    s.strain = double(last.step) * reader.params().bar_velocity_m_per_s() * reader.params().dt_s / last.height0_m;
    s.status = last.step >= end ? RunStatus::Done : RunStatus::Partial;
  } catch (const pillar::FileError& e) {
    s.status = RunStatus::Failed;
    s.problem = e.what();
  }
  return s;
}

double CampaignFolder::table_strain(const CampaignRun& r) const {
  std::ifstream in(table(r), std::ios::binary);
  if (!in) return 0;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(std::max<std::streamoff>(0, size - 1024));
  std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The last whole line: step,time_s,strain,...
  const size_t end = tail.find_last_of('\n');
  if (end == std::string::npos) return 0;
  const size_t start = tail.find_last_of('\n', end == 0 ? 0 : end - 1);
  const std::string line = tail.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1));
  const size_t c1 = line.find(','), c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
  if (c2 == std::string::npos) return 0;
  return std::strtod(line.c_str() + c2 + 1, nullptr);
}

void CampaignFolder::write_manifest(const std::vector<RunState>& states, const std::vector<double>& wall_s) const {
  const std::string path = dir_ + "/manifest.csv", partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << "run,status,strain,wall_s,problem\n";
    for (size_t k = 0; k < campaign_.runs.size(); ++k) {
      char strain[32], wall[32];
      std::snprintf(strain, sizeof strain, "%.6g", states[k].strain);
      std::snprintf(wall, sizeof wall, "%.1f", wall_s[k]);
      std::string problem = states[k].problem;
      for (char& ch : problem)
        if (ch == ',' || ch == '\n') ch = ';';
      out << campaign_.runs[k].name << "," << status_name(states[k].status) << "," << strain << "," << wall << ","
          << problem << "\n";
    }
    if (!out) return;  // the manifest is a record; the runs' own files are what counts
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
}

std::vector<double> CampaignFolder::manifest_wall_s() const {
  std::vector<double> wall(campaign_.runs.size(), 0.0);
  std::ifstream in(dir_ + "/manifest.csv");
  std::map<std::string, double> by_name;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) f.push_back(cell);
    if (f.size() >= 4) by_name[f[0]] = std::strtod(f[3].c_str(), nullptr);
  }
  for (size_t k = 0; k < campaign_.runs.size(); ++k)
    if (by_name.count(campaign_.runs[k].name)) wall[k] = by_name[campaign_.runs[k].name];
  return wall;
}

std::string default_campaign_dir(const Campaign& c) { return c.name; }

}  // namespace cli
