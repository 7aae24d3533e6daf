#include "output_paths.h"

#include <filesystem>

#include "cli_args.h"

namespace cli {

namespace {

namespace fs = std::filesystem;

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  // One does not exist yet: compare where they would be, links resolved as far as they exist.
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec), cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return ca == cb;
}

}  // namespace

void refuse_clashing_paths(const std::vector<std::pair<std::string, std::string>>& inputs,
                           const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (size_t k = 0; k < outputs.size(); ++k) {
    const auto& [option, path] = outputs[k];
    if (path.empty()) continue;
    for (const auto& [role, input] : inputs)
      if (!input.empty() && same_file(path, input))
        throw UsageError(option + " '" + path + "' is the " + role + " '" + input +
                         "' itself; writing it would destroy it: choose another " + option);
    for (size_t j = 0; j < k; ++j)
      if (!outputs[j].second.empty() && same_file(path, outputs[j].second))
        throw UsageError(option + " '" + path + "' and " + outputs[j].first + " '" + outputs[j].second +
                         "' are the same file; give each output its own name");
  }
}

}  // namespace cli
