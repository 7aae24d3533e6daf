// Presets: small text files of "key = value" lines (keys as the CLI options, e.g. mu-g = 0.3),
// with "#" comments and an optional "name = ..." shown in menus. Values go through the
// parameter table, so every preset is validated like any other input.
#pragma once
#include <string>

#include "pillar/params.h"

namespace pillar {

struct Preset {
  std::string name;
  Params params;
};

// Applies `text` to `base`; throws ParamError naming the line for an unknown key, a bad number or
// a value out of range.
Preset parse_preset(const std::string& text, const Params& base = Params{});

}  // namespace pillar
