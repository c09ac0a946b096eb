// A small HTTP/1.1 server for local files, enough for a browser to load the viewer page, its
// modules and a morph: GET and HEAD, one response per connection (Connection: close), on
// 127.0.0.1 only. Our own code over POSIX sockets; no third-party server.
#pragma once

#include <csignal>
#include <functional>
#include <string>

#include "log.h"

namespace spheremorph::cli {

/// A listening socket on 127.0.0.1.
struct HttpListener {
  int fd = -1;          ///< -1 when listen_local failed
  int port = 0;         ///< the port bound (the one the system chose for port 0)
  int error = 0;        ///< errno of the failure (EADDRINUSE: the port is taken)
  std::string message;  ///< what failed, for people
};

/// Binds and listens on 127.0.0.1:`port` (0: any free port). Never throws.
HttpListener listen_local(int port);

/// The file that serves a decoded URL path (no query, starts with '/', no ".." segment), or ""
/// for 404.
using HttpResolver = std::function<std::string(const std::string& path)>;

/// The Content-Type for a file name: html, js/mjs, glb, css, json, png; else octet-stream.
const char* content_type(const std::string& file);

/// The decoded path of a request target ("/a%20b?x=1" -> "/a b"), or "" when it is malformed or
/// has a ".." segment (the server answers 403 then, never touching the disk).
std::string request_path(const std::string& target);

/// Answers requests on `listener` until `stop` is non-zero (checked at least every 200 ms; a
/// signal handler sets it), then closes it. Connections are served one request each, many at a
/// time (a browser opens several and may leave one idle). With --verbose, one line per request.
void serve_http(HttpListener& listener, const HttpResolver& resolve,
                const volatile std::sig_atomic_t& stop, const Log& log);

}  // namespace spheremorph::cli
