// Hostile input, bounded (the hostile-input issue, part 1): TetGen switches
// are checked before TetGen starts, a volume bound that means too many tets
// is refused, TetGen runs under a time and a memory budget and dies with its
// parent, the readers take only regular files of bounded size, and every
// error message is one clean line whatever it quotes.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "csmfrac/export.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/scene.hpp"
#include "io/io_test_support.hpp"
#include "io/text_lines.hpp"
#include "mesh/tetgen_checks.hpp"

namespace csmfrac {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using test::errorMessage;
using test::freshTempDir;
using test::writeFile;

TriangleSurface unitCube() { return test::cubeSurface({0, 0, 0}, "cube.obj"); }

TEST(TetGenSwitches, AcceptedOnesGiveTheirBounds) {
  TetGenSwitchInfo info;
  EXPECT_EQ(checkTetGenSwitches("pq1.414a0.01", &info), "");
  EXPECT_TRUE(info.plc);
  EXPECT_DOUBLE_EQ(info.radiusEdge, 1.414);
  EXPECT_DOUBLE_EQ(info.maxVolume, 0.01);
  EXPECT_EQ(checkTetGenSwitches("pq", &info), "");
  EXPECT_DOUBLE_EQ(info.radiusEdge, 2.0);  // TetGen's default
  EXPECT_EQ(checkTetGenSwitches("pq1.2/10YMT1e-8O2/7S100CzQV"), "");
  EXPECT_EQ(checkTetGenSwitches("pa1e-3q", &info), "");
  EXPECT_DOUBLE_EQ(info.maxVolume, 1e-3);
  EXPECT_EQ(checkTetGenSwitches("pq/10"), "");
}

// A number is read as TetGen 1.5 reads it, not as strtod would: q and its
// angle take digits and '.', a and T also 'e', '+' and '-' (lowercase),
// O one digit and S plain digits. Read otherwise, "pq.5e1" passed as a
// ratio of 5 while TetGen took 0.5 and ran until killed.
TEST(TetGenSwitches, NumbersAreReadAsTetGenReadsThem) {
  const std::pair<const char*, const char*> cases[] = {
      {"pq.5e1", "'q' at position 2: radius-edge ratio .5 is below 1"},
      {"pq1.4/90e-1", "minimum dihedral angle 90 is outside 0 to 20 degrees"},
      {"pa0.00000001E8", "'E' at position 13 is not a TetGen switch"},
      {"pT1E-8", "'T' at position 2: needs a tolerance between 0 and 1"},
      {"pO10", "optimization level and mask are one digit each"},
      {"pO2/8", "needs an optimization mask from 0 to 7"},
      {"pS1e3", "needs a whole number of Steiner points"},
      {"pS09", "the number of Steiner points has a leading 0"},  // octal to TetGen: 0
      {"pYY", "'Y' at position 3: given twice"},
      {"pj", "'j' at position 2 is not a TetGen switch"},
  };
  for (const auto& [switches, message] : cases) EXPECT_THAT(checkTetGenSwitches(switches), HasSubstr(message)) << switches;
  // TetGen copies the switches and each number into 1024-byte buffers.
  EXPECT_THAT(checkTetGenSwitches("pq1." + std::string(40, '0')), HasSubstr("is not a number"));
  EXPECT_THAT(checkTetGenSwitches("p" + std::string(300, 'Q')), HasSubstr("longer than 256 characters"));
}

// Each refusal names the letter, its position and the rule. TetGen itself
// ignored unknown letters and took any number: "pq1.414a-1zzz9999" ran.
TEST(TetGenSwitches, RefusalsNameTheLetterAndTheRule) {
  const std::pair<const char*, const char*> cases[] = {
      {"pq1.414a-1zzz9999", "'a' at position 8: volume bound \"-1\" is not a positive number"},
      {"pqa", "'a' at position 3: needs a volume bound"},
      {"q1.414", "needs 'p'"},
      {"pq0.5", "'q' at position 2: radius-edge ratio 0.5 is below 1"},
      {"pq1.4/30", "minimum dihedral angle 30 is outside 0 to 20 degrees"},
      {"pq1.4x", "'x' at position 6 is not a TetGen switch csmfrac supports (supported: p, q"},
      {"pzz", "'z' at position 3: given twice"},
      {"-pq", "'-' at position 1: give the switches without a leading -"},
      {"pT", "'T' at position 2: needs a tolerance between 0 and 1"},
      {"pS-1", "'S' at position 2: needs a whole number of Steiner points"},
      {"pY2", "'Y' at position 2 takes no number"},
      {"p\x1b[2J", "byte at position 2 is not a TetGen switch"},
  };
  for (const auto& [switches, message] : cases) EXPECT_THAT(checkTetGenSwitches(switches), HasSubstr(message)) << switches;
}

TEST(TetGenSwitches, BadSwitchesAreRefusedBeforeTetGenNamingTheSource) {
  EXPECT_THAT(errorMessage([] { tetrahedralize(unitCube(), "pq1.414a-1zzz9999"); }),
              HasSubstr("cube.obj: TetGen switches \"pq1.414a-1zzz9999\": 'a' at position 8"));
  // The switches are echoed with control bytes escaped: one clean line.
  const std::string message = errorMessage([] { tetrahedralize(unitCube(), "p\n\x1b[2J"); });
  EXPECT_THAT(message, HasSubstr("TetGen switches \"p\\x0a\\x1b[2J\": byte at position 2"));
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(message.find('\x1b'), std::string::npos);
}

// `mesh tetrahedralize cube.obj --switches pqa1e-9` ran without bound: a
// unit cube in tets of at most 1e-9 is at least 1e9 tets.
TEST(TetGenBudget, AVolumeBoundThatMeansTooManyTetsIsRefusedAtOnce) {
  TetGenLimits limits;  // a backstop, should the refusal ever fail
  limits.seconds = 20;
  limits.memoryMb = 1000;
  const std::string message = errorMessage([&] { tetrahedralize(unitCube(), "pqa1e-9", limits); });
  EXPECT_THAT(message, AllOf(HasSubstr("cube.obj: TetGen switches \"pqa1e-9\""),
                             HasSubstr("means at least 1e+09 tets, over the limit of 16777216; use a larger bound")));
  // The box generator's face rings run either way round (TetGen does not
  // mind); centred on the origin their signed volumes cancelled to 0 and
  // the box slipped past the check. Wherever it lies, its volume is 2.
  for (const Vec3d origin : {Vec3d{0, 0, 0}, Vec3d{-0.5, -1, -0.5}, Vec3d{3, -7, 2}}) {
    const std::string box = errorMessage([&] { makeTetGenBox(origin, {1, 2, 1}, "pq1.414a1e-12", limits); });
    EXPECT_THAT(box, HasSubstr("on a volume of 2 means at least 2e+12 tets")) << box;
  }
}

// A bound under the limit that still takes long: killed at its budget,
// with an error naming the budget's key.
TEST(TetGenBudget, TetGenIsStoppedAtItsTimeBudget) {
  TetGenLimits limits;
  limits.seconds = 0.5;
  limits.memoryMb = 2000;  // a backstop
  const std::string message = errorMessage([&] { tetrahedralize(unitCube(), "pq1.414a2e-7", limits); });
  EXPECT_THAT(message, HasSubstr("it ran past its budget of 0.5 s (mesh.tetgen_seconds)"));
}

TEST(TetGenBudget, TetGenIsStoppedAtItsMemoryBudget) {
  TetGenLimits limits;
  limits.memoryMb = 300;
  limits.seconds = 60;  // a backstop
  limits.memoryName = "--tetgen-memory-mb";
  const std::string message = errorMessage([&] { tetrahedralize(unitCube(), "pq1.414a1e-6", limits); });
  EXPECT_THAT(message, HasSubstr("out of memory: its budget is 300 MB (--tetgen-memory-mb)"));
}

// Number of running processes whose command line holds `marker`.
int processesWith(const std::string& marker) {
  int count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (line.find(marker) != std::string::npos) ++count;
  }
  return count;
}

