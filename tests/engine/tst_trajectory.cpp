// HDF5 trajectories: round trip of the full state, appending after an unfinished frame, and a
// clear FileError (never a crash) for missing, empty, foreign, text and truncated files.
#include <QtTest>

#include <hdf5.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <iterator>
#include <fstream>

#include "pillar/errors.h"
#include "pillar/trajectory.h"
#include "pillar/world.h"
#include "test_scenes.h"

namespace {
QString expect_file_error(const std::string& path) {
  try {
    pillar::TrajectoryReader r(path);
  } catch (const pillar::FileError& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}
}  // namespace

class TstTrajectory : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::string path(const char* name) const { return (dir_.path() + "/" + name).toStdString(); }

 private slots:
  // A writer that dies without closing its file (as after SIGKILL between two flushes): a child
  // process writes 60 frames in single-writer mode and leaves with _exit, so HDF5 never closes
  // the file, whose superblock still marks it open for writing. Every frame reads back (as a
  // SWMR reader), and an append (resume) clears the marks and continues it. (A kill inside a
  // flush can also leave the recorded end of allocated space short of chunks already indexed;
  // that case needs a kill at the right moment, and tst_crash_safety's random kills cover it.)
  void aFileWhoseWriterDiedReadsAndContinues() {
    const pillar::Params p = scenes::fast_compression(200);
    const std::string file = path("died.h5");
    const pid_t child = fork();
    QVERIFY(child >= 0);
    if (child == 0) {
      pillar::World w(p, scenes::pillar_packing(200, 1));
      pillar::TrajectoryWriter* out = new pillar::TrajectoryWriter(file, w);  // never closed
      for (int f = 0; f < 60; ++f) {
        out->write_sample(w.observe());
        out->write_frame(w);
        w.advance(200);
      }
      _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    QVERIFY(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    pillar::WorldState last;
    {
      pillar::TrajectoryReader in(file);
      QCOMPARE(in.frame_count(), std::int64_t(60));
      for (int f = 0; f < 60; ++f) last = in.state(f);
    }
    {
      pillar::TrajectoryWriter out = pillar::TrajectoryWriter::append(file);
      pillar::World w(last);
      for (int f = 0; f < 5; ++f) {
        w.advance(200);
        out.write_frame(w);
      }
    }
    pillar::TrajectoryReader in(file);
    QCOMPARE(in.frame_count(), std::int64_t(65));
    QCOMPARE(in.state(64).step, last.step + 1000);
  }

  // One writer per trajectory: while one writes (in single-writer mode, where HDF5 has let go
  // of its own lock), an append or a new file over it is refused with the reason and changes
  // nothing, and a reader still opens it; once the writer is gone, the append works.
  void aSecondWriterIsRefusedWhileOneWrites() {
    const pillar::Params p = scenes::fast_compression(200);
    const std::string file = path("live.h5");
    pillar::World w(p, scenes::pillar_packing(200, 1));
    auto refusal = [&](const std::function<void()>& open_as_writer) {
      try {
        open_as_writer();
      } catch (const pillar::FileError& e) {
        return QString::fromStdString(e.what());
      }
      return QString();
    };
    {
      pillar::TrajectoryWriter live(file, w);
      for (int f = 0; f < 3; ++f) {
        live.write_frame(w);
        w.advance(100);
      }
      const QString appending = refusal([&] { pillar::TrajectoryWriter::append(file); });
      const QString replacing = refusal([&] { pillar::TrajectoryWriter(file, w); });
      QVERIFY2(appending.contains("is open in another program") && appending.contains("nothing was changed"), qPrintable(appending));
      QVERIFY2(replacing.contains("is open in another program"), qPrintable(replacing));
      QCOMPARE(pillar::TrajectoryReader(file).frame_count(), std::int64_t(3));  // readers still welcome
      live.write_frame(w);  // and the writer goes on
    }
    QCOMPARE(pillar::TrajectoryReader(file).frame_count(), std::int64_t(4));
    QVERIFY(refusal([&] { pillar::TrajectoryWriter::append(file).write_frame(w); }).isEmpty());
    QCOMPARE(pillar::TrajectoryReader(file).frame_count(), std::int64_t(5));
  }

  // The app's Save: an existing file changes only once the new one is whole; an abandoned save
  // (an exception, a full disk) leaves it byte for byte and no partial file behind; a file a
  // run is writing is refused.
  void aReplacementChangesTheFileOnlyWhenWhole() {
    const pillar::Params p = scenes::fast_compression(200);
    pillar::World w(p, scenes::pillar_packing(200, 1));
    const std::string file = path("kept.h5"), partial = file + ".partial";
    auto bytes = [](const std::string& f) {
      std::ifstream in(f, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    {
      pillar::TrajectoryWriter original(file, w);
      original.write_frame(w);
      original.write_frame(w);
    }
    const std::string before = bytes(file);
    {
      pillar::TrajectoryReplacement abandoned(file, w);
      abandoned.writer().write_frame(w);
      QVERIFY(std::filesystem::exists(partial));
      QVERIFY(bytes(file) == before);  // untouched while the new one is written
    }
    QVERIFY(!std::filesystem::exists(partial));
    QVERIFY(bytes(file) == before);
    {
      pillar::TrajectoryReplacement saved(file, w);
      for (int f = 0; f < 3; ++f) {
        saved.writer().write_frame(w);
        w.advance(50);
      }
      saved.commit();
    }
    QVERIFY(!std::filesystem::exists(partial));
    QCOMPARE(pillar::TrajectoryReader(file).frame_count(), std::int64_t(3));
    pillar::TrajectoryWriter live(path("being_written.h5"), w);
    live.write_frame(w);
    QString refused;
    try {
      pillar::TrajectoryReplacement over_a_live_run(path("being_written.h5"), w);
    } catch (const pillar::FileError& e) {
      refused = e.what();
    }
    QVERIFY2(refused.contains("is open in another program"), qPrintable(refused));
  }

  void roundTripIsExact() {
    const pillar::Params p = scenes::fast_compression(200);
    pillar::World w(p, scenes::pillar_packing(200, 1));
    const std::string file = path("round.h5");
    std::vector<pillar::WorldState> written;
    {
      pillar::TrajectoryWriter out(file, w);
      for (int f = 0; f < 4; ++f) {
        out.write_sample(w.observe());
        out.write_frame(w);
        written.push_back(w.state());
        w.advance(3000);
      }
    }
    pillar::TrajectoryReader in(file);
    QCOMPARE(in.frame_count(), std::int64_t(4));
    QCOMPARE(in.grain_count(), 200);
    QCOMPARE(in.params().bar_speedup, p.bar_speedup);
    QCOMPARE(in.params().seed, p.seed);
    QCOMPARE(in.samples().size(), size_t(4));
    for (int f = 0; f < 4; ++f) {
      const pillar::WorldState s = in.state(f);
      const pillar::WorldState& e = written[f];
      QCOMPARE(s.step, e.step);
      QVERIFY(s.x_m == e.x_m && s.y_m == e.y_m && s.vx_m_per_s == e.vx_m_per_s);
      QVERIFY(s.omega_rad_per_s == e.omega_rad_per_s && s.fx_N == e.fx_N && s.torque_N_m == e.torque_N_m);
      QVERIFY(s.species == e.species && s.id == e.id && s.ut_top_m == e.ut_top_m);
      QCOMPARE(s.contacts.size(), e.contacts.size());
      for (size_t k = 0; k < s.contacts.size(); ++k) {
        QCOMPARE(s.contacts[k].i, e.contacts[k].i);
        QCOMPARE(s.contacts[k].ut_x, e.contacts[k].ut_x);
        QCOMPARE(s.contacts[k].ut_signed_m, e.contacts[k].ut_signed_m);  // a resting contact's exact force
      }
      QCOMPARE(s.bar_work_J, e.bar_work_J);
    }
    QVERIFY(in.state(3).contacts.size() > 10);
  }

  // The reader branches on /pillarlab's format_version (docs/file-formats.md). A version 2 file
  // has three shear columns; a version 1 file made from it with two (as the oldest files have)
  // reads with the signed length left to the restart, which derives it from u and the
  // positions, and an append keeps it version 1. Two columns in a version 2 file, and a version
  // newer than this build's, are refused with the reason.
  void bothFormatVersionsRead() {
    const pillar::Params p = scenes::fast_compression(200);
    pillar::World w(p, scenes::pillar_packing(200, 1));
    const std::string v2 = path("format2.h5"), v1 = path("format1.h5");
    {
      pillar::TrajectoryWriter out(v2, w);
      for (int f = 0; f < 3; ++f) {
        out.write_frame(w);
        w.advance(3000);
      }
    }
    const pillar::WorldState written = pillar::TrajectoryReader(v2).state(2);
    QCOMPARE(pillar::TrajectoryReader(v2).format_version(), 2L);
    QVERIFY(written.contacts.size() > 10);
    for (const auto& c : written.contacts) QVERIFY(!std::isnan(c.ut_signed_m));

    std::filesystem::copy_file(v2, v1);
    {  // the same file in format 1: two shear columns
      hid_t f = H5Fopen(v1.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      const char* shear = "/pillarlab/contacts/shear_displacement";
      hid_t d = H5Dopen2(f, shear, H5P_DEFAULT);
      hid_t space = H5Dget_space(d);
      hsize_t dims[2];
      H5Sget_simple_extent_dims(space, dims, nullptr);
      std::vector<double> rows3(dims[0] * 3);
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows3.data());
      H5Sclose(space);
      H5Dclose(d);
      H5Ldelete(f, shear, H5P_DEFAULT);
      std::vector<double> rows2;
      for (hsize_t k = 0; k < dims[0]; ++k) rows2.insert(rows2.end(), {rows3[3 * k], rows3[3 * k + 1]});
      const hsize_t shape[2] = {dims[0], 2}, max[2] = {H5S_UNLIMITED, 2}, chunk[2] = {512, 2};
      hid_t s2 = H5Screate_simple(2, shape, max);
      hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_chunk(plist, 2, chunk);
      hid_t d2 = H5Dcreate2(f, shear, H5T_NATIVE_DOUBLE, s2, H5P_DEFAULT, plist, H5P_DEFAULT);
      H5Dwrite(d2, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows2.data());
      H5Dclose(d2);
      H5Pclose(plist);
      H5Sclose(s2);
      H5Fclose(f);
    }
    auto set_version = [](const std::string& file, std::int64_t version) {
      hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      const herr_t removed = H5Adelete_by_name(f, "/pillarlab", "format_version", H5P_DEFAULT);
      hid_t space = H5Screate(H5S_SCALAR);
      hid_t a = H5Acreate_by_name(f, "/pillarlab", "format_version", H5T_STD_I64LE, space, H5P_DEFAULT,
                                  H5P_DEFAULT, H5P_DEFAULT);
      const herr_t written = H5Awrite(a, H5T_NATIVE_INT64, &version);
      H5Aclose(a);
      H5Sclose(space);
      H5Fclose(f);
      return f >= 0 && removed >= 0 && a >= 0 && written >= 0;
    };
    auto state_error = [](const std::string& file) -> QString {
      try {
        pillar::TrajectoryReader(file).state(2);
      } catch (const pillar::FileError& e) {
        return QString::fromStdString(e.what());
      }
      return {};
    };

    // Two columns under version 2 are refused; under version 1 they are read.
    const QString two_in_v2 = state_error(v1);
    QVERIFY2(two_in_v2.contains("2 columns, which format version 2 does not allow"), qPrintable(two_in_v2));
    QVERIFY(set_version(v1, 1));
    const pillar::WorldState old = pillar::TrajectoryReader(v1).state(2);
    QCOMPARE(pillar::TrajectoryReader(v1).format_version(), 1L);
    QCOMPARE(old.contacts.size(), written.contacts.size());
    for (size_t k = 0; k < old.contacts.size(); ++k) {
      QCOMPARE(old.contacts[k].ut_x, written.contacts[k].ut_x);
      QCOMPARE(old.contacts[k].ut_y, written.contacts[k].ut_y);
      QVERIFY(std::isnan(old.contacts[k].ut_signed_m));
    }
    // The restart derives each signed length; it matches the stored one to round-off.
    const pillar::WorldState derived = pillar::World(old).state();
    QCOMPARE(derived.contacts.size(), written.contacts.size());
    for (size_t k = 0; k < derived.contacts.size(); ++k) {
      const auto& c = written.contacts[k];
      const double scale = std::hypot(c.ut_x, c.ut_y) + 1e-300;
      QVERIFY2(std::abs(derived.contacts[k].ut_signed_m - c.ut_signed_m) <= 1e-9 * scale,
               qPrintable(QString("contact %1: %2 against %3").arg(k).arg(derived.contacts[k].ut_signed_m).arg(c.ut_signed_m)));
    }
    {  // an append keeps the file's format
      pillar::TrajectoryWriter out = pillar::TrajectoryWriter::append(v1);
      out.write_frame(w);
    }
    QCOMPARE(pillar::TrajectoryReader(v1).format_version(), 1L);
    QCOMPARE(pillar::TrajectoryReader(v1).frame_count(), std::int64_t(4));
    QCOMPARE(pillar::TrajectoryReader(v1).state(3).contacts.size(), w.state().contacts.size());

    QVERIFY(set_version(v2, 3));
    const QString newer = expect_file_error(v2);
    QVERIFY2(newer.contains("format version 3; this PillarLab reads versions 1 to 2"), qPrintable(newer));
  }

  // An interrupted frame (data without its completion marker) is invisible to readers and
  // dropped when a writer appends again.
  void unfinishedFrameIsDropped() {
    const pillar::Params p = scenes::fast_compression(200);
    pillar::World w(p, scenes::pillar_packing(200, 1));
    const std::string file = path("append.h5");
    {
      pillar::TrajectoryWriter out(file, w);
      out.write_frame(w);
      w.advance(500);
      out.write_frame(w);
    }
    {  // simulate a crash between a frame's data and its marker: shrink the marker
      hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      hid_t d = H5Dopen2(f, "/pillarlab/frame_complete", H5P_DEFAULT);
      hsize_t one = 1;
      H5Dset_extent(d, &one);
      H5Dclose(d);
      H5Fclose(f);
    }
    QCOMPARE(pillar::TrajectoryReader(file).frame_count(), std::int64_t(1));
    {
      pillar::TrajectoryWriter out = pillar::TrajectoryWriter::append(file);
      QCOMPARE(out.frame_count(), std::int64_t(1));
      out.write_frame(w);
    }
    pillar::TrajectoryReader in(file);
    QCOMPARE(in.frame_count(), std::int64_t(2));
    QVERIFY(in.state(1).x_m == w.state().x_m);
  }

  void missingFile() {
    const QString msg = expect_file_error(path("nope.h5"));
    QVERIFY2(msg.contains("does not exist"), qPrintable(msg));
  }

  void textFile() {
    std::ofstream(path("text.h5")) << "this is not HDF5\n";
    const QString msg = expect_file_error(path("text.h5"));
    QVERIFY2(msg.contains("not an HDF5 file"), qPrintable(msg));
    std::ofstream(path("empty.h5")).close();
    QVERIFY(expect_file_error(path("empty.h5")).contains("not an HDF5 file"));
  }

  void foreignHdf5() {
    hid_t f = H5Fcreate(path("foreign.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t g = H5Gcreate2(f, "/data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    H5Fclose(f);
    const QString msg = expect_file_error(path("foreign.h5"));
    QVERIFY2(msg.contains("not a PillarLab trajectory"), qPrintable(msg));
    QVERIFY_THROWS_EXCEPTION(pillar::FileError, pillar::read_packing(path("foreign.h5")));
  }

  void truncatedFile() {
    const pillar::Params p = scenes::fast_compression(200);
    pillar::World w(p, scenes::pillar_packing(200, 1));
    const std::string file = path("whole.h5");
    {
      pillar::TrajectoryWriter out(file, w);
      for (int k = 0; k < 3; ++k) {
        out.write_frame(w);
        w.advance(200);
      }
    }
    const auto size = std::filesystem::file_size(file);
    for (double keep : {0.9, 0.5, 0.1, 0.01}) {
      const std::string cut = path("cut.h5");
      std::filesystem::copy_file(file, cut, std::filesystem::copy_options::overwrite_existing);
      std::filesystem::resize_file(cut, std::uintmax_t(size * keep));
      QString msg;
      try {
        pillar::TrajectoryReader r(cut);
        for (std::int64_t k = 0; k < r.frame_count(); ++k) r.state(k);
        QFAIL("a truncated file was read without error");
      } catch (const pillar::FileError& e) {
        msg = e.what();
      }
      QVERIFY2(!msg.isEmpty(), "no message");
    }
  }
};

QTEST_APPLESS_MAIN(TstTrajectory)
#include "tst_trajectory.moc"
