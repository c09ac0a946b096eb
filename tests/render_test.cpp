// The renderer (render/): pixels of known scenes, not golden images. A sphere covers the middle of
// the picture and not its corners; the silhouette follows t; views, wireframe and sheets do what
// they say; PNG and GIF files read back; bad arguments are refused.
#include "spheremorph/render/render.h"

#include <gif_lib.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "helpers.h"
#include "spheremorph/render/image_files.h"
#include "spheremorph/render/render_input.h"

namespace spheremorph {
namespace {

const Eigen::Vector3f kWhite(1, 1, 1);

RenderScene still(const Mesh& m) { return RenderScene{m.F, {m.V}, {}}; }

/// A sphere of radius 1 at the origin turning into a box 3 × 1 × 1 (same vertices, stretched in x).
RenderScene sphere_to_bar() {
  const Mesh s = test::icosphere(3);
  Eigen::MatrixX3d bar = s.V;
  bar.col(0) *= 3.0;
  return RenderScene{s.F, {s.V, bar}, {}};
}

RenderOptions small(int w = 128, int h = 128) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  return o;
}

std::array<int, 3> pixel(const Image& im, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * im.width + x) * 3;
  return {im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
}

/// The width in pixels of the foreground on row y.
int row_extent(const Image& im, int y) {
  int lo = im.width, hi = -1;
  for (int x = 0; x < im.width; ++x) {
    const auto p = pixel(im, x, y);
    if (p[0] < 240 || p[1] < 240 || p[2] < 240) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  return hi < lo ? 0 : hi - lo + 1;
}

TEST(Render, SphereFillsTheMiddleAndNotTheCorners) {
  Renderer r(still(test::icosphere(3)), small());
  const Image im = r.render(0);
  ASSERT_EQ(im.width, 128);
  ASSERT_EQ(im.height, 128);
  ASSERT_EQ(im.rgb.size(), 128u * 128 * 3);
  EXPECT_EQ(pixel(im, 0, 0), (std::array<int, 3>{255, 255, 255}));
  EXPECT_EQ(pixel(im, 127, 127), (std::array<int, 3>{255, 255, 255}));
  const auto centre = pixel(im, 64, 64);
  EXPECT_LT(centre[0] + centre[1] + centre[2], 3 * 250);
  // Framed with a 4% margin at 30°: the disc's area is about π (0.96 / 2)² of the picture.
  const double share = static_cast<double>(count_foreground(im, kWhite)) / (128.0 * 128.0);
  EXPECT_GT(share, 0.55);
  EXPECT_LT(share, 0.85);
  EXPECT_FALSE(r.device().empty());
}

TEST(Render, VertexColoursShowOnTheSurface) {
  const Mesh s = test::icosphere(3);
  RenderScene scene = still(s);
  scene.colours = Eigen::MatrixX3f::Zero(s.V.rows(), 3);
  scene.colours.col(0).setOnes();  // pure red
  RenderOptions o = small();
  o.view = View::Front;
  const Image im = Renderer(scene, o).render(0);
  const auto c = pixel(im, 64, 64);
  EXPECT_GT(c[0], 100);
  EXPECT_LT(c[1], 60);
  EXPECT_LT(c[2], 60);
}

TEST(Render, TheSilhouetteFollowsT) {
  RenderOptions o = small(192, 96);
  o.view = View::Front;
  Renderer r(sphere_to_bar(), o);
  const Image a = r.render(0), m = r.render(0.5), b = r.render(1);
  const int wa = row_extent(a, 48), wm = row_extent(m, 48), wb = row_extent(b, 48);
  EXPECT_LT(wa, wm);
  EXPECT_LT(wm, wb);
  // The bar is three times as wide as the sphere, in one camera.
  EXPECT_NEAR(static_cast<double>(wb) / wa, 3.0, 0.25);
  // A's colour at t = 0, B's at t = 1: orange is redder than blue.
  EXPECT_GT(pixel(a, 96, 48)[0], pixel(a, 96, 48)[2]);
  EXPECT_LT(pixel(b, 96, 48)[0], pixel(b, 96, 48)[2]);
}

TEST(Render, SegmentsOfSeveralKeyShapesPlayInOrder) {
  // Three shapes: sphere, bar, sphere: t = 0.5 is the bar, t = 0 and t = 1 the sphere.
  RenderScene scene = sphere_to_bar();
  scene.shapes.push_back(scene.shapes.front());
  RenderOptions o = small(192, 96);
  o.view = View::Front;
  Renderer r(scene, o);
  const int w0 = row_extent(r.render(0), 48), w1 = row_extent(r.render(1), 48);
  const int wq = row_extent(r.render(0.25), 48), wh = row_extent(r.render(0.5), 48);
  EXPECT_EQ(w0, w1);
  EXPECT_LT(w0, wq);
  EXPECT_LT(wq, wh);
}

TEST(Render, ShapesUploadedTwoAtATimeGiveTheSamePictures) {
  // Four shapes; with no room for them all on the GPU, each frame uploads the two it blends.
  // In any order of t the pictures are those of the renderer that keeps them all (the two
  // renderers take turns in one thread: each draws in its own context).
  RenderScene scene = sphere_to_bar();
  scene.shapes.push_back(scene.shapes.front());
  scene.shapes.push_back(scene.shapes[1] * 0.5);
  const RenderOptions all = small(96, 96);
  RenderOptions two = all;
  two.resident_shape_bytes = 0;
  Renderer r_all(scene, all), r_two(scene, two);
  for (const double t : {1.0, 0.0, 0.5, 0.2, 0.9, 0.5, 0.4, 0.0}) {
    const Image a = r_all.render(t), b = r_two.render(t);
    EXPECT_EQ(a.rgb, b.rgb) << "t = " << t;
    EXPECT_GT(count_foreground(b, kWhite), 100) << "t = " << t;
  }
  EXPECT_EQ(r_all.uploads(), 4u);  // each shape once
  // Two at a time: t = 1 (shapes 2, 3), 0 (0, 1), 0.5 (2 beside 1), 0.2 (0 beside 1), 0.9 (2, 3),
  // 0.5 (1 beside 2), 0.4 (1, 2: both there), 0 (0 beside 1).
  EXPECT_EQ(r_two.uploads(), 10u);
  // A still scene (one shape) draws with one buffer either way.
  Renderer still_two(still(test::icosphere(2)), two);
  EXPECT_GT(count_foreground(still_two.render(0.5), kWhite), 100);
}

TEST(Render, ViewsLookFromWhereTheySay) {
  // The bar is long in x: wide from the front and the top, round from the side.
  RenderScene scene = sphere_to_bar();
  scene.shapes.erase(scene.shapes.begin());
  RenderOptions o = small();
  o.view = View::Front;
  const int front = row_extent(Renderer(scene, o).render(0), 64);
  o.view = View::Side;
  const int side = row_extent(Renderer(scene, o).render(0), 64);
  o.view = View::Top;
  const int top = row_extent(Renderer(scene, o).render(0), 64);
  EXPECT_GT(front, 2 * side);
  EXPECT_GT(top, 2 * side);
}

TEST(Render, WireframeDarkensTheEdges) {
  const RenderScene scene = still(test::icosphere(2));
  RenderOptions o = small();
  const Image plain = Renderer(scene, o).render(0);
  o.wire = true;
  const Image wire = Renderer(scene, o).render(0);
  o.wire = false;
  o.outline_pixels = 0;
  const auto dark = [](const Image& im) {
    std::int64_t n = 0;
    for (std::size_t i = 0; i < im.rgb.size(); i += 3)
      n += im.rgb[i] + im.rgb[i + 1] + im.rgb[i + 2] < 150;
    return n;
  };
  EXPECT_GT(dark(wire), dark(plain) + 500);
  // Without the outline the silhouette's ring of dark pixels is gone.
  EXPECT_LT(dark(Renderer(scene, o).render(0)), dark(plain));
}

TEST(Render, FlatShadingShowsFacets) {
  // On a coarse sphere, flat shading has more distinct colours along a row than smooth shading
  // has changes of direction: count the steps between neighbouring pixels.
  const RenderScene scene = still(test::icosphere(1));
  RenderOptions o = small();
  o.outline_pixels = 0;
  const auto jumps = [](const Image& im) {
    int n = 0;
    for (int x = 20; x + 1 < 108; ++x) {
      const auto a = pixel(im, x, 64), b = pixel(im, x + 1, 64);
      n += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 12;
    }
    return n;
  };
  const int smooth = jumps(Renderer(scene, o).render(0));
  o.flat = true;
  const int flat = jumps(Renderer(scene, o).render(0));
  EXPECT_GT(flat, smooth);
  EXPECT_GE(flat, 2);
}

TEST(Render, SideBySideMakesOnePanelPerFrame) {
  const std::vector<Image> frames =
      render_frames(sphere_to_bar(), small(64, 48), {0.0, 0.25, 0.5, 0.75, 1.0});
  ASSERT_EQ(frames.size(), 5u);
  const Image sheet = side_by_side(frames);
  EXPECT_EQ(sheet.width, 5 * 64);
  EXPECT_EQ(sheet.height, 48);
  for (int k = 0; k < 5; ++k) {
    std::int64_t n = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = k * 64; x < (k + 1) * 64; ++x) {
        const auto p = pixel(sheet, x, y);
        n += p[0] < 240 || p[1] < 240 || p[2] < 240;
      }
    EXPECT_GT(n, 100) << "panel " << k;
    EXPECT_EQ(pixel(sheet, k * 64, 0), (std::array<int, 3>{255, 255, 255})) << "panel " << k;
  }
  EXPECT_THROW(side_by_side({frames[0], Image{10, 10, std::vector<std::uint8_t>(300)}}), Error);
}

TEST(Render, RefusesBadScenesAndArguments) {
  const Mesh s = test::icosphere(1);
  const auto code = [](const std::function<void()>& f) { return test::thrown_error(f).code(); };
  EXPECT_EQ(code([&] { Renderer(RenderScene{s.F, {}, {}}, small()); }), ErrorCode::InvalidArgument);
  EXPECT_EQ(code([&] {
              Renderer(RenderScene{s.F, {s.V, s.V.topRows(5)}, {}}, small());
            }),
            ErrorCode::InvalidArgument);
  Mesh bad = s;
  bad.F(0, 0) = static_cast<int>(s.V.rows());
  EXPECT_EQ(code([&] { Renderer(still(bad), small()); }), ErrorCode::InvalidArgument);
  Mesh nan = s;
  nan.V(3, 1) = std::nan("");
  EXPECT_EQ(code([&] { Renderer(still(nan), small()); }), ErrorCode::InvalidArgument);
  RenderScene coloured = still(s);
  coloured.colours = Eigen::MatrixX3f::Zero(3, 3);
  EXPECT_EQ(code([&] { Renderer(coloured, small()); }), ErrorCode::InvalidArgument);
  EXPECT_EQ(code([&] { Renderer(still(s), small(0, 10)); }), ErrorCode::InvalidArgument);
  EXPECT_EQ(code([&] { Renderer(still(s), small(10, 9000)); }), ErrorCode::InvalidArgument);
  Renderer r(still(s), small(16, 16));
  EXPECT_EQ(code([&] { r.render(1.5); }), ErrorCode::InvalidArgument);
  EXPECT_EQ(code([&] { r.render(std::nan("")); }), ErrorCode::InvalidArgument);
}

TEST(ImageFiles, PngRoundTrips) {
  const Image im = Renderer(sphere_to_bar(), small(40, 30)).render(0.3);
  const std::string png = encode_png(im);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const Image back = decode_png(png);
  EXPECT_EQ(back.width, 40);
  EXPECT_EQ(back.height, 30);
  EXPECT_EQ(back.rgb, im.rgb);
  EXPECT_EQ(test::thrown_error([] { decode_png("not a png at all"); }).code(),
            ErrorCode::BadHeader);
  EXPECT_EQ(test::thrown_error([] { encode_png(Image{}); }).code(), ErrorCode::InvalidArgument);
}

/// The frames of a GIF as giflib decodes them, as RGB.
std::vector<Image> decode_gif(const std::string& path, int& delay_sum, bool& loops) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  if (gif == nullptr || DGifSlurp(gif) != GIF_OK) {
    ADD_FAILURE() << "giflib cannot read " << path;
    return {};
  }
  std::vector<Image> frames;
  delay_sum = 0;
  loops = false;
  for (int k = 0; k < gif->ImageCount; ++k) {
    const SavedImage& s = gif->SavedImages[k];
    const ColorMapObject* map = s.ImageDesc.ColorMap ? s.ImageDesc.ColorMap : gif->SColorMap;
    Image im{gif->SWidth, gif->SHeight, {}};
    for (int i = 0; i < im.width * im.height; ++i) {
      const GifColorType c = map->Colors[s.RasterBits[i]];
      im.rgb.insert(im.rgb.end(), {c.Red, c.Green, c.Blue});
    }
    GraphicsControlBlock gcb;
    if (DGifSavedExtensionToGCB(gif, k, &gcb) == GIF_OK) delay_sum += gcb.DelayTime;
    for (int e = 0; e < s.ExtensionBlockCount; ++e) {
      const ExtensionBlock& b = s.ExtensionBlocks[e];
      if (b.Function == APPLICATION_EXT_FUNC_CODE && b.ByteCount == 11 &&
          std::string(reinterpret_cast<const char*>(b.Bytes), 11) == "NETSCAPE2.0")
        loops = true;
    }
    frames.push_back(std::move(im));
  }
  DGifCloseFile(gif, &error);
  return frames;
}

