#include "file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include "pillar/errors.h"

namespace pillar {

namespace {

std::string in_use_message(const std::string& path) {
  return "'" + path + "' is open in another program (a pillarlab-cli run or resume writing it, or a program "
         "reading it, such as the app showing it); nothing was changed. Let that run end or stop it (Ctrl-C), "
         "or close the file there, then try again";
}

// Whether the lock (LOCK_EX or LOCK_SH) was taken (true) or is held elsewhere (false); a file
// system without flock counts as taken.
bool try_lock(int fd, int kind) {
  if (flock(fd, kind | LOCK_NB) == 0) return true;
  return errno != EWOULDBLOCK;
}

}  // namespace

WriterLock::WriterLock(const std::string& path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) return;  // nothing to lock (the writer's own open would have failed first)
  // Shared, as HDF5's readers lock (also in single-writer/multiple-reader mode): they still open
  // the growing file, while a new writer's exclusive question is refused. That question holds
  // its lock for microseconds: wait it out.
  for (int attempt = 0; attempt < 200; ++attempt) {
    if (try_lock(fd_, LOCK_SH)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::close(fd_);
  fd_ = -1;
  throw FileError(in_use_message(path));
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

void refuse_if_open_elsewhere(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // missing or unreadable: the open that follows says which
  const bool free = try_lock(fd, LOCK_EX);
  ::close(fd);
  if (!free) throw FileError(in_use_message(path));
}

}  // namespace pillar
