// Where Play pauses by itself: the study compresses to strain 0.2; 0.9 is the most any run
// compresses (pillarlab-cli run --strain). 0 means never.
#pragma once

namespace sim {
inline constexpr double kDefaultPauseStrain = 0.2;
inline constexpr double kMaxPauseStrain = 0.9;
}  // namespace sim
