// Tests of io.cpp's plumbing: atomic writes (no partial or temporary file survives a failure),
// write_mesh's format choice, format_from_extension and sniff_format, reading only regular
// files; and of output_files.h: output paths checked before the work, several outputs written
// all or none, writes through symbolic links.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/io/output_files.h"

namespace spheremorph {
namespace {

namespace fs = std::filesystem;

/// A fresh empty folder under the test binary's temp dir.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = test::temp_dir() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// The names in a folder.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Runs f, expects Error with `code`, and returns its message.
template <typename F>
std::string expect_error(ErrorCode code, F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error thrown";
  return "";
}

TEST(WriteFileAtomically, CreatesTheFileWithTheBytes) {
  const fs::path dir = fresh_dir("create");
  const std::string bytes("a\0b\nc", 5);
  write_file_atomically((dir / "x.bin").string(), bytes);
  EXPECT_EQ(read_file((dir / "x.bin").string()), bytes);
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"x.bin"});
}

TEST(WriteFileAtomically, WritesPiecesOneAfterAnother) {
  const fs::path dir = fresh_dir("pieces");
  const std::string first("glTF\0", 5), big(100000, 'x');
  write_file_atomically((dir / "x.glb").string(),
                        std::vector<std::string_view>{first, "", big, "!"});
  EXPECT_EQ(read_file((dir / "x.glb").string()), first + big + "!");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"x.glb"});
  // A failure leaves nothing, as for one piece.
  expect_error(ErrorCode::Io, [&] {
    write_file_atomically((dir / "missing" / "x.glb").string(),
                          std::vector<std::string_view>{first, big});
  });
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"x.glb"});
}

TEST(WriteFileAtomically, ReplacesAnExistingFile) {
  const fs::path dir = fresh_dir("replace");
  const std::string path = (dir / "mesh.obj").string();
  write_file_atomically(path, "old contents, longer than the new ones\n");
  write_file_atomically(path, "new\n");
  EXPECT_EQ(read_file(path), "new\n");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"mesh.obj"});
}

TEST(WriteFileAtomically, GivesTheUsualPermissions) {
  const fs::path dir = fresh_dir("perms");
  const std::string path = (dir / "p.obj").string();
  const mode_t old = ::umask(022);
  write_file_atomically(path, "x");
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);  // not mkstemp's 0600
}

TEST(WriteFileAtomically, MissingFolderIsIoAndLeavesNothing) {
  const fs::path dir = fresh_dir("missing");
  const std::string path = (dir / "no_such_folder" / "x.obj").string();
  const std::string what = expect_error(ErrorCode::Io, [&] { write_file_atomically(path, "x"); });
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(names_in(dir).empty());
}

TEST(WriteFileAtomically, UnwritableFolderIsIo) {
  // /proc refuses new files even for root.
  const std::string path = "/proc/spheremorph-atomic-test.obj";
  expect_error(ErrorCode::Io, [&] { write_file_atomically(path, "x"); });
  EXPECT_FALSE(fs::exists(path));
}

TEST(WriteFileAtomically, FailedRenameRemovesTheTemporaryFile) {
  // The target is a non-empty folder: the temporary file is written, the rename fails.
  const fs::path dir = fresh_dir("rename");
  const fs::path target = dir / "taken";
  fs::create_directories(target / "inside");
  expect_error(ErrorCode::Io, [&] { write_file_atomically(target.string(), "data"); });
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"taken"});
  EXPECT_EQ(names_in(target), std::vector<std::string>{"inside"});
}

TEST(WriteMesh, FormatFromTheExtension) {
  const fs::path dir = fresh_dir("write_mesh");
  const Mesh m = test::tetrahedron_mesh();
  for (const char* ext : {"obj", "OFF", "ply", "Stl", "glb"}) {
    const std::string path = (dir / (std::string("t.") + ext)).string();
    write_mesh(path, m);
    EXPECT_EQ(read_file(path), encode_mesh(m, format_from_extension(path))) << ext;
  }
  EXPECT_EQ(names_in(dir).size(), 5u);
}

TEST(WriteMesh, UnknownOrTextGltfExtensionIsUnknownFormatAndWritesNothing) {
  const fs::path dir = fresh_dir("write_mesh_unknown");
  for (const char* name : {"t.xyz", "t.gltf", "noext"}) {
    expect_error(ErrorCode::UnknownFormat,
                 [&] { write_mesh((dir / name).string(), test::tetrahedron_mesh()); });
  }
  EXPECT_TRUE(names_in(dir).empty());
}

