// Outputs never land on an input or on each other: the paths are compared after resolving links
// (and hard links, where both exist), before any work starts.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace cli {

// Throws UsageError naming the options if an output is the same file as an input or as another
// output. `inputs` and `outputs` are (option or role, path) pairs; empty paths are skipped.
void refuse_clashing_paths(const std::vector<std::pair<std::string, std::string>>& inputs,
                           const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace cli
