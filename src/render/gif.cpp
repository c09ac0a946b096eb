// gif.cpp: encode_gif of image_files.h, through giflib in memory.
//
// A GIF frame holds at most 256 colours. One palette serves every frame (so that a colour does
// not flicker from frame to frame): a median cut of the colours of all frames, counted on a grid
// of 32 levels per channel, each box's colour the mean of the pixels in it. Each grid cell then
// maps to its nearest palette colour.
#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/render/image_files.h"

namespace spheremorph {
namespace {

constexpr int kLevels = 32;  // per channel: 5 bits
constexpr int kCells = kLevels * kLevels * kLevels;

int cell_of(const std::uint8_t* p) { return (p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3); }
int channel(int cell, int c) { return (cell >> (10 - 5 * c)) & 31; }

struct Histogram {
  std::vector<std::int64_t> count = std::vector<std::int64_t>(kCells, 0);
  std::vector<std::array<double, 3>> sum = std::vector<std::array<double, 3>>(kCells, {0, 0, 0});
};

struct Box {
  std::vector<int> cells;  // the non-empty cells in the box
  std::int64_t pixels = 0;
  int widest = 0, range = 0;  // the channel with the largest spread, and that spread
};

Box make_box(std::vector<int> cells, const Histogram& h) {
  Box b;
  b.cells = std::move(cells);
  int lo[3] = {31, 31, 31}, hi[3] = {0, 0, 0};
  for (const int cell : b.cells) {
    b.pixels += h.count[static_cast<std::size_t>(cell)];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], channel(cell, c));
      hi[c] = std::max(hi[c], channel(cell, c));
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (hi[c] - lo[c] > b.range) b.range = hi[c] - lo[c], b.widest = c;
  }
  return b;
}

/// Up to 256 colours for the histogram, by median cut.
std::vector<std::array<std::uint8_t, 3>> median_cut(const Histogram& h) {
  std::vector<int> all;
  for (int cell = 0; cell < kCells; ++cell)
    if (h.count[static_cast<std::size_t>(cell)] > 0) all.push_back(cell);
  std::vector<Box> boxes{make_box(std::move(all), h)};
  while (boxes.size() < 256) {
    // Split the box with the most pixels among those that can be split (ties: the first).
    std::size_t pick = boxes.size();
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      if (boxes[i].range == 0) continue;
      if (pick == boxes.size() || boxes[i].pixels > boxes[pick].pixels) pick = i;
    }
    if (pick == boxes.size()) break;
    Box box = std::move(boxes[pick]);
    const int c = box.widest;
    std::sort(box.cells.begin(), box.cells.end(), [&](int a, int b) {
      return channel(a, c) != channel(b, c) ? channel(a, c) < channel(b, c) : a < b;
    });
    // Cut where half the pixels lie below, keeping both sides non-empty.
    std::int64_t below = 0;
    std::size_t cut = 1;
    for (; cut < box.cells.size(); ++cut) {
      below += h.count[static_cast<std::size_t>(box.cells[cut - 1])];
      if (2 * below >= box.pixels) break;
    }
    cut = std::min(cut, box.cells.size() - 1);
    std::vector<int> left(box.cells.begin(), box.cells.begin() + static_cast<std::ptrdiff_t>(cut));
    std::vector<int> right(box.cells.begin() + static_cast<std::ptrdiff_t>(cut), box.cells.end());
    boxes[pick] = make_box(std::move(left), h);
    boxes.push_back(make_box(std::move(right), h));
  }
  std::vector<std::array<std::uint8_t, 3>> palette;
  for (const Box& b : boxes) {
    std::array<double, 3> s{0, 0, 0};
    for (const int cell : b.cells)
      for (int c = 0; c < 3; ++c)
        s[static_cast<std::size_t>(c)] +=
            h.sum[static_cast<std::size_t>(cell)][static_cast<std::size_t>(c)];
    std::array<std::uint8_t, 3> colour{};
    for (int c = 0; c < 3; ++c)
      colour[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::clamp(
          std::lround(s[static_cast<std::size_t>(c)] / static_cast<double>(b.pixels)), 0L, 255L));
    palette.push_back(colour);
  }
  return palette;
}

int write_bytes(GifFileType* gif, const GifByteType* data, int size) {
  static_cast<std::string*>(gif->UserData)
      ->append(reinterpret_cast<const char*>(data), static_cast<std::size_t>(size));
  return size;
}

