#include "x_display_probe.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

namespace ui {

namespace {

bool unix_socket_answers(const std::string& path, bool abstract) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() + 1 >= sizeof addr.sun_path) return false;
  // An abstract name starts with a zero byte; the X server listens on both kinds on Linux.
  std::memcpy(addr.sun_path + (abstract ? 1 : 0), path.data(), path.size());
  const socklen_t len = socklen_t(offsetof(sockaddr_un, sun_path) + path.size() + (abstract ? 1 : 0));
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  const bool ok = connect(fd, reinterpret_cast<const sockaddr*>(&addr), len) == 0;
  close(fd);
  return ok;
}

bool tcp_answers(const std::string& host, int port, int timeout_ms) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0) return false;
  bool ok = false;
  for (addrinfo* a = found; a && !ok; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      ok = true;
    } else if (errno == EINPROGRESS) {  // wait a bounded time: an unreachable host must not hang the start
      pollfd p{fd, POLLOUT, 0};
      int err = 0;
      socklen_t n = sizeof err;
      ok = poll(&p, 1, timeout_ms) == 1 && getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &n) == 0 && err == 0;
    }
    close(fd);
  }
  freeaddrinfo(found);
  return ok;
}

}  // namespace

XAnswer probe_x_display(const std::string& display, int timeout_ms) {
  const auto colon = display.rfind(':');
  if (display.empty() || display[0] == '/' || colon == std::string::npos) return XAnswer::Unknown;
  const std::string host = display.substr(0, colon);
  std::string number = display.substr(colon + 1);
  number = number.substr(0, number.find('.'));  // the screen does not matter here
  if (number.empty() || number.size() > 4 || number.find_first_not_of("0123456789") != std::string::npos)
    return XAnswer::Unknown;
  if (host.empty() || host == "unix") {
    const std::string path = "/tmp/.X11-unix/X" + number;
    return unix_socket_answers(path, true) || unix_socket_answers(path, false) ? XAnswer::Answers : XAnswer::Silent;
  }
  if (host.find('/') != std::string::npos) return XAnswer::Unknown;  // a protocol/host form
  return tcp_answers(host, 6000 + std::stoi(number), timeout_ms) ? XAnswer::Answers : XAnswer::Silent;
}

}  // namespace ui
