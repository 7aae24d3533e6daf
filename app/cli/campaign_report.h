// `campaign report`: the study's comparison figures across a campaign's runs, with their CSVs.
// Each run's slow measurements (kappa, the crossover fit, the shear-line width) are cached in
// the report folder and made again only when the run's trajectory changed.
#pragma once
#include <string>

#include "campaign_folder.h"

namespace cli {

// Writes the figures (PNG, PDF) and CSVs into `out`; returns the exit code (1 when no run is done).
int campaign_report(const Campaign& c, const CampaignFolder& folder, const std::string& out, bool quiet);

}  // namespace cli