// A csmfrac killed while TetGen runs leaves no TetGen behind (it lived on
// as an orphan using about 1 GB).
TEST(TetGenBudget, TetGenDiesWithItsParent) {
  const fs::path dir = freshTempDir("tetgen_orphan");
  const std::string surface = writeFile(dir, "cube.obj",
                                        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                                        "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  const std::string out = (dir / ("orphan_marker_" + std::to_string(::getpid()) + ".node")).string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devNull = ::open("/dev/null", O_WRONLY);
    ::dup2(devNull, STDOUT_FILENO);
    ::dup2(devNull, STDERR_FILENO);
    ::execl(CSMFRAC_CLI_PATH, CSMFRAC_CLI_PATH, "mesh", "tetrahedralize", surface.c_str(), "-o", out.c_str(),
            "--switches", "pq1.414a2e-7", "--tetgen-seconds", "10", "--tetgen-memory-mb", "1000",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until TetGen's process is there: the parent and its fork.
  int seen = 0;
  for (int i = 0; i < 100 && seen < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    seen = processesWith(out);
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_EQ(seen, 2) << "TetGen's child process never started";
  int left = 1;
  for (int i = 0; i < 40 && left > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    left = processesWith(out);
  }
  EXPECT_EQ(left, 0) << "TetGen outlived csmfrac";
}

// A directory, a FIFO (it would block forever), a device (it never ends)
// and a file over the size limit are refused with one line each.
TEST(BoundedReaders, OnlyRegularFilesOfBoundedSizeAreRead) {
  const fs::path dir = freshTempDir("bounded_readers");
  fs::create_directory(dir / "folder.obj");
  ASSERT_EQ(::mkfifo((dir / "pipe.node").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", dir / "zero.obj");
  const std::string big = writeFile(dir, "big.obj", std::string(2048, '#'));
  EXPECT_THAT(errorMessage([&] { readSurface((dir / "folder.obj").string()); }),
              HasSubstr("folder.obj: cannot read file: it is a directory"));
  EXPECT_THAT(errorMessage([&] { readTetGen((dir / "pipe.node").string()); }),
              HasSubstr("pipe.node: cannot read file: it is a FIFO, not a regular file"));
  EXPECT_THAT(errorMessage([&] { readSurface((dir / "zero.obj").string()); }),
              HasSubstr("zero.obj: cannot read file: it is a character device, not a regular file"));
  EXPECT_THAT(errorMessage([&] { io::readFileBytes(big, "file", 1024); }),
              HasSubstr("big.obj: cannot read file: it is 2048 bytes, over the limit of 1024 bytes"));
  EXPECT_EQ(io::readFileBytes(big, "file", 4096).size(), 2048u);
  EXPECT_THAT(errorMessage([&] { loadScene((dir / "pipe.node").string()); }),
              HasSubstr("pipe.node: cannot read the scene file: it is a FIFO, not a regular file"));
}

// The scene names the key of a bad switch or budget.
TEST(BoundedReaders, SceneKeysOfTetGenAreChecked) {
  const auto sceneError = [](const std::string& mesh) {
    return errorMessage([&] { parseScene("{\"mesh\": " + mesh + "}", "s.json", "."); });
  };
  EXPECT_THAT(sceneError(R"({"generator": "tetgen_box", "switches": "pq1.414a-1"})"),
              AllOf(HasSubstr("mesh.switches"), HasSubstr("'a' at position 8: volume bound \"-1\"")));
  EXPECT_THAT(sceneError(R"({"file": "cube.obj", "tetgen_seconds": 0})"), HasSubstr("mesh.tetgen_seconds"));
  EXPECT_THAT(sceneError(R"({"file": "cube.node", "tetgen_memory_mb": 100})"),
              AllOf(HasSubstr("mesh.tetgen_memory_mb"), HasSubstr("only used when \"file\" is a surface")));
  EXPECT_THAT(sceneError(R"({"generator": "grid_box", "tetgen_seconds": 5})"), HasSubstr("mesh.tetgen_seconds"));
  const Scene scene = parseScene(R"({"mesh": {"generator": "tetgen_box", "tetgen_seconds": 5, "tetgen_memory_mb": 256}})",
                                 "s.json", ".");
  EXPECT_DOUBLE_EQ(scene.mesh.tetgen.seconds, 5.0);
  EXPECT_DOUBLE_EQ(scene.mesh.tetgen.memoryMb, 256.0);
  EXPECT_THAT(sceneError(R"({"generator": "tetgen_box", "tetgen_memory_mb": 64})"),
              AllOf(HasSubstr("mesh.tetgen_memory_mb"), HasSubstr("[128, inf)")));
}

// Newlines, escape sequences and NUL bytes from a file, a scene string or an
// argument are escaped in every message: before, a newline in a JSON key
// made the error two lines, ESC reached the terminal raw, and \u0000 cut
// the message short.
TEST(OneLineMessages, ErrorsEscapeControlBytes) {
  const std::string raw = std::string("a\nb\r\t\x1b[2J") + std::string(1, '\0') + "c\x7f";
  EXPECT_STREQ(Error(ErrorKind::Parse, raw).what(), "a\\nb\\r\\t\\x1b[2J\\x00c\\x7f");
  EXPECT_EQ(oneLine("caf\xc3\xa9 \xe2\x82\xac ok"), "caf\xc3\xa9 \xe2\x82\xac ok");  // UTF-8 is kept
  EXPECT_EQ(oneLine("a\xc2\x9b" "31m"), "a\\xc2\\x9b31m");  // a C1 control (CSI) is not
  const std::string newline = errorMessage([] { parseScene("{\"bad\\nkey\": 1}", "s.json", "."); });
  EXPECT_THAT(newline, HasSubstr("s.json: unknown key \"bad\\nkey\""));
  EXPECT_EQ(newline.find('\n'), std::string::npos);
  const std::string nul = errorMessage([] { parseScene("{\"x\\u001b[31m\\u0000tail\": 1}", "s.json", "."); });
  EXPECT_THAT(nul, HasSubstr("unknown key \"x\\x1b[31m\\x00tail\" (allowed here:"));
}

// Garbage that was read with exit 0, or misreported.
TEST(StrictReaders, GarbageIsRefusedNamingTheLine) {
  const fs::path dir = freshTempDir("strict_readers");
  const std::string tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  EXPECT_THAT(errorMessage([&] { readSurface(writeFile(dir, "big_index.obj", tet + "f 1 2 4294967296\n")); }),
              HasSubstr("vertex index 4294967296 out of range"));  // was "vertex index 0"
  EXPECT_THAT(errorMessage([&] {
                readSurface(writeFile(dir, "v9.ply", "ply\nformat ascii 9.9\nelement vertex 0\nend_header\n"));
              }),
              HasSubstr("v9.ply:2: unsupported PLY version '9.9' (only 1.0 exists)"));
  const std::string loop = "outer loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
  EXPECT_THAT(errorMessage([&] {
                readSurface(writeFile(dir, "facet.stl", "solid x\nfacet normal 0 0 1 junk\n" + loop));
              }),
              HasSubstr("facet.stl:2: expected \"facet normal <nx> <ny> <nz>\""));
  EXPECT_THAT(errorMessage([&] {
                readSurface(writeFile(dir, "outer.stl", "solid x\nfacet normal 0 0 1\nouter loop junk\n" + loop.substr(11)));
              }),
              HasSubstr("outer.stl:3: expected \"outer loop\""));
  // Exporters write the normal in many spellings (NaN too); it is not read.
  const std::string tri = "solid x\nfacet normal -1.#IND00e+000 0.0D+00 nan\n" + loop;
  EXPECT_EQ(readSurface(writeFile(dir, "nan_normal.stl", tri)).triangles.size(), 1u);
  writeFile(dir, "t.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
  writeFile(dir, "t.ele", "1 4 0\n7 0 1 2 3\n");
  EXPECT_THAT(errorMessage([&] { readTetGen((dir / "t.node").string()); }),
              HasSubstr("t.ele:2: tetrahedron index 7, expected 0 (tets are numbered in order from 0)"));
  const std::string gmsh = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n-2 1 0 4\n1\n2\n3\n4\n"
                           "0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n";
  EXPECT_THAT(errorMessage([&] { readGmsh(writeFile(dir, "dim.msh", gmsh)); }),
              HasSubstr("dim.msh:6: entity dimension -2 is not 0, 1, 2 or 3"));  // was "expected 18446744073709551614 values"
}

// `mesh tetrahedralize -o X.node` with X.node a directory wrote X.ele and
// then failed: both targets are checked before either is written.
TEST(StrictReaders, AWriteThatMustFailWritesNothing) {
  const fs::path dir = freshTempDir("write_nothing");
  fs::create_directory(dir / "x.node");
  const TetMesh mesh = buildTetMesh(tetrahedralize(unitCube(), "pq1.414a0.1"));
  EXPECT_THAT(errorMessage([&] { writeTetGen(mesh, (dir / "x.node").string()); }),
              HasSubstr("x.node: cannot write: it exists and is not a regular file"));
  EXPECT_FALSE(fs::exists(dir / "x.ele"));
}

// `bench --json DIR` failed only after every benchmark had run: an output
// that cannot be written is refused before the work (requireWritableFile).
TEST(StrictReaders, AnOutputThatCannotBeWrittenIsRefusedFirst) {
  const fs::path dir = freshTempDir("writable");
  EXPECT_THAT(errorMessage([&] { requireWritableFile(dir.string()); }),
              HasSubstr(": cannot write: it exists and is not a regular file"));
  EXPECT_THAT(errorMessage([&] { requireWritableFile((dir / "missing" / "r.json").string()); }),
              HasSubstr("r.json: cannot write: its folder " + (dir / "missing").string() + " does not exist"));
  requireWritableFile((dir / "r.json").string());  // a new file in a folder that exists: fine
  EXPECT_FALSE(fs::exists(dir / "r.json"));         // and nothing is written
}

}  // namespace
}  // namespace csmfrac
