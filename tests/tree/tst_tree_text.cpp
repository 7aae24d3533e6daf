// The tree describes PillarLab as it is: no tracked text file narrates how the project was made
// (numbered rounds of earlier work, work items by number), and every relative link in README.md
// and docs/*.md leads to a file that exists. Each guard is also run on planted files, to show
// that it can fail.
#include <QtTest>

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>

namespace {

struct Finding {
  QString file;
  int line = 0;
  QString text;
};

QString describe(const QList<Finding>& found) {
  QStringList lines;
  for (const Finding& f : found) lines << QString("%1:%2: %3").arg(f.file).arg(f.line).arg(f.text.trimmed());
  return lines.join('\n');
}

// Files to read below `root`: those git tracks where `root` is a checkout (tracked text is what
// the guard is about), else every file but .git and build trees.
QStringList files_below(const QString& root) {
  QProcess git;
  git.start("git", {"-C", root, "ls-files", "-z"});
  if (git.waitForFinished(20000) && git.exitStatus() == QProcess::NormalExit && git.exitCode() == 0) {
    QStringList files;
    for (const QByteArray& name : git.readAllStandardOutput().split('\0'))
      if (!name.isEmpty()) files << QString::fromUtf8(name);
    if (!files.isEmpty()) return files;
  }
  QStringList files;
  QDirIterator it(root, QDir::Files | QDir::Hidden, QDirIterator::Subdirectories);
  const QDir top(root);
  while (it.hasNext()) {
    const QString rel = top.relativeFilePath(it.next());
    const QString first = rel.section('/', 0, 0);
    if (first == ".git" || first.startsWith("build") || first == "runs" || first == "bench-packings") continue;
    files << rel;
  }
  return files;
}

// The text of a file, or nothing for a binary one (a NUL byte) or one over 2 MB.
QStringList text_lines(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly) || f.size() > 2 * 1024 * 1024) return {};
  const QByteArray bytes = f.readAll();
  if (bytes.contains('\0')) return {};
  return QString::fromUtf8(bytes).split('\n');
}

// The phrases with which a tree tells its own history: a round of work named by its number
// (the word "session" and a number), the round of work as such (that word after "this", "the
// last", "an earlier" and the like), and work items by number (the word "issue", "work item" or "ticket" and a number).
const QList<QRegularExpression>& history_patterns() {
  static const QList<QRegularExpression> patterns = [] {
    const auto ci = QRegularExpression::CaseInsensitiveOption;
    return QList<QRegularExpression>{
        QRegularExpression("\\bsessions?\\s+\\d+", ci),
        QRegularExpression("\\b(this|that|the\\s+(last|previous|earlier|next|later)|an?\\s+(earlier|previous|later))\\s+session\\b", ci),
        QRegularExpression("\\bissues?\\s+#?\\d+", ci),
        QRegularExpression("\\b(work\\s+items?|tickets?)\\s+#?\\d+", ci),
    };
  }();
  return patterns;
}

QList<Finding> history_narration(const QString& root) {
  QList<Finding> found;
  auto matches = [](const QString& text) {
    for (const QRegularExpression& p : history_patterns())
      if (p.match(text).hasMatch()) return true;
    return false;
  };
  // A line's start without the comment marks, to read a phrase broken across two lines.
  static const QRegularExpression comment_start("^\\s*(//+|#+|\\*|>)?\\s*");
  for (const QString& rel : files_below(root)) {
    const QStringList lines = text_lines(root + "/" + rel);
    for (int k = 0; k < lines.size(); ++k) {
      const QString next = k + 1 < lines.size() ? QString(lines[k + 1]).remove(comment_start) : QString();
      if (matches(lines[k]) || (!matches(next) && matches(lines[k] + " " + next)))
        found.append({rel, k + 1, lines[k]});
    }
  }
  return found;
}

