// The stress-strain table (CSV): each sample in SI and in the study's units.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "pillar/observables.h"
#include "pillar/units.h"

namespace cli {

class StressTable {
 public:
  // Writes the header and `previous` rows (a resumed run rewrites what the file already had).
  StressTable(const std::string& path, const pillar::Params& params,
              const std::vector<pillar::Observables>& previous = {});
  ~StressTable();
  void add(const pillar::Observables& o);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  pillar::StudyUnits units_;
};

}  // namespace cli
