// One writer per trajectory, also across processes. HDF5 locks a file (flock) while a program
// has it open, but lets go of that lock when its writer enters single-writer mode (so that
// readers can open the file as it grows), and reopening for an append clears the marks a killed
// writer left, which would otherwise refuse the file. So a second `resume` (or a `run
// --overwrite`, or the app saving there) could open a trajectory beside its live writer and
// damage it. The writer holds this lock instead; a new writer asks first.
#pragma once
#include <string>

namespace pillar {

class WriterLock {
 public:
  // Takes a shared advisory lock (flock) on `path`, which readers share and a new writer's
  // exclusive question (refuse_if_open_elsewhere) does not get; throws FileError if another
  // program keeps the file locked exclusively. Where the file system has no flock, nothing is locked.
  explicit WriterLock(const std::string& path);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

// Throws FileError, and changes nothing, when `path` exists and another program has it open
// through HDF5 or holds a WriterLock on it: a live run writing it, or a program reading it.
void refuse_if_open_elsewhere(const std::string& path);

}  // namespace pillar
