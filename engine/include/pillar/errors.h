// Exception types the engine throws. Each message says what is wrong and what is allowed,
// so front ends can show it as it is.
#pragma once
#include <stdexcept>
#include <string>

namespace pillar {

// A parameter outside its allowed range, or an inconsistent combination.
struct ParamError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A file that is missing, unreadable, not HDF5, not ours, or truncated.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The watchdog stopped a run: non-finite state, overlap too large, or an energy jump.
struct BlowUpError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Long work (a new packing, the app's save or open) stopped because its caller asked (a Cancel
// button, a closing window).
struct Cancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace pillar
