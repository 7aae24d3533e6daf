// Ctrl-C, kill and a closed terminal (SIGINT, SIGTERM, SIGHUP) ask long commands to stop between
// units of work, so that what they write is finished properly (a trajectory's last frame, a
// movie's index) instead of being cut off mid-write.
#pragma once

namespace cli {

void install_stop_signals();  // from then on the signals only set the flag
bool stop_requested();

}  // namespace cli
