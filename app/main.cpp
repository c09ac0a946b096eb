// spheremorph: the command-line tool. Parses arguments, calls the library, maps errors to the
// exit codes of exit_codes.h. No algorithm lives here.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>

#include "commands.h"
#include "exit_codes.h"

using namespace spheremorph;
using namespace spheremorph::cli;

namespace {

constexpr const char* kFooter = R"(
Exit codes: 0 success; 1 a mesh is not usable (or could not be repaired); 2 an input could not be
read (missing file, unknown format, parse error); 3 an output could not be written; 4 bad command
line; 5 internal error.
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
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "spheremorph: morph any closed genus-0 triangle mesh into any other (Athanasiadis, Fudos, "
      "Nikou, Stamati, SAC 2010).\nThis version reads, checks, repairs and converts meshes."};
  app.footer(kFooter);
  app.set_version_flag("--version", std::string("spheremorph ") + SPHEREMORPH_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // global options may also follow the subcommand
  Log log;
  ReadOptions read;
  app.add_flag("-q,--quiet", log.quiet, "Print only results and errors");
  app.add_flag("-v,--verbose", log.verbose,
               "Print details (the input's own problems before fixes)");
  app.add_option("--max-faces", read.max_faces, "Refuse inputs with more faces (TOO_LARGE)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-vertices", read.max_vertices,
                 "Refuse inputs with more vertices (TOO_LARGE)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-face-corners", read.max_face_corners,
                 "Refuse polygons with more corners (TOO_LARGE); default 10000")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-file-bytes", read.max_file_bytes, "Refuse larger input files (TOO_LARGE)")
      ->check(CLI::PositiveNumber);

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
equal positions, dropping unreferenced vertices and faces that repeat an index, triangulating
polygons, flipping an inward mesh). Counts are those of the file as read. When only the fixes make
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
  convert_cmd->footer(kFooter);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsage;
  }

  try {
    if (check_cmd->parsed()) return run_check(check, read, log);
    if (repair_cmd->parsed()) return run_repair(repair, read, log);
    if (convert_cmd->parsed()) return run_convert(convert, read, log);
  } catch (const Error& e) {
    log.error(e.what());
    return exit_code_for(e.code());
  } catch (const std::bad_alloc&) {
    log.error("out of memory");
    return kInternal;
  } catch (const std::exception& e) {
    log.error(std::string("internal error: ") + e.what());
    return kInternal;
  }
  return kUsage;
}