[[noreturn]] void gif_failed(const char* what, int error) {
  const char* text = GifErrorString(error);
  throw Error(ErrorCode::Internal,
              std::string("encode_gif: giflib: ") + what + ": " + (text != nullptr ? text : "?"));
}

}  // namespace

std::string encode_gif(const std::vector<Image>& frames, double fps) {
  if (frames.empty()) throw Error(ErrorCode::InvalidArgument, "encode_gif: no frames");
  if (!(fps > 0 && fps <= 100))
    throw Error(ErrorCode::InvalidArgument,
                "encode_gif: fps " + std::to_string(fps) +
                    " is not in (0, 100] (GIF delays are centiseconds)");
  const int w = frames.front().width, h = frames.front().height;
  if (w < 1 || h < 1 || w > 65535 || h > 65535)
    throw Error(ErrorCode::InvalidArgument, "encode_gif: size " + std::to_string(w) + "x" +
                                                std::to_string(h) + " is not within 1 to 65535");
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  Histogram hist;
  for (const Image& f : frames) {
    if (f.width != w || f.height != h || f.rgb.size() != pixels * 3)
      throw Error(ErrorCode::InvalidArgument, "encode_gif: frames of different sizes");
    for (std::size_t i = 0; i < pixels; ++i) {
      const std::uint8_t* p = f.rgb.data() + i * 3;
      const auto cell = static_cast<std::size_t>(cell_of(p));
      ++hist.count[cell];
      for (int c = 0; c < 3; ++c) hist.sum[cell][static_cast<std::size_t>(c)] += p[c];
    }
  }
  const std::vector<std::array<std::uint8_t, 3>> palette = median_cut(hist);
  std::vector<std::uint8_t> nearest(kCells, 0);
  for (int cell = 0; cell < kCells; ++cell) {
    if (hist.count[static_cast<std::size_t>(cell)] == 0) continue;
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < palette.size(); ++k) {
      double d = 0;
      for (int c = 0; c < 3; ++c) {
        const double x = (channel(cell, c) * 8 + 4) - palette[k][static_cast<std::size_t>(c)];
        d += x * x;
      }
      if (d < best_d) best_d = d, best = static_cast<int>(k);
    }
    nearest[static_cast<std::size_t>(cell)] = static_cast<std::uint8_t>(best);
  }

  std::vector<GifColorType> colours(256, GifColorType{0, 0, 0});
  for (std::size_t k = 0; k < palette.size(); ++k)
    colours[k] = GifColorType{palette[k][0], palette[k][1], palette[k][2]};

  std::string out;
  int error = 0;
  GifFileType* gif = EGifOpen(&out, write_bytes, &error);
  if (gif == nullptr) gif_failed("EGifOpen", error);
  ColorMapObject* map = GifMakeMapObject(256, colours.data());
  auto fail = [&](const char* what) {
    const int e = gif->Error;
    GifFreeMapObject(map);
    EGifCloseFile(gif, nullptr);
    gif_failed(what, e);
  };
  EGifSetGifVersion(gif, true);
  if (map == nullptr || EGifPutScreenDesc(gif, w, h, 8, 0, map) == GIF_ERROR) fail("screen");
  // Loop forever (the Netscape application extension).
  const unsigned char loop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") == GIF_ERROR ||
      EGifPutExtensionBlock(gif, 3, loop) == GIF_ERROR || EGifPutExtensionTrailer(gif) == GIF_ERROR)
    fail("loop extension");
  std::vector<GifPixelType> line(static_cast<std::size_t>(w));
  for (std::size_t k = 0; k < frames.size(); ++k) {
    // Delays in centiseconds, rounded so that they add up to the exact length.
    const auto at = [&](std::size_t i) {
      return std::lround(100.0 * static_cast<double>(i) / fps);
    };
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = static_cast<int>(at(k + 1) - at(k));
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType extension[4];
    EGifGCBToExtension(&gcb, extension);
    if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, extension) == GIF_ERROR) fail("delay");
    if (EGifPutImageDesc(gif, 0, 0, w, h, false, nullptr) == GIF_ERROR) fail("frame");
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* row = frames[k].rgb.data() + static_cast<std::size_t>(y) * w * 3;
      for (int x = 0; x < w; ++x)
        line[static_cast<std::size_t>(x)] = nearest[static_cast<std::size_t>(cell_of(row + x * 3))];
      if (EGifPutLine(gif, line.data(), w) == GIF_ERROR) fail("pixels");
    }
  }
  GifFreeMapObject(map);
  if (EGifCloseFile(gif, &error) == GIF_ERROR) gif_failed("EGifCloseFile", error);
  return out;
}

}  // namespace spheremorph
