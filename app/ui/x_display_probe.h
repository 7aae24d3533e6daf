// Whether an X server answers at a $DISPLAY, asked by connecting to its socket before Qt does:
// Qt's xcb plugin aborts the process (core dump, plugin message) on a stale $DISPLAY, as left
// behind by an ended ssh -X session or a stopped Xvfb.
#pragma once
#include <string>

namespace ui {

enum class XAnswer { Answers, Silent, Unknown };

// ":N[.S]" and "unix:N" are tried on the local socket /tmp/.X11-unix/XN (abstract and file);
// "host:N" on TCP port 6000 + N (at most `timeout_ms`). Unknown for forms it does not read
// (a path, as macOS's launchd gives): Qt then decides.
XAnswer probe_x_display(const std::string& display, int timeout_ms = 2000);

}  // namespace ui
