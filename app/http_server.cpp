// http_server.cpp: listen_local, request_path, content_type and serve_http (http_server.h).
//
// One thread and poll(): a browser opens several connections at once and may keep one open
// without sending anything (a pre-connect), so no connection may block the others while its
// request is still arriving. A response is written in one go (blocking, with a send timeout):
// the files are local and a viewer's few requests come one at a time.
#include "http_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace spheremorph::cli {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxRequestBytes = 16 * 1024;  // a GET needs a few hundred
constexpr auto kIdleLimit = std::chrono::seconds(10);

struct Client {
  int fd = -1;
  std::string received;
  Clock::time_point since;
};

/// Sends all of `data` (blocking); false when the peer went away or stalled past the timeout.
bool send_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

const char* reason(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    default:
      return "Request Header Fields Too Large";
  }
}

/// Writes one response. The body is left out for HEAD; Content-Length stays that of GET.
void respond(int fd, int status, const char* type, const std::string& body, bool head) {
  std::string header = "HTTP/1.1 " + std::to_string(status) + " " + reason(status) +
                       "\r\nContent-Type: " + type +
                       "\r\nContent-Length: " + std::to_string(body.size()) +
                       // A re-made morph at the same URL must show at once.
                       "\r\nCache-Control: no-store\r\nConnection: close\r\n";
  if (status == 405) header += "Allow: GET, HEAD\r\n";
  header += "\r\n";
  if (send_all(fd, header.data(), header.size()) && !head) send_all(fd, body.data(), body.size());
}

/// The whole of a regular file; false when it is not one or cannot be read.
bool read_regular_file(const std::string& path, std::string& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

/// Answers the complete request head in `request` on `fd`.
void answer(int fd, const std::string& request, const HttpResolver& resolve, const Log& log) {
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target, version;
  line >> method >> target >> version;
  int status = 200;
  std::string body, type = "text/plain; charset=utf-8";
  const bool head = method == "HEAD";
  if (version.rfind("HTTP/1.", 0) != 0 || target.empty()) {
    status = 400;
    body = "bad request\n";
  } else if (method != "GET" && !head) {
    status = 405;
    body = "only GET and HEAD\n";
  } else if (const std::string path = request_path(target); path.empty()) {
    status = 403;
    body = "refused: the path is malformed or has a '..' segment\n";
  } else if (const std::string file = resolve(path);
             file.empty() || !read_regular_file(file, body)) {
    status = 404;
    body = "not found: " + path + "\n";
  } else {
    type = content_type(file);
  }
  log.detail("view: " + method + " " + target + " " + std::to_string(status));
  respond(fd, status, type.c_str(), body, head);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

HttpListener listen_local(int port) {
  HttpListener l;
  const auto fail = [&l](const std::string& what) {
    l.error = errno;
    l.message = what + ": " + std::strerror(l.error);
    if (l.fd >= 0) ::close(l.fd);
    l.fd = -1;
    return l;
  };
  l.fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (l.fd < 0) return fail("socket");
  // SO_REUSEADDR lets a restarted viewer take the port its predecessor's closed connections
  // still hold in TIME_WAIT; Linux still refuses a port that another socket listens on.
  const int on = 1;
  ::setsockopt(l.fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // never reachable from another machine
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::bind(l.fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    return fail("cannot bind 127.0.0.1:" + std::to_string(port));
  if (::listen(l.fd, 16) != 0) return fail("cannot listen on 127.0.0.1:" + std::to_string(port));
  socklen_t len = sizeof addr;
  if (::getsockname(l.fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
    return fail("getsockname");
  l.port = ntohs(addr.sin_port);
  return l;
}

const char* content_type(const std::string& file) {
  if (ends_with(file, ".html")) return "text/html; charset=utf-8";
  // Browsers load ES modules only with a JavaScript MIME type.
  if (ends_with(file, ".js") || ends_with(file, ".mjs")) return "text/javascript; charset=utf-8";
  if (ends_with(file, ".glb")) return "model/gltf-binary";
  if (ends_with(file, ".css")) return "text/css; charset=utf-8";
  if (ends_with(file, ".json")) return "application/json";
  if (ends_with(file, ".png")) return "image/png";
  return "application/octet-stream";
}

std::string request_path(const std::string& target) {
  const std::string raw = target.substr(0, target.find_first_of("?#"));
  if (raw.empty() || raw[0] != '/') return "";
  std::string path;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '%') {
      path += raw[i];
      continue;
    }
    const int hi = i + 2 < raw.size() ? hex_digit(raw[i + 1]) : -1;
    const int lo = hi >= 0 ? hex_digit(raw[i + 2]) : -1;
    if (lo < 0) return "";
    path += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  // Checked after decoding, so that %2e%2e is refused like "..". A NUL or a backslash has no
  // business in a file name of the viewer either.
  if (path.find('\0') != std::string::npos || path.find('\\') != std::string::npos) return "";
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    if (path.compare(start, end - start, "..") == 0) return "";
    start = end + 1;
  }
  return path;
}

void serve_http(HttpListener& listener, const HttpResolver& resolve,
                const volatile std::sig_atomic_t& stop, const Log& log) {
  std::vector<Client> clients;
  const auto drop = [&clients](std::size_t i) {
    ::close(clients[i].fd);
    clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(i));
  };
  while (!stop) {
    std::vector<pollfd> fds{{listener.fd, POLLIN, 0}};
    for (const Client& c : clients) fds.push_back({c.fd, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), 200);
    if (ready < 0 && errno != EINTR) break;
    // Back to front, so that dropping a client leaves the indices still to visit in place.
    for (std::size_t i = clients.size(); i-- > 0;) {
      const short events = fds[i + 1].revents;
      if (events == 0) {
        if (Clock::now() - clients[i].since > kIdleLimit) drop(i);
        continue;
      }
      char buf[4096];
      const ssize_t n = ::recv(clients[i].fd, buf, sizeof buf, 0);
      if (n <= 0) {
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        drop(i);
        continue;
      }
      std::string& got = clients[i].received;
      got.append(buf, static_cast<std::size_t>(n));
      if (got.find("\r\n\r\n") != std::string::npos) {
        // The response goes out blocking, bounded by a send timeout.
        const int fd = clients[i].fd;
        ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
        const timeval timeout{10, 0};
        ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
        answer(fd, got, resolve, log);
        drop(i);
      } else if (got.size() > kMaxRequestBytes) {
        respond(clients[i].fd, 431, "text/plain; charset=utf-8", "request too large\n", false);
        drop(i);
      }
    }
    if (fds[0].revents & POLLIN) {
      const int fd = ::accept4(listener.fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd >= 0) clients.push_back({fd, {}, Clock::now()});
    }
  }
  for (const Client& c : clients) ::close(c.fd);
  ::close(listener.fd);
  listener.fd = -1;
}

}  // namespace spheremorph::cli
