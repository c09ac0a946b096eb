// The documented exit codes of the spheremorph command (README "Exit codes").
#pragma once

#include "spheremorph/core/errors.h"

namespace spheremorph::cli {

enum Exit : int {
  kOk = 0,           ///< success: every input usable, output written
  kNotUsable = 1,    ///< an input was read but is not usable (or a repair could not make it so)
  kUnreadable = 2,   ///< an input could not be read: missing file, unknown format, parse error
  kWriteFailed = 3,  ///< an output could not be written
  kUsage = 4,        ///< bad command line
  kInternal = 5,     ///< internal error or out of memory (a bug: please report it)
  kMapFailed =
      6,  ///< a usable mesh could not be mapped onto the sphere (MAP_FAILED, NOT_CERTIFIED)
  kOverlayFailed = 7,  ///< the maps could not be merged (OVERLAY_FAILED) or over --max-faces
  kServeFailed = 8,    ///< view: the port is taken (or not allowed), or the viewer is not installed
  kRenderFailed = 9,   ///< no off-screen OpenGL ES 3 context could be made (RENDER_FAILED)
  kTimeout = 10,       ///< the run took longer than --timeout (TIMEOUT); nothing was written
};

/// The exit code for an error thrown after the input was read (preparing or writing): anything
/// thrown while reading is kUnreadable, whatever its code.
inline int exit_code_for(ErrorCode code) {
  switch (code) {
    case ErrorCode::Io:
    case ErrorCode::OutOfRange:
      return kWriteFailed;
    case ErrorCode::InvalidArgument:
      return kUsage;
    case ErrorCode::Internal:
      return kInternal;
    case ErrorCode::MapFailed:
    case ErrorCode::NotCertified:
      return kMapFailed;
    case ErrorCode::OverlayFailed:
      return kOverlayFailed;
    case ErrorCode::RenderFailed:
      return kRenderFailed;
    case ErrorCode::Timeout:
      return kTimeout;
    default:
      return kNotUsable;
  }
}

}  // namespace spheremorph::cli
