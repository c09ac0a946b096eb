// spheremorph: the command-line tool. Parses arguments, calls the library, maps errors to the
// exit codes of exit_codes.h. No algorithm lives here.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "exit_codes.h"
#include "numbers.h"
#include "resources.h"
#include "spheremorph/core/heap_pad.h"
#include "stages.h"
#include "timeout.h"
#include "wait_policy.h"

using namespace spheremorph;
using namespace spheremorph::cli;

namespace {

constexpr const char* kFooter = R"(
Exit codes: 0 success; 1 a mesh is not usable (or could not be repaired); 2 an input could not be
read (missing file, unknown format, parse error); 3 an output could not be written; 4 bad command
line; 5 internal error; 6 a usable mesh could not be mapped onto the sphere (map, morph); 7 the
two maps could not be merged, or the merged mesh would exceed --max-faces (morph); 8 the viewer
could not be served: the port is taken, or the page or three.js is not installed (view); 9 no
off-screen OpenGL ES 3 context could be made (render); 10 the run took longer than --timeout
(map, morph, features, render; nothing written).
Formats read: OBJ, OFF, PLY (ascii and binary, faces or tristrips), STL (ascii and binary), glTF 2.0
(.gltf, .glb). Formats written: .obj, .off, .ply (binary), .stl (binary), .glb.
More: README.md and docs/ in the source tree.)";

void add_repair_flags(CLI::App* cmd, RepairOptions& o) {
  cmd->add_flag("--fill-holes", o.fill_holes, "Triangulate every boundary loop (hole)");
  cmd->add_flag("--remove-degenerate", o.remove_degenerate, "Drop faces of exactly zero area");
  cmd->add_flag("--largest-component", o.largest_component,
                "Keep only the largest edge-connected piece (by faces)");
  cmd->add_flag("--split-nonmanifold", o.split_nonmanifold,
                "Give every fan of a pinched vertex or non-manifold edge its own vertices");
  cmd->add_flag("--reorient", o.reorient,
                "Flip faces so that neighbours agree, then point outward");
  cmd->add_option("--weld", o.weld_epsilon, "Merge vertices closer than EPS (in the file's units)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("EPS");
  cmd->add_flag("--remove-duplicate-faces", o.remove_duplicate_faces,
                "Drop both faces of a back-to-back pair and the extra copies of a face");
  cmd->add_flag("--split-degenerate-polygons", o.split_degenerate_polygons,
                "Split polygons with no valid triangulation (bow-ties) into non-zero-area "
                "triangles, or drop them");
  cmd->add_flag("--auto", o.auto_repair,
                "Every safe repair, in order (docs/repair.md): duplicates, non-manifold, "
                "degenerate, largest component, reorient, fill holes");
}

/// --timeout SECONDS of a long command (0: none, the default).
void add_timeout_option(CLI::App* cmd, double& seconds) {
  cmd->add_option("--timeout", seconds,
                  "Stop (exit 10, TIMEOUT) when the run takes longer than this, naming the stage "
                  "it was in; nothing is written then (docs/limits.md)")
      ->check(CLI::Range(0.001, 1e9))
      ->type_name("SECONDS");
}

/// `text` with every number of more than 15 digits before its point shortened to its first digits
/// and its magnitude: CLI11 prints a value like 1e300 in full, 301 digits, in its range errors.
std::string shorten_long_numbers(const std::string& text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) {
      out += text[i++];
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
    const std::size_t digits = end - i;
    std::size_t tail = end;  // the fraction, if any
    if (tail + 1 < text.size() && text[tail] == '.' &&
        std::isdigit(static_cast<unsigned char>(text[tail + 1]))) {
      ++tail;
      while (tail < text.size() && std::isdigit(static_cast<unsigned char>(text[tail]))) ++tail;
    }
    if (digits <= 15) {
      out.append(text, i, tail - i);
    } else {
      out += text.substr(i, 6) + "... (a " + std::to_string(digits) + "-digit number, about " +
             text.substr(i, 1) + "." + text.substr(i + 1, 2) + "e+" + std::to_string(digits - 1) +
             ")";
    }
    i = tail;
  }
  return out;
}