TEST(ImageFiles, GifHoldsEveryFrameWithOnePaletteAndLoops) {
  const std::vector<double> times = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  const std::vector<Image> frames = render_frames(sphere_to_bar(), small(80, 60), times);
  const std::string bytes = encode_gif(frames, 24);
  EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
  const std::string path = test::write_temp("anim.gif", bytes);
  int delay = 0;
  bool loops = false;
  const std::vector<Image> back = decode_gif(path, delay, loops);
  ASSERT_EQ(back.size(), frames.size());
  EXPECT_TRUE(loops);
  EXPECT_EQ(delay, 25);  // 6 frames at 24 fps: 0.25 s in centiseconds
  // 256 colours from the whole animation: every pixel within a few levels of its colour.
  for (std::size_t k = 0; k < frames.size(); ++k) {
    double err = 0;
    for (std::size_t i = 0; i < frames[k].rgb.size(); ++i)
      err += std::abs(static_cast<int>(frames[k].rgb[i]) - static_cast<int>(back[k].rgb[i]));
    EXPECT_LT(err / static_cast<double>(frames[k].rgb.size()), 4.0) << "frame " << k;
    EXPECT_EQ(pixel(back[k], 0, 0), (std::array<int, 3>{255, 255, 255})) << "frame " << k;
  }
  EXPECT_EQ(test::thrown_error([] { encode_gif({}, 24); }).code(), ErrorCode::InvalidArgument);
  EXPECT_EQ(test::thrown_error([&] { encode_gif(frames, 0); }).code(), ErrorCode::InvalidArgument);
}

