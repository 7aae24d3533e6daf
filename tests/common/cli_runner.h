// Runs pillarlab-cli (path from the PILLARLAB_CLI environment variable, set by CTest).
#pragma once
#include <QProcess>
#include <QString>
#include <QStringList>
#include <QtTest>

struct CliResult {
  int exit_code = -1;
  QString out, err;
};

inline QString cli_path() { return qEnvironmentVariable("PILLARLAB_CLI"); }

inline CliResult run_cli(const QStringList& args, int timeout_ms = 600000) {
  QProcess p;
  p.start(cli_path(), args);
  CliResult r;
  if (!p.waitForFinished(timeout_ms)) {
    p.kill();
    p.waitForFinished();
    r.err = "timed out";
    return r;
  }
  r.exit_code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromLocal8Bit(p.readAllStandardOutput());
  r.err = QString::fromLocal8Bit(p.readAllStandardError());
  return r;
}