/// CLI11's message for a command line it refuses, its long numbers shortened.
std::string failure_message(const CLI::App* app, const CLI::Error& e) {
  return shorten_long_numbers(CLI::FailureMessage::simple(app, e));
}

/// The message for a command line without a known command: the word that is no command, or
/// that there is none, then the commands.
std::string no_command_message(CLI::App& app) {
  std::string names;
  for (const CLI::App* cmd : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + cmd->get_name();
  }
  const std::vector<std::string> extra = app.remaining();
  std::string what = "no command given";
  if (!extra.empty()) {
    const std::string word = shorten_long_numbers(extra.front());
    what = word.rfind('-', 0) == 0 ? "unknown option '" + word + "' and no command given"
                                   : "'" + word + "' is not a command";
  }
  return "spheremorph: error: " + what + "; the commands are " + names +
         " ('spheremorph --help' says what each does)\n";
}

/// The fallback order of --init auto as prose: "progressive, then thermal, then ...".
std::string fallback_order_text() {
  std::string s;
  for (const SphereInit init : kSphereInitFallbackOrder) {
    s += (s.empty() ? "" : ", then ") + std::string(sphere_init_name(init));
  }
  return s;
}

/// --init, --objective and --max-iterations, the same for map and morph.
void add_sphere_map_flags(CLI::App* cmd, std::string& init, std::string& objective,
                          int& max_iterations) {
  cmd->add_option("--init", init,
                  "Initial map: " + kSphereInitNames.list() + " (default " + init + ")")
      ->check(CLI::IsMember(kSphereInitNames.names()))
      ->type_name("NAME");
  cmd->add_option(
         "--objective", objective,
         "Optimisation objective: " + kSphereObjectiveNames.list() + " (default " + objective + ")")
      ->check(CLI::IsMember(kSphereObjectiveNames.names()))
      ->type_name("NAME");
  cmd->add_option("--max-iterations", max_iterations,
                  "Cap on optimisation sweeps (default " + std::to_string(max_iterations) +
                      "; 0: no sweeps)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("N");
}

}  // namespace