TEST(ImageFiles, Mp4WithoutFfmpegSaysSoAndWritesNothing) {
  const std::vector<Image> frames = render_frames(sphere_to_bar(), small(32, 32), {0.0, 1.0});
  const std::string path = (test::temp_dir() / "none.mp4").string();
  const Error e = test::thrown_error([&] { write_mp4(path, frames, 24, ""); });
  EXPECT_EQ(e.code(), ErrorCode::Io);
  EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ImageFiles, Mp4ThroughFfmpegWhenThereIsOne) {
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) GTEST_SKIP() << "no ffmpeg on PATH";
  // An odd size: padded to even for yuv420p.
  const std::vector<Image> frames =
      render_frames(sphere_to_bar(), small(81, 61), {0.0, 0.25, 0.5, 0.75, 1.0});
  const std::string path = (test::temp_dir() / "anim.mp4").string();
  write_mp4(path, frames, 10, ffmpeg);
  const std::string bytes = read_file(path);
  ASSERT_GT(bytes.size(), 100u);
  EXPECT_EQ(bytes.substr(4, 4), "ftyp");
}

TEST(RenderInput, ReadsAMeshColouredByPositionOrByAnotherMesh) {
  const std::string spot = test::shared_mesh("spot_small.obj");
  const RenderInput in = read_render_input(spot);
  EXPECT_FALSE(in.morph);
  ASSERT_EQ(in.scene.shapes.size(), 1u);
  EXPECT_EQ(in.scene.colours.rows(), in.scene.shapes[0].rows());
  EXPECT_GE(in.scene.colours.minCoeff(), 0.2f - 1e-6f);
  EXPECT_LE(in.scene.colours.maxCoeff(), 0.9f + 1e-6f);
  // A mesh with other vertices cannot lend its colours.
  EXPECT_EQ(test::thrown_error([&] {
              read_render_input(spot, {test::shared_mesh("bunny_small.obj")});
            }).code(),
            ErrorCode::InvalidArgument);
  EXPECT_EQ(test::thrown_error([] { read_render_input("/nonexistent/x.obj"); }).code(),
            ErrorCode::Io);
}

}  // namespace
}  // namespace spheremorph
