#include "spheremorph/core/errors.h"

#include <algorithm>

namespace spheremorph {

std::string format_location(const Location& where) {
  std::string s = where.file;
  if (where.line >= 0) {
    s += (s.empty() ? "line " : ":") + std::to_string(where.line);
  } else if (where.byte >= 0) {
    s += (s.empty() ? "byte " : " (byte ") + std::to_string(where.byte) +
         (where.file.empty() ? "" : ")");
  }
  return s;
}

namespace {
std::string full_message(ErrorCode code, const std::string& message, const Location& where) {
  std::string loc = format_location(where);
  std::string s = loc.empty() ? std::string() : loc + ": ";
  s += error_code_name(code);
  s += ": ";
  s += message;
  return s;
}
}  // namespace

Error::Error(ErrorCode code, const std::string& message, Location where)
    : std::runtime_error(full_message(code, message, where)),
      code_(code),
      where_(std::move(where)),
      message_(message) {}

std::string format_ids(const std::vector<std::int64_t>& ids, std::int64_t total,
                       std::size_t limit) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < limit; ++i) {
    if (i) s += ", ";
    s += std::to_string(ids[i]);
  }
  if (total > static_cast<std::int64_t>(std::min(ids.size(), limit))) {
    s += ", ... (" + std::to_string(total) + " in all)";
  }
  return s;
}

}  // namespace spheremorph
