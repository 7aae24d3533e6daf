// Command-line options: "--key value" pairs and bare "--flag"s, with unknown options refused.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pillar/params.h"

namespace cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  // flags: options that take no value. Throws UsageError for "--x" without a value.
  Args(const std::vector<std::string>& words, const std::set<std::string>& flags);
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  bool flag(const std::string& key) const { return flags_.count(key) > 0; }
  std::optional<std::string> get(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  // A whole number in [lo, hi]; throws UsageError naming --key, what it got and the range
  // ("12.5" frames per second is refused, not cut to 12).
  int whole_number(const std::string& key, int fallback, int lo, int hi) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // Throws UsageError naming the first option not in `allowed` (nor a parameter key).
  void check_known(const std::set<std::string>& allowed, bool allow_params) const;
  // Applies every parameter option (see pillar::param_table) to p.
  void apply_params(pillar::Params& p) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

// "--kn <N/m>  normal stiffness k_n (study: ...) [100 .. 1e6]" lines for --help.
std::string param_help();

}  // namespace cli
