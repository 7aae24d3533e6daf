// Parameters as attributes of /parameters, shared by trajectory and packing files.
#pragma once
#include <hdf5.h>

#include "pillar/params.h"

namespace pillar {
void write_params(hid_t group, const Params& p);
Params read_params(hid_t group);
}  // namespace pillar