int main(int argc, char** argv) {
  spheremorph::cli::sleep_while_waiting(argv);
  spheremorph::pad_heap();
  CLI::App app{
      "spheremorph: morph any closed genus-0 triangle mesh into any other (Athanasiadis, Fudos, "
      "Nikou, Stamati, SAC 2010).\nThis version reads, checks, repairs and converts meshes, maps "
      "them onto the sphere, morphs one into another (with or without the paper's feature "
      "alignment), and draws the morph."};
  app.footer(kFooter);
  app.set_version_flag("--version", std::string("spheremorph ") + SPHEREMORPH_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // global options may also follow the subcommand
  app.failure_message(failure_message);
  Log log;
  ReadOptions read;
  int threads = 0;  // 0: OpenMP's default, all hardware threads
  app.add_option("--threads", threads,
                 "Threads for the parallel stages (default: all hardware threads); the outputs "
                 "are the same bytes for any N")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  app.add_flag("-q,--quiet", log.quiet, "Print only results and errors");
  app.add_flag("-v,--verbose", log.verbose,
               "Print details (the input's own problems before fixes)");
  app.add_option("--max-faces", read.max_faces,
                 "Refuse inputs with more faces (TOO_LARGE); for morph: the merged mesh's budget")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-vertices", read.max_vertices,
                 "Refuse inputs with more vertices (TOO_LARGE)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-face-corners", read.max_face_corners,
                 "Refuse polygons with more corners (TOO_LARGE); default 10000")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-file-bytes", read.max_file_bytes, "Refuse larger input files (TOO_LARGE)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--lenient", read.lenient,
               "Read a binary STL whose facet count disagrees with its size: take the smaller "
               "count and warn (default: TRUNCATED or BAD_HEADER)");

  CheckArgs check;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Say whether each file is usable for morphing (exit 0: all, 1: some not, 2: some "
      "unreadable)");
  check_cmd->add_option("FILE", check.files, "Mesh files")->required();
  check_cmd->add_flag("--json", check.json, "Print one JSON object per file, one per line");
  check_cmd->footer(std::string(R"(
A mesh is usable when it is one component, closed, edge- and vertex-manifold, consistently
oriented, genus 0, with no zero-area, repeated-index or duplicate faces, at least 4 vertices,
finite coordinates and a non-zero volume, and stays so after the lossless fixes (welding exactly
equal positions where that keeps the mesh manifold, dropping unreferenced vertices and faces that
repeat an index, triangulating polygons, flipping an inward mesh). Counts are those of the file as read. When only the fixes make
a file usable, check says so; 'spheremorph repair IN -o OUT' then writes the fixed mesh.
)") + kFooter);

  RepairArgs repair;
  CLI::App* repair_cmd = app.add_subcommand(
      "repair",
      "Repair a mesh; write OUT only if the result is usable (exit 0), else exit 1 and write "
      "nothing");
  repair_cmd->add_option("IN", repair.input, "Input mesh")->required();
  repair_cmd->add_option("-o,--output", repair.output, "Output mesh (.obj .off .ply .stl .glb)")
      ->required();
  repair_cmd->add_option("--report", repair.report,
                         "Write a JSON report of the repair to this file");
  add_repair_flags(repair_cmd, repair.options);
  repair_cmd->footer(kFooter);

  ConvertArgs convert;
  CLI::App* convert_cmd = app.add_subcommand(
      "convert", "Convert IN to OUT (format from the extension), after the lossless fixes");
  convert_cmd->add_option("IN", convert.input, "Input mesh")->required();
  convert_cmd->add_option("OUT", convert.output, "Output mesh (.obj .off .ply .stl .glb)")
      ->required();
  convert_cmd->add_flag("--require-usable", convert.require_usable,
                        "Refuse (exit 1) to convert a mesh that is not usable");
  convert_cmd
      ->add_option("--scale", convert.scale,
                   "Multiply every coordinate by S (> 0) before writing: to bring a mesh into "
                   "the range float32 outputs hold (.glb, .stl, the morph's .glb), or into "
                   "your units")
      ->type_name("S")
      ->check(CLI::PositiveNumber);
  convert_cmd->footer(kFooter);

  MapArgs map;
  CLI::App* map_cmd = app.add_subcommand(
      "map",
      "Map a usable mesh onto the unit sphere, bijectively (certified); write OUT only if the "
      "map is certified (exit 0), else exit 6 and write nothing");
  map_cmd->add_option("IN", map.input, "Input mesh (must be usable: see 'check')")->required();
  map_cmd->add_option("-o,--output", map.output, "Output mesh (.obj or .ply)")->required();
  add_sphere_map_flags(map_cmd, map.init, map.objective, map.max_iterations);
  double map_timeout = 0;
  add_timeout_option(map_cmd, map_timeout);
  map_cmd->add_option("--report", map.report,
                      "Write a JSON report of the map to this file (also when it fails)");
  map_cmd->footer(std::string(R"(
IN is read and given the lossless fixes only (see 'check'); a mesh that is still not usable is
refused (exit 1): run 'spheremorph repair' first.

Initial maps (--init; the default is )") +
                  map.init + R"():
  auto     )" + fallback_order_text() +
                  R"(: each attempt is the initial
           map, the optimisation and the certificate, and the first certified map is written.
           An attempt that fails (MAP_FAILED or NOT_CERTIFIED) is noted and the next one runs;
           an error about the input or the options stops at once. When all fail: exit 6,
           MAP_FAILED, with every attempt's reason. The report's init_used names the one that
           served, init_failures the attempts before it. An explicit NAME runs that one only.
  laplace  the paper, section 3.1: radial projection V/|V|, then each vertex moved to the
           normalised area-weighted sum of the centroids of its faces until no face is folded.
           Fails (exit 6, MAP_FAILED) when it collapses or stalls, as it can on long limbs.
  thermal  the paper, section 3.1 (Brechbuehler, Gerig, Kuebler 1995): latitude from a Laplace
           solve between poles at the ends of the mesh diameter, longitude from a second solve
           with a date line from pole to pole.
  tutte    ours: the radial projection when it is already fold-free (the optimum of the paper
           objective); otherwise a Tutte embedding (uniform weights) of the mesh minus one
           vertex star, its link fixed on a convex polygon, lifted to the sphere by inverse
           gnomonic projection, which keeps every face positively oriented in exact arithmetic.
           Harmonic, so it crowds long limbs (and can fold there by rounding).
  progressive  ours: the radial projection when it is already fold-free; otherwise the mesh
           simplified by edge collapses to a tetrahedron, placed on the sphere, and refined
           collapse by collapse, each restored vertex placed where all its faces stay positive
           (exact test) and moved towards its own direction. Fold-free by construction, close
           to the optimum, and the fastest.
The optimisation starts from the initial map even when rounding or the method left folded
faces, never makes them worse and usually unfolds them; folds that remain fail the map (exit 6).
Objectives (--objective), optimised with no face ever folded:
  paper    eq. 5: maximise the mean of S(v) . M(v), M(v) the unit direction of v from the
           centre, so each vertex stays close to its own direction. The fastest (about a fifth
           of equiareal's time), but it crowds long parts: human_man's median face covers 1/750
           or 750 times its share of the sphere.
  area     eqs. 2-3, the variant the paper rejected: equal face areas 4 pi / #F (a penalty),
           maximise the mean cosine of the edge arcs.
  equiareal  (default) ours: each face's share of the sphere towards its share of the surface,
           minimising sum over faces of ln(A/T)^2 + lambda (MIPS - 2), MIPS the angle distortion
           of the face's chord triangle, lambda lowered 0.3, 0.1, 0.03; each iteration one
           whole-mesh step (the faces' pressure smoothed by a Laplacian) and one sweep of
           per-vertex Newton steps, each kept only if it lowers the energy. From the progressive
           start it runs coarse to fine, on every level of the hierarchy (the 48k horse: 2.3 s
           on 2 cores, median |log2 area ratio| 0.125, no face under 1% of its share; see
           docs/sphere_map.md).

OUT (.obj or .ply) holds the same faces as IN after the lossless fixes, in the same order, and
one vertex per vertex of IN (same order) at its unit vector on the sphere. It is written only
when the map is certified: every vertex within 1e-12 of the unit sphere, every face positively
oriented (exact predicate), spherical face areas summing to 4 pi, so no two faces overlap.
A one-line summary goes to stderr; progress too for runs longer than half a second (not with
--quiet).
)" + kFooter);

  FeaturesArgs features;
  CLI::App* features_cmd = app.add_subcommand(
      "features",
      "Find the feature regions and feature points of a usable mesh (paper section 5); write "
      "OUT.ply with each vertex's concavity, region and colour");
  features_cmd->add_option("IN", features.input, "Input mesh (must be usable: see 'check')")
      ->required();
  features_cmd->add_option("-o,--output", features.output, "Output mesh (.ply)")->required();
  features_cmd->add_option("--json", features.json,
                           "Write the regions, the region graph and the feature points as JSON");
  double features_timeout = 0;
  add_timeout_option(features_cmd, features_timeout);
  FeatureOptions& fo = features.options;
  // A number option of `features` with its range and its default in the help.
  const auto add_range = [features_cmd](const char* name, double& value, const std::string& help,
                                        double lo, double hi, int digits, const char* type) {
    features_cmd->add_option(name, value, help + " (default " + fixed(value, digits) + ")")
        ->check(CLI::Range(lo, hi))
        ->type_name(type);
  };
  add_range("--concavity-threshold", fo.concavity_threshold,
            "A vertex deeper than this x sqrt(area) under the convex hull seeds a concave region",
            1e-6, 0.999999, 3, "X");
  add_range("--crease-angle", fo.crease_angle_deg,
            "Faces whose normals differ by more than this many degrees are a crease that no "
            "region crosses",
            1e-6, 180.0, 0, "DEG");
  add_range("--min-region", fo.min_region_share,
            "Regions under this share of the area merge into a neighbour", 0.0, 0.999999, 4, "X");
  features_cmd->footer(R"(
IN is read and given the lossless fixes only (see 'check'); a mesh that is still not usable is
refused (exit 1).
The concavity intensity of a vertex is its distance to the convex hull of the mesh (Qhull); a
concave region grows from vertices deeper than the threshold over neighbours at least half as
deep; the convex regions are the pieces between them; creases cut both; small regions merge into
the neighbour with the longest shared boundary. The region graph joins regions that touch, with
the geodesic distance (heat method) between their centroids; the reduced graph keeps the short
edges and a minimum spanning tree. Feature points are the extrema of the concavity within 5% of
sqrt(area) in their region: concave points (deepest) and convex tips (on the hull, the farthest
from the centroid). docs/features.md has every choice and the JSON keys.
OUT.ply (binary) has the prepared mesh's vertices and faces with the vertex properties
'concavity' (float, in the mesh's units), 'region' (int, 0 the largest) and red/green/blue.
)" + std::string(kFooter));

  MorphArgs morph;
  CLI::App* morph_cmd = app.add_subcommand(
      "morph",
      "Morph A into B: map both onto the sphere, merge the maps, write OUT.glb (a glTF morph "
      "that viewers play); nothing written unless every stage succeeds");
  morph_cmd->add_option("A", morph.input_a, "The mesh at t = 0 (must be usable: see 'check')")
      ->required();
  morph_cmd->add_option("B", morph.input_b, "The mesh at t = 1 (must be usable)")->required();
  morph_cmd->add_option("-o,--output", morph.output, "Output morph (.glb)")->required();
  morph_cmd
      ->add_option("--features", morph.features,
                   "Feature correspondence: " + kFeatureModeNames.list() + " (default " +
                       morph.features + ")")
      ->check(CLI::IsMember(kFeatureModeNames.names()))
      ->type_name("MODE");
  morph_cmd
      ->add_option("--landmarks", morph.landmarks,
                   "Pairs 'iA iB' of 0-based vertex ids, one per line ('#' comments) that must "
                   "meet, with or without --features; with auto, three or more also turn the "
                   "pose of a B bent far")
      ->type_name("FILE");
  morph_cmd
      ->add_option("--refine-rounds", morph.refine_rounds,
                   "auto: at most N remaps of the dense refinement: the first maps B afresh, "
                   "coarse to fine, with the pairs; each later one is 150 equiareal sweeps of B "
                   "(default: 1, or 2 when B is posed through the sphere maps)")
      ->check(CLI::Range(1, 20))
      ->type_name("N");
  morph_cmd->add_flag("--aligned", morph.aligned,
                      "Export B moved onto A by the features' similarity (rotation, scale, "
                      "translation), so the morph shows the change of shape alone");
  morph_cmd->add_flag("--plain", morph.plain,
                      "Write only the standard glTF morph, without the viewer's _SPHERE and "
                      "_REGION_A/_REGION_B vertex attributes");
  morph_cmd
      ->add_option("--interpolation", morph.interpolation,
                   "In-between shapes: " + kInterpolationNames.list() + " (default " +
                       morph.interpolation + ")")
      ->check(CLI::IsMember(kInterpolationNames.names()))
      ->type_name("MODE");
  morph_cmd
      ->add_option("--keyframes", morph.keyframes,
                   "arap: the .glb's shapes from A to B, played as a cross-fade (default " +
                       std::to_string(morph.keyframes) + ")")
      ->check(CLI::Range(2, 1000))
      ->type_name("K");
  morph_cmd
      ->add_option("--frames", morph.frames,
                   "Also write N OBJ frames at evenly spaced t (0 and 1 included; N >= 2)")
      ->type_name("N");
  morph_cmd->add_option("--frames-dir", morph.frames_dir, "Where the frames go (with --frames)")
      ->type_name("DIR");
  morph_cmd->add_option("--report", morph.report,
                        "Write a JSON report of the morph to this file (also when it fails)");
  morph_cmd
      ->add_option("--max-faces", morph.max_faces,
                   "Budget of the MERGED mesh, in faces (default " +
                       std::to_string(morph.max_faces) +
                       "; 0: none); over it: exit 7, before the maps are made when predicted")
      ->check(CLI::NonNegativeNumber)
      ->type_name("N");
  add_sphere_map_flags(morph_cmd, morph.init, morph.objective, morph.max_iterations);
  double morph_timeout = 0;
  add_timeout_option(morph_cmd, morph_timeout);
  morph_cmd->footer(std::string(R"(
A and B are read and given the lossless fixes only (see 'check'); a mesh that is still not usable
is refused (exit 1): run 'spheremorph repair' first. Both are mapped onto the sphere with the same
--init, --objective and --max-iterations as 'map' (the default, auto, tries
)" + fallback_order_text() + R"( until one is certified; exit 6 when none is),
the two maps are overlaid into one merged mesh whose vertices are the vertices of A, of B and
every crossing of their edges, and its invariants are checked (closed, manifold, genus 0,
oriented, on both surfaces; exit 7 when one fails).

OUT.glb holds one mesh: POSITION is the merged mesh on A (t = 0), morph target 0 holds the
displacements to B (t = 1), with normals, and an animation plays t = 0 -> 1 -> 0 (with arap, the
default, through the in-between shapes that follow B as targets 1 .. K - 1). Unless
--plain, the primitive also carries _SPHERE (each vertex on the unit sphere) and, with features,
_REGION_A/_REGION_B (feature regions), which 'spheremorph view' shows. Open it with
'spheremorph view OUT.glb', in Blender (File > Import > glTF 2.0), the three.js editor or any glTF
viewer (docs/morph_export.md).
With --frames N --frames-dir DIR, N OBJ files DIR/<OUT's stem>_<i>.obj hold the in-between shapes
at t = i / (N - 1).
--interpolation (docs/interpolation.md):
  arap    (default) rotation-aware: each vertex's rotation and stretch from A to B interpolated
          apart (the rotation on its shortest path, consistent over the mesh; the scale
          geometrically), the shape rebuilt by one sparse solve per frame on A's and on B's own
          meshes and carried to the merged one. The .glb then holds --keyframes K shapes
          (t = 1/K ... 1) as morph targets, and its animation cross-fades from one to the next.
  linear  the paper's P(t) = (1 - t) A + t B: whatever turns between A and B shrinks on the way;
          one morph target.
  t = 0 and t = 1 are A and B exactly with either; the report's 'interpolation' gives the middle
  frame's edge-length deviation and volume ratio for the chosen scheme and for linear.

--max-faces here is the merged mesh's budget, wherever it is written on the command line (for
morph it is not the read limit it is for the other commands). The merged size is predicted from
the vertex counts (crossings about 6.6 sqrt(#A #B)) before the maps are made and checked exactly
once the crossings are known.
--features (paper section 5, docs/features.md):
  off    A and B are overlaid as their maps lie (the paper's 'no alignment' baseline).
  paper  the paper's method: concavity (distance to the convex hull), feature regions, region
         graphs; B aligned onto A from the three highest-degree regions; regions and feature
         points paired; B's map remapped (equiareal objective with a soft target per pair, every
         face kept positive, certified) so that paired points meet on the sphere.
  auto   (default) paper, then B registered and bent onto A (or, when no similarity lays it
         there, posed through the sphere maps and bent), vertices of B paired with their nearest
         vertices of A on the bent shapes (kept when both agree), and B mapped again with the
         pairs, coarse to fine, while that helps (at most --refine-rounds remaps). When B does
         not lie on A after all that, auto keeps paper's sparse pairs. On the 6,890-vertex
         human pair (2 cores): 0.87% of sqrt(area) from the true partner, the feature stage
         0.75 s, the whole morph 1.6 s.
  The maps use --objective (equiareal by default) with any --features; the remap of B is
  always equiareal.
--landmarks FILE adds user pairs (stronger than automatic ones; alone with --features off). Ids
are those of the files as written; an id out of range, repeated, or merged by a lossless fix is
refused (exit 4) naming the line. The report's feature_stage gives every pair's remaining angle.
--aligned (with paper or auto): t = 1 is B moved onto A by the similarity the feature stage found,
instead of B in its own frame (t = 0 is always exactly A).
A one-line summary goes to stderr; progress too for runs longer than half a second (not with
--quiet); --verbose adds both certificates, the overlay's counts and the invariant figures.
)") + kFooter);

  RenderArgs render;
  CLI::App* render_cmd = app.add_subcommand(
      "render",
      "Draw a morph .glb (a picture at t, a sheet of K pictures, a GIF or MP4), a mesh or a "
      "sphere map, off-screen with OpenGL ES (no display needed)");
  render_cmd->add_option("IN", render.input, "A morph .glb, a mesh or a sphere map (.obj .ply ...)")
      ->required();
  render_cmd
      ->add_option("-o,--output", render.output, "Output picture (.png) or animation (.gif .mp4)")
      ->required();
  render_cmd->add_option("--t", render.t, "The morph's time for a .png (default 0.5)")
      ->check(CLI::Range(0.0, 1.0))
      ->type_name("T");
  render_cmd
      ->add_option("--size", render.size,
                   "Picture size; with --sheet, of each panel (default 512x512)")
      ->type_name("WxH");
  render_cmd
      ->add_option(
          "--view", render.view,
          "Where the camera looks from: " + kViewNames.list() + " (default " + render.view + ")")
      ->check(CLI::IsMember(kViewNames.names()))
      ->type_name("VIEW");
  double render_timeout = 0;
  add_timeout_option(render_cmd, render_timeout);
  render_cmd->add_flag("--wire", render.wire, "Draw the triangles' edges over the surface");
  render_cmd->add_flag("--flat", render.flat, "Flat shading: one normal per face");
  render_cmd->add_option("--frames", render.frames, "Frames of a .gif or .mp4 (default 48)")
      ->check(CLI::Range(2, 10000))
      ->type_name("N");
  render_cmd->add_option("--fps", render.fps, "Frames per second of a .gif or .mp4 (default 24)")
      ->check(CLI::Range(1.0, 100.0))
      ->type_name("F");
  render_cmd->add_flag("--one-way", render.one_way,
                       "The animation plays t = 0 -> 1 only (default 0 -> 1 -> 0, a loop)");
  render_cmd->add_option("--sheet", render.sheet, "K pictures side by side at t = 0 ... 1 (a .png)")
      ->check(CLI::Range(1, 64))
      ->type_name("K");
  render_cmd
      ->add_option("--colours-from", render.colours_from,
                   "Colour IN's vertices by the positions of this mesh (same vertices): a sphere "
                   "map in its mesh's colours")
      ->type_name("MESH");
  render_cmd->add_flag("--regions", render.regions,
                       "Colour by feature regions (paper section 5): a usable mesh's own, as "
                       "'features' finds them; a morph's, A's regions as the morph carries them");
  render_cmd->add_flag("--sphere", render.sphere,
                       "A morph: draw its merged mesh on the sphere, where the two maps are "
                       "overlaid (with --wire: the paper's Figure 3), in the colours of A");
  render_cmd->footer(R"(
A morph .glb (from 'morph') is drawn as the paper interpolates it: a GLSL vertex shader blends A's
and B's positions by t; its surface turns from A's colour (orange) to B's (blue). Any other file
is one mesh, coloured by position (x red, y green, z blue): render a mesh and, with
--colours-from MESH, its sphere map to see where each part of the mesh went on the sphere;
--regions colours a usable mesh by its feature regions (grey the largest, as 'features' writes),
or a morph made with --features by A's regions. --sphere draws a morph's merged mesh on the
sphere (the overlay of the two maps; add --wire to see its edges).
The camera frames every shape of the morph, so all frames and panels share it; the silhouette is
outlined. Drawing is OpenGL ES 3 through EGL: the GPU when there is one, Mesa's software
rasteriser (llvmpipe) on a server without one; no X server or display is needed.
.png: one picture (or --sheet K panels, like the paper's Figures 7-10). .gif: an animation with
one 256-colour palette. .mp4: H.264 through ffmpeg, which must be on PATH (exit 3 if not).
Exit 9 (RENDER_FAILED) when no OpenGL ES 3 context can be made; the message names the call.
Nothing is written unless everything was drawn; each file is written atomically.
)" + std::string(kFooter));

  ViewArgs view;
  CLI::App* view_cmd = app.add_subcommand(
      "view", "Serve the web viewer and a morph .glb on 127.0.0.1 and print its URL");
  view_cmd->add_option("FILE", view.file, "A morph .glb written by 'spheremorph morph'")
      ->required();
  view_cmd
      ->add_option("--port", view.port,
                   "TCP port on 127.0.0.1 (default " + std::to_string(view.port) +
                       "; 0: any free port, the URL names it)")
      ->check(CLI::Range(0, 65535))
      ->type_name("P");
  view_cmd
      ->add_option("--viewer-dir", view.viewer_dir,
                   "The viewer page's folder (default $SPHEREMORPH_VIEWER_DIR, else the "
                   "source tree's viewer/)")
      ->type_name("DIR");
  view_cmd->footer(std::string(R"(
FILE is checked first (exit 2 when it is not a readable morph). The page plays the morph on the
GPU (three.js morph targets): a t slider, play/pause and speed, orbit controls, wireframe and flat
shading, side-by-side A | morph | B, and, when the file has them, the sphere map and the feature
regions; another .glb can be dropped on it. It needs three.js: 'cd viewer && npm ci'. The URL goes
to stdout; the command does not open a browser. Ctrl-C (or SIGTERM) stops it (exit 0).
docs/viewer.md has the details.
)") + kFooter);

  // The command, its errors mapped to exit codes.
  const auto run_command = [&]() -> int {
    try {
      if (check_cmd->parsed()) return run_check(check, read, log);
      if (repair_cmd->parsed()) return run_repair(repair, read, log);
      if (convert_cmd->parsed()) return run_convert(convert, read, log);
      if (map_cmd->parsed()) return run_map(map, read, log);
      if (features_cmd->parsed()) return run_features(features, read, log);
      if (render_cmd->parsed()) return run_render(render, read, log);
      if (morph_cmd->parsed()) {
        // For morph, --max-faces is the merged budget wherever it was written: one given before
        // the subcommand (parsed as the global read limit) moves there, unless morph has its own.
        if (app.get_option("--max-faces")->count() > 0) {
          if (morph_cmd->get_option("--max-faces")->count() == 0) morph.max_faces = read.max_faces;
          read.max_faces = ReadOptions{}.max_faces;
        }
        return run_morph(morph, read, log);
      }
      if (view_cmd->parsed()) return run_view(view, log);
    } catch (const Error& e) {
      log.error(e.what());
      return exit_code_for(e.code());
    } catch (const std::bad_alloc&) {
      // No output has been begun that is left behind: every output is staged and renamed at
      // the end, and the staged files are removed on the way out.
      log.error("out of memory during stage " + stage_text(current_stage()) + ", at a peak of " +
                fixed(peak_resident_bytes() / 1048576.0, 1) +
                " MiB resident; nothing was written. Free memory, raise the process's limit "
                "(ulimit -v), or use smaller inputs (docs/limits.md)");
      return kInternal;
    } catch (const std::exception& e) {
      log.error(std::string("internal error: ") + e.what());
      return kInternal;
    }
    return kUsage;
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Without a known command CLI11 says "A subcommand is required", even after an unknown one.
    const bool no_command =
        app.get_subcommands().empty() && (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr ||
                                          dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr);
    if (no_command) {
      std::fputs(no_command_message(app).c_str(), stderr);
    } else {
      app.exit(e);
    }
    return kUsage;
  }
  // --frames-dir alone: say which option is missing (morph.cpp's own check speaks of N).
  if (morph_cmd->parsed() && morph_cmd->get_option("--frames-dir")->count() > 0 &&
      morph_cmd->get_option("--frames")->count() == 0) {
    log.error(
        "--frames-dir DIR needs --frames N, the number of OBJ frames to write into DIR "
        "(N >= 2)");
    return kUsage;
  }
  if (threads > 0) omp_set_num_threads(threads);
  for (const auto& [cmd, seconds] : {std::pair{map_cmd, map_timeout},
                                     {features_cmd, features_timeout},
                                     {morph_cmd, morph_timeout},
                                     {render_cmd, render_timeout}}) {
    if (cmd->parsed() && seconds > 0) start_timeout(seconds, cmd->get_name());
  }
  enter_stage("read");  // until the command names its own stages
  const int code = run_command();
  commit_outputs();  // the command returned: whatever it wrote stands
  return code;
}
