#include "spheremorph/core/errors.h"

#include <algorithm>

namespace spheremorph {

const char* error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::Io:
      return "IO";
    case ErrorCode::UnknownFormat:
      return "UNKNOWN_FORMAT";
    case ErrorCode::Empty:
      return "EMPTY";
    case ErrorCode::Truncated:
      return "TRUNCATED";
    case ErrorCode::TooLarge:
      return "TOO_LARGE";
    case ErrorCode::BadNumber:
      return "BAD_NUMBER";
    case ErrorCode::BadHeader:
      return "BAD_HEADER";
    case ErrorCode::NonFinite:
      return "NONFINITE";
    case ErrorCode::BadIndex:
      return "BAD_INDEX";
    case ErrorCode::IndexOverflow:
      return "INDEX_OVERFLOW";
    case ErrorCode::FewIndices:
      return "FEW_INDICES";
    case ErrorCode::BadPolygon:
      return "BAD_POLYGON";
    case ErrorCode::TooFew:
      return "TOO_FEW";
    case ErrorCode::NotClosed:
      return "NOT_CLOSED";
    case ErrorCode::NonManifoldEdge:
      return "NONMANIFOLD_EDGE";
    case ErrorCode::NonManifoldVertex:
      return "NONMANIFOLD_VERTEX";
    case ErrorCode::Components:
      return "COMPONENTS";
    case ErrorCode::Genus:
      return "GENUS";
    case ErrorCode::NonOrientable:
      return "NON_ORIENTABLE";
    case ErrorCode::InconsistentOrientation:
      return "INCONSISTENT_ORIENTATION";
    case ErrorCode::DuplicateFace:
      return "DUPLICATE_FACE";
    case ErrorCode::ZeroArea:
      return "ZERO_AREA";
    case ErrorCode::ZeroVolume:
      return "ZERO_VOLUME";
    case ErrorCode::RepairFailed:
      return "REPAIR_FAILED";
    case ErrorCode::InvalidArgument:
      return "INVALID_ARGUMENT";
    case ErrorCode::Internal:
      return "INTERNAL";
    case ErrorCode::MapFailed:
      return "MAP_FAILED";
    case ErrorCode::NotCertified:
      return "NOT_CERTIFIED";
    case ErrorCode::OverlayFailed:
      return "OVERLAY_FAILED";
  }
  return "UNKNOWN";
}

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