// Relative links of README.md and docs/*.md ([text](path), ![alt](path)) whose file is missing.
QList<Finding> broken_links(const QString& root) {
  QStringList docs{"README.md"};
  for (const QString& name : QDir(root + "/docs").entryList({"*.md"}, QDir::Files)) docs << "docs/" + name;
  static const QRegularExpression link("\\]\\(([^)\\s]+)(\\s+\"[^\"]*\")?\\)");
  static const QRegularExpression scheme("^[a-zA-Z][a-zA-Z0-9+.-]*:");
  QList<Finding> found;
  for (const QString& doc : docs) {
    const QStringList lines = text_lines(root + "/" + doc);
    const QString dir = QFileInfo(root + "/" + doc).absolutePath();
    for (int k = 0; k < lines.size(); ++k) {
      for (auto m = link.globalMatch(lines[k]); m.hasNext();) {
        QString target = m.next().captured(1);
        if (scheme.match(target).hasMatch() || target.startsWith('#')) continue;
        target = target.section('#', 0, 0);
        if (!QFileInfo::exists(dir + "/" + target)) found.append({doc, k + 1, target});
      }
    }
  }
  return found;
}

void write(const QString& path, const QString& text) {
  QDir().mkpath(QFileInfo(path).absolutePath());
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write(text.toUtf8());
}

}  // namespace

class TstTreeText : public QObject {
  Q_OBJECT

 private slots:
  void theTreeTellsNoHistory() {
    const QList<Finding> found = history_narration(PILLAR_SOURCE_DIR);
    if (!found.isEmpty()) qWarning().noquote() << describe(found);
    QVERIFY2(found.isEmpty(), qPrintable(QString("%1 lines tell the history of the tree (listed above); it "
                                                 "belongs in git's log").arg(found.size())));
  }

  void everyRelativeLinkLeadsToAFile() {
    const QList<Finding> found = broken_links(PILLAR_SOURCE_DIR);
    if (!found.isEmpty()) qWarning().noquote() << describe(found);
    QVERIFY2(found.isEmpty(), qPrintable(QString("%1 links lead to missing files (listed above)").arg(found.size())));
    QVERIFY(QFileInfo::exists(QString(PILLAR_SOURCE_DIR) + "/docs/model.md"));
  }

  // Phrases of the kinds the tree used to carry, planted in a scratch tree (written in pieces
  // here so that this file does not carry them itself), are each found; present-tense text is not.
  void plantedHistoryIsFound() {
    QTemporaryDir dir;
    const QString s = "sess", i = "iss";
    const QStringList planted{
        "Since " + s + "ion 9 a trajectory is written in SWMR mode.",
        "// the branch (measured in the README, Benchmarks, " + s + "ions 16 and 17)",
        "// " + i + "ue 5's target for the engine: under 1 KB per grain",
        "# to measure the speed ratio of " + i + "ue #5 on the same states",
        "What the last " + s + "ion measured stays in the table.",
        "It closes work it" + QString("em 12."),
        "// as the runs of " + s + "ion\n// 15 showed",
    };
    for (int k = 0; k < planted.size(); ++k) {
      write(dir.path() + QString("/f%1.cpp").arg(k), "int a;\n" + planted[k] + "\nint b;\n");
      const QList<Finding> found = history_narration(dir.path());
      QCOMPARE(found.size(), 1);
      QCOMPARE(found[0].line, 2);
      QFile::remove(dir.path() + QString("/f%1.cpp").arg(k));
    }
    write(dir.path() + "/clean.md",
          "Each session of the app keeps its timeline.\nThe issue is the bar's speed.\n"
          "Rounds of 10 steps; 5 sessions in class.\n");
    const QList<Finding> clean = history_narration(dir.path());
    QVERIFY2(clean.isEmpty(), qPrintable(describe(clean)));
  }

  void plantedBrokenLinkIsFound() {
    QTemporaryDir dir;
    write(dir.path() + "/docs/model.md", "# Model\n[back](../README.md)\n");
    write(dir.path() + "/docs/images/app.png", "png");
    write(dir.path() + "/README.md",
          "![app](docs/images/app.png)\n[model](docs/model.md#3-forces) [web](https://example.org)\n"
          "[anchor](#tests)\n");
    QVERIFY2(broken_links(dir.path()).isEmpty(), qPrintable(describe(broken_links(dir.path()))));
    write(dir.path() + "/docs/testing.md", "see [formats](file-formats.md \"the formats\")\n");
    const QList<Finding> found = broken_links(dir.path());
    QCOMPARE(found.size(), 1);
    QCOMPARE(found[0].file, QString("docs/testing.md"));
    QCOMPARE(found[0].text, QString("file-formats.md"));
  }
};

QTEST_APPLESS_MAIN(TstTreeText)
#include "tst_tree_text.moc"