TEST(WriteMesh, EncoderFailureWritesNothing) {
  const fs::path dir = fresh_dir("write_mesh_bad");
  Mesh m = test::tetrahedron_mesh();
  m.F(0, 0) = -1;
  expect_error(ErrorCode::InvalidArgument, [&] { write_mesh((dir / "bad.obj").string(), m); });
  EXPECT_TRUE(names_in(dir).empty());
}

TEST(FormatFromExtension, CaseInsensitiveAndOnlyTheLastComponent) {
  EXPECT_EQ(format_from_extension("a.obj"), Format::Obj);
  EXPECT_EQ(format_from_extension("dir/A.OBJ"), Format::Obj);
  EXPECT_EQ(format_from_extension("x.Off"), Format::Off);
  EXPECT_EQ(format_from_extension("x.tar.ply"), Format::Ply);
  EXPECT_EQ(format_from_extension("x.STL"), Format::Stl);
  EXPECT_EQ(format_from_extension("scene.gltf"), Format::Gltf);
  EXPECT_EQ(format_from_extension("scene.GlB"), Format::Glb);
  EXPECT_EQ(format_from_extension("my.obj/mesh"), Format::Unknown);
  EXPECT_EQ(format_from_extension("my.obj\\mesh"), Format::Unknown);
  EXPECT_EQ(format_from_extension("mesh"), Format::Unknown);
  EXPECT_EQ(format_from_extension("mesh.objx"), Format::Unknown);
  EXPECT_EQ(format_from_extension("mesh."), Format::Unknown);
  EXPECT_EQ(format_from_extension(""), Format::Unknown);
}

TEST(SniffFormat, MagicNumbersAndHeaders) {
  EXPECT_EQ(sniff_format("glTF\x02\0\0\0"), Format::Glb);
  EXPECT_EQ(sniff_format("ply\nformat ascii 1.0\n"), Format::Ply);
  EXPECT_EQ(sniff_format("ply\r\nformat ascii 1.0\r\n"), Format::Ply);
  EXPECT_EQ(sniff_format("plywood"), Format::Unknown);
  EXPECT_EQ(sniff_format("solid cube\nfacet normal 0 0 1\n"), Format::Stl);
  EXPECT_EQ(sniff_format("  solid\n"), Format::Stl);
  EXPECT_EQ(sniff_format("solidify 1 2 3\n"), Format::Unknown);
  EXPECT_EQ(sniff_format("{\n  \"asset\": {\"version\": \"2.0\"}\n}"), Format::Gltf);
  EXPECT_EQ(sniff_format("{\"meshes\": []}"), Format::Unknown);
  EXPECT_EQ(sniff_format("OFF\n4 4 0\n"), Format::Off);
  EXPECT_EQ(sniff_format("# comment\n\nCOFF 4 4 0\n"), Format::Off);
  EXPECT_EQ(sniff_format("NOFF\n"), Format::Off);
  EXPECT_EQ(sniff_format("# exported\nv 1 2 3\n"), Format::Obj);
  EXPECT_EQ(sniff_format("mtllib a.mtl\nv 1 2 3\n"), Format::Obj);
  EXPECT_EQ(sniff_format("o thing\n"), Format::Obj);
  EXPECT_EQ(sniff_format("hello world\n"), Format::Unknown);
  EXPECT_EQ(sniff_format(""), Format::Unknown);
}

TEST(SniffFormat, BinaryStlBySizeEvenWhenTheHeaderSaysSolid) {
  std::string stl(84 + 2 * 50, '\0');
  std::memcpy(stl.data(), "solid but binary", 16);
  const std::uint32_t n = 2;
  std::memcpy(stl.data() + 80, &n, 4);
  EXPECT_EQ(sniff_format(stl), Format::Stl);
  // One byte more breaks the size rule; then "solid" decides (ascii STL).
  EXPECT_EQ(sniff_format(stl + "x"), Format::Stl);
  // Without "solid" and with the wrong size, the content does not decide.
  std::string other(84 + 50 + 1, '\0');
  std::memcpy(other.data() + 80, &n, 4);
  EXPECT_EQ(sniff_format(other), Format::Unknown);
}

TEST(SniffFormat, OurEncodersAreRecognised) {
  const Mesh m = test::tetrahedron_mesh();
  EXPECT_EQ(sniff_format(encode_mesh(m, Format::Obj)), Format::Obj);
  EXPECT_EQ(sniff_format(encode_mesh(m, Format::Off)), Format::Off);
  EXPECT_EQ(sniff_format(encode_mesh(m, Format::Ply)), Format::Ply);
  EXPECT_EQ(sniff_format(encode_mesh(m, Format::Stl)), Format::Stl);
  EXPECT_EQ(sniff_format(encode_mesh(m, Format::Glb)), Format::Glb);
}

