// Campaign files: a sweep of runs as one plain-text file (docs/file-formats.md, "Campaigns").
//
//   name = size_series_fast           the campaign's name (default: the file's stem)
//   strain = 0.2                      every run's target strain
//   every = 0.01                      strain between frames (default 0.001)
//   samples-per-frame = 10            stress-strain samples per frame (default 10)
//   accuracy = fastest                exact (default): the parameters as given; fastest: dt and the
//                                     bar speed-up of the fastest setting within the noise floor
//   mu-g = 0.2                        a base parameter: any of `pillarlab-cli run --help`
//   vary n = 1000, 4000, 16000        an axis: the runs are every combination of the axes
//   when n = 16000: every = 0.02      a per-run override, for the runs that match
//
// Errors name the file, the line and the key, with what is allowed.
#pragma once
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pillar/params.h"

namespace cli {

struct CampaignError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CampaignRun {
  std::string name;  // from its axis values, e.g. "n1000_seed2": its files are <name>.h5, .csv
  pillar::Params params;
  double strain = 0, every = 0.001;
  int samples_per_frame = 10;
  // What makes the run what it is, as "key = value" in a fixed order: the campaign folder keeps
  // it, and a changed campaign is told from it.
  std::vector<std::pair<std::string, std::string>> settings;
};

struct Campaign {
  std::string path, name;
  std::string accuracy = "exact";  // or "fastest"
  std::string accuracy_note;       // what "fastest" picked, and its measured error
  std::vector<CampaignRun> runs;   // in the order of the axes, the first slowest
};

Campaign parse_campaign(const std::string& text, const std::string& path);
Campaign read_campaign(const std::string& path);

}  // namespace cli
