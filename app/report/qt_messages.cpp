#include "qt_messages.h"

#include <QString>
#include <QtGlobal>

namespace report {

namespace {
QtMessageHandler qt_default_handler = nullptr;
void without_runtime_dir_note(QtMsgType type, const QMessageLogContext& context, const QString& text) {
  if (text.startsWith("QStandardPaths: XDG_RUNTIME_DIR not set")) return;
  qt_default_handler(type, context, text);
}
}  // namespace

void drop_qt_runtime_dir_note() {
  const QtMessageHandler previous = qInstallMessageHandler(without_runtime_dir_note);
  if (previous != without_runtime_dir_note) qt_default_handler = previous;  // installed once
}

}  // namespace report