TEST(ReadFile, MissingFileAndFolderAreIo) {
  const fs::path dir = fresh_dir("read_file");
  expect_error(ErrorCode::Io, [&] { read_file((dir / "nope.obj").string()); });
  expect_error(ErrorCode::Io, [&] { read_file(dir.string()); });
}

TEST(ReadFile, AFifoIsRefusedWithoutBlocking) {
  const fs::path dir = fresh_dir("read_fifo");
  const std::string fifo = (dir / "pipe.obj").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer ever opens the FIFO: a reader that opened it for a blocking read would wait
  // forever, and the ctest timeout would end this test.
  const std::string message = expect_error(ErrorCode::Io, [&] { read_file(fifo); });
  EXPECT_NE(message.find("FIFO"), std::string::npos) << message;
  EXPECT_NE(message.find(fifo), std::string::npos) << message;
  const Error e = test::thrown_error([&] { read_soup(fifo); });
  EXPECT_EQ(e.code(), ErrorCode::Io);
}

TEST(ReadFile, DevicesAndFoldersAreNamedByTheirKind) {
  const fs::path dir = fresh_dir("read_kinds");
  EXPECT_NE(expect_error(ErrorCode::Io, [&] { read_file("/dev/zero"); }).find("character device"),
            std::string::npos);
  const std::string from_soup = test::thrown_error([&] { read_soup("/dev/zero"); }).what();
  EXPECT_NE(from_soup.find("character device"), std::string::npos) << from_soup;
  EXPECT_EQ(from_soup.find("empty"), std::string::npos) << from_soup;
  EXPECT_NE(expect_error(ErrorCode::Io, [&] { read_file(dir.string()); }).find("directory"),
            std::string::npos);
}

TEST(ReadFile, OverTheLimitIsTooLarge) {
  const fs::path dir = fresh_dir("read_file_limit");
  write_file_atomically((dir / "big.obj").string(), std::string(101, 'x'));
  expect_error(ErrorCode::TooLarge, [&] { read_file((dir / "big.obj").string(), 100); });
  EXPECT_EQ(read_file((dir / "big.obj").string(), 101).size(), 101u);
}

// Catalogue R1: read_soup passes ReadOptions::max_file_bytes to read_file, so a larger file is
// refused by its size, before its bytes are read or parsed.
TEST(ReadSoup, OverMaxFileBytesIsTooLarge) {
  ReadOptions options;
  options.max_file_bytes = 100;
  const std::string message = expect_error(
      ErrorCode::TooLarge, [&] { read_soup(test::shared_mesh("bunny.obj"), options); });
  EXPECT_NE(message.find("over the limit of 100"), std::string::npos) << message;
  EXPECT_NE(message.find("bunny.obj"), std::string::npos) << message;
}

// ---------------------------------------------------------------------------------------------
// output_files.h: output paths checked before the work, outputs all or none, symbolic links
// ---------------------------------------------------------------------------------------------

/// The Error `f` throws, with its code checked and a part of its message.
template <typename F>
Error expect_io(const std::string& part, F&& f) {
  const Error e = test::thrown_error(f);
  EXPECT_EQ(e.code(), ErrorCode::Io) << e.what();
  EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  return e;
}

TEST(CheckOutputFile, AcceptsANewOrExistingFileAndLeavesNoProbe) {
  const fs::path dir = fresh_dir("outputs_ok");
  check_output_file((dir / "new.obj").string());
  write_file_atomically((dir / "old.obj").string(), "x");
  check_output_file((dir / "old.obj").string());
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"old.obj"});
}

TEST(CheckOutputFile, RefusesMissingFoldersFoldersAndSpecialFiles) {
  const fs::path dir = fresh_dir("outputs_refused");
  const std::string missing = (dir / "no_such_folder" / "r.json").string();
  const Error e = expect_io("does not exist", [&] { check_output_file(missing); });
  EXPECT_EQ(e.where().file, missing);
  write_file_atomically((dir / "file").string(), "x");
  expect_io("is not a folder", [&] { check_output_file((dir / "file" / "r.json").string()); });
  expect_io("is a directory", [&] { check_output_file(dir.string()); });
  const std::string fifo = (dir / "pipe.obj").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_io("FIFO", [&] { check_output_file(fifo); });
  expect_io("empty", [&] { check_output_file(""); });
  expect_io("character device", [&] { check_output_file("/dev/null"); });
}

