// Qt's own messages, filtered for the CLI and the GUI alike.
#pragma once

namespace report {

// Installs a message handler (before the QApplication is made) that drops Qt's note that
// $XDG_RUNTIME_DIR is unset: root shells, CI and `./pillarlab.sh run` on a fresh machine have no
// such directory, and the note says nothing about the program's work, yet it came first on
// stderr every time. Every other message goes to Qt's default handler.
void drop_qt_runtime_dir_note();

}  // namespace report
