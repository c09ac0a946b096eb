// image_files.h: rendered images as files: PNG (libpng), animated GIF (giflib, in-process) and
// MP4 (through an ffmpeg found on PATH). Every file is written atomically: a failure leaves no
// partial file.
#pragma once

#include <string>
#include <vector>

#include "spheremorph/render/render.h"

namespace spheremorph {

/// The PNG bytes of `image` (8-bit RGB, no interlace).
/// \throw Error(InvalidArgument) for an empty image or pixels of the wrong size.
std::string encode_png(const Image& image);
/// Reads a PNG back as 8-bit RGB (for tests and tools); alpha is dropped, grey is expanded.
/// \throw Error(BadHeader) when `bytes` are not a PNG libpng can read.
Image decode_png(const std::string& bytes);

/// The animated GIF of `frames` (all of one size) at `fps` frames per second, looping forever.
/// One palette of 256 colours for the whole animation (median cut over every frame), so the
/// colours do not flicker from frame to frame.
/// \throw Error(InvalidArgument) for no frames, frames of different sizes, sizes over 65535, or
///        fps outside (0, 100].
std::string encode_gif(const std::vector<Image>& frames, double fps);

/// The first `ffmpeg` on PATH, or "" when there is none.
std::string find_ffmpeg();
/// Writes `frames` as an H.264 MP4 (yuv420p, so every player opens it) at `fps` through
/// `ffmpeg` (find_ffmpeg()), atomically. Odd sizes are padded by one pixel.
/// \throw Error(InvalidArgument) for no frames, frames of different sizes or fps not in (0, 240].
/// \throw Error(Io) when `ffmpeg` is "" (the message says to install it) or it fails (with the
///        end of its messages).
void write_mp4(const std::string& path, const std::vector<Image>& frames, double fps,
               const std::string& ffmpeg);

}  // namespace spheremorph