TEST(CheckOutputFolder, AnExistingOrCreatableFolderPassesAndNothingIsMade) {
  const fs::path dir = fresh_dir("outputs_folder");
  check_output_folder(dir.string());
  check_output_folder((dir / "a" / "b").string());
  EXPECT_TRUE(names_in(dir).empty());
  write_file_atomically((dir / "file").string(), "x");
  expect_io("not a folder", [&] { check_output_folder((dir / "file").string()); });
  expect_io("not a folder", [&] { check_output_folder((dir / "file" / "sub").string()); });
}

TEST(StagedOutputs, NothingIsInPlaceBeforeCommitAndAllAfter) {
  const fs::path dir = fresh_dir("outputs_commit");
  write_file_atomically((dir / "b.txt").string(), "old");
  {
    StagedOutputs out;
    out.stage((dir / "a.txt").string(), "A");
    out.stage((dir / "b.txt").string(), "B");
    EXPECT_FALSE(fs::exists(dir / "a.txt"));
    EXPECT_EQ(read_file((dir / "b.txt").string()), "old");
    EXPECT_EQ(out.paths().size(), 2u);
    out.commit();
  }
  EXPECT_EQ(read_file((dir / "a.txt").string()), "A");
  EXPECT_EQ(read_file((dir / "b.txt").string()), "B");
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST(StagedOutputs, WithoutCommitNothingIsLeftNotEvenTheFoldersItMade) {
  const fs::path dir = fresh_dir("outputs_discard");
  {
    StagedOutputs out;
    out.create_folder((dir / "frames" / "deep").string());
    EXPECT_TRUE(fs::is_directory(dir / "frames" / "deep"));
    out.stage((dir / "frames" / "deep" / "f_0.obj").string(), "0");
    out.stage((dir / "m.glb").string(), "glb");
  }  // destroyed: as after a failure
  EXPECT_TRUE(names_in(dir).empty());
}

TEST(StagedOutputs, AFailedRenameUndoesTheOnesDoneAndRestoresReplacedFiles) {
  const fs::path dir = fresh_dir("outputs_rollback");
  write_file_atomically((dir / "old.txt").string(), "kept");
  StagedOutputs out;
  out.stage((dir / "new.txt").string(), "new");
  out.stage((dir / "old.txt").string(), "replaced");
  out.stage((dir / "last.txt").string(), "last");
  // A folder appears where the last file goes: its rename fails after the first two.
  fs::create_directory(dir / "last.txt");
  expect_io("no output was changed", [&] { out.commit(); });
  out.discard();
  EXPECT_FALSE(fs::exists(dir / "new.txt"));
  EXPECT_EQ(read_file((dir / "old.txt").string()), "kept");
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"last.txt", "old.txt"}));
}

TEST(WriteThroughSymlinks, TheLinkStaysAndItsTargetIsReplaced) {
  const fs::path dir = fresh_dir("outputs_symlink");
  fs::create_directory(dir / "real");
  write_file_atomically((dir / "real" / "mesh.obj").string(), "old");
  fs::create_symlink("real/mesh.obj", dir / "link.obj");  // relative to the link's folder
  fs::create_symlink("link.obj", dir / "link2.obj");      // a chain
  EXPECT_EQ(write_target((dir / "link2.obj").string()), (dir / "real" / "mesh.obj").string());
  check_output_file((dir / "link2.obj").string());
  write_file_atomically((dir / "link2.obj").string(), "new");
  EXPECT_TRUE(fs::is_symlink(dir / "link.obj"));
  EXPECT_TRUE(fs::is_symlink(dir / "link2.obj"));
  EXPECT_EQ(read_file((dir / "real" / "mesh.obj").string()), "new");
  EXPECT_EQ(names_in(dir / "real"), std::vector<std::string>{"mesh.obj"});
}

TEST(WriteThroughSymlinks, ADanglingLinkCreatesItsTargetAndALoopIsRefused) {
  const fs::path dir = fresh_dir("outputs_dangling");
  fs::create_symlink("made.txt", dir / "link.txt");
  write_file_atomically((dir / "link.txt").string(), "made");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(read_file((dir / "made.txt").string()), "made");
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  expect_io("symbolic links", [&] { check_output_file((dir / "loop_a").string()); });
  fs::create_symlink("nowhere/x.txt", dir / "into_missing.txt");
  expect_io("does not exist", [&] { check_output_file((dir / "into_missing.txt").string()); });
}

}  // namespace
}  // namespace spheremorph

TEST(WriteFileAtomically, NamesNearTheLimitStillWrite) {
  const std::string name(250, 'n');
  const std::string path = (spheremorph::test::temp_dir() / name).string();
  spheremorph::write_file_atomically(path, "abc");
  EXPECT_EQ(std::filesystem::file_size(path), 3u);
}
