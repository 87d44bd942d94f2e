// The bridge to the TetGen library (H. Si, "TetGen, a Delaunay-based quality
// tetrahedral mesh generator", ACM TOMS 41(2), 2015).
//
// Why TetGen runs in a child process: TetGen 1.5.0 reports failure by
// throwing an int from terminatetetgen(), which first frees the mesh's memory
// pools; the tetgenmesh destructor frees them again while that exception
// unwinds, so catching the int crashes with a double free instead of
// returning an error. The child calls TetGen on a thread with no exception
// handler above it, so an uncaught throw goes straight to the terminate
// handler, without unwinding; the handler sends the code back through a pipe
// and exits. On success the child sends the mesh. Any other crash inside
// TetGen likewise ends only the child, and the caller gets a csmfrac::Error.
// The child's stdout and stderr go to /dev/null: TetGen prints some failures
// ("Exception: All vertices are coplanar", failed asserts) even with "Q",
// and the user should see only the one-line error. Flat input, which trips
// such an assert in TetGen's predicates, is refused before forking.
#include "mesh/tetgen_bridge.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include <tetgen.h>

#include "csmfrac/error.hpp"
#include "mesh/tetgen_checks.hpp"

namespace csmfrac {
namespace {

// TetGen's failure codes (see terminatetetgen() in tetgen.h), worded for a
// user rather than a developer.
std::string describeTetGenFailure(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error in TetGen";
    case 3: return "the surface intersects itself";
    case 4: return "an input feature is too small for TetGen's tolerance";
    case 5: return "two input facets are too close to each other";
    case 10: return "invalid input (bad switches, or a surface that is not a closed polyhedron)";
    default: return "unknown failure";
  }
}

[[noreturn]] void failMesh(const std::string& source, const std::string& message) {
  throw Error(ErrorKind::Mesh, locate(source, 0, message));
}

// What the child sends first; the arrays follow on success.
struct ResultHeader {
  enum Status : int32_t { kOk = 0, kThrewInt = 1, kFailed = 2 };
  int32_t status = kFailed;
  int32_t code = 0;
  uint64_t pointCount = 0;
  uint64_t tetCount = 0;
};

// Set in the child only, before TetGen runs, for the terminate handler.
int g_childResultFd = -1;

bool writeAll(int fd, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd, bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

[[noreturn]] void childExit(int32_t status, int32_t code) {
  ResultHeader header;
  header.status = status;
  header.code = code;
  writeAll(g_childResultFd, &header, sizeof header);
  std::fflush(stdout);  // whatever TetGen printed, not the parent's buffer
  ::_exit(status == ResultHeader::kOk ? 0 : 1);
}

void onChildTerminate() {
  if (std::exception_ptr thrown = std::current_exception()) {
    try {
      std::rethrow_exception(thrown);
    } catch (int code) {
      childExit(ResultHeader::kThrewInt, code);
    } catch (const std::bad_alloc&) {
      childExit(ResultHeader::kThrewInt, 1);  // TetGen's own code for out of memory
    } catch (...) {
    }
  }
  childExit(ResultHeader::kFailed, 0);
}

struct TetGenCall {
  tetgenio* in;
  tetgenio* out;
  char* switches;
};

// Deliberately not noexcept and without any try block: see the file comment.
void* runTetGen(void* arg) {
  auto* call = static_cast<TetGenCall*>(arg);
  tetrahedralize(call->switches, call->in, call->out);
  return nullptr;
}

[[noreturn]] void childMain(int fd, tetgenio& in, char* switches) {
  g_childResultFd = fd;
  std::set_terminate(onChildTerminate);
  tetgenio out;
  TetGenCall call{&in, &out, switches};
  pthread_attr_t attributes;
  pthread_attr_init(&attributes);
  pthread_attr_setstacksize(&attributes, std::size_t{64} << 20);  // TetGen recurses in places
  pthread_t thread;
  // Under the memory budget, no room for the thread's stack is running out of memory.
  if (pthread_create(&thread, &attributes, runTetGen, &call) != 0) childExit(ResultHeader::kThrewInt, 1);
  pthread_join(thread, nullptr);

  ResultHeader header;
  header.status = ResultHeader::kOk;
  header.pointCount = out.numberofpoints > 0 ? static_cast<uint64_t>(out.numberofpoints) : 0;
  header.tetCount = out.numberoftetrahedra > 0 ? static_cast<uint64_t>(out.numberoftetrahedra) : 0;
  std::vector<uint32_t> tets(4 * header.tetCount);
  const auto stride = static_cast<std::size_t>(out.numberofcorners);  // 10 with the o2 switch
  for (std::size_t t = 0; t < header.tetCount; ++t) {
    for (std::size_t k = 0; k < 4; ++k) {
      tets[4 * t + k] = static_cast<uint32_t>(out.tetrahedronlist[stride * t + k] - out.firstnumber);
    }
  }
  const bool sent = writeAll(fd, &header, sizeof header) &&
                    writeAll(fd, out.pointlist, 3 * header.pointCount * sizeof(REAL)) &&
                    writeAll(fd, tets.data(), tets.size() * sizeof(uint32_t));
  std::fflush(stdout);
  ::_exit(sent ? 0 : 1);
}

double monotonicSeconds() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

// The child's address space now, in bytes (it inherits the parent's), or 0.
double addressSpaceBytes() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm) return 0.0;
  unsigned long pages = 0;
  const int read = std::fscanf(statm, "%lu", &pages);
  std::fclose(statm);
  return read == 1 ? double(pages) * double(::sysconf(_SC_PAGE_SIZE)) : 0.0;
}

// The child's side of the budget: it dies with the parent (a killed csmfrac
// leaves no TetGen behind), and TetGen may add `memoryBytes` of address
// space to what the child already holds (the parent's, inherited).
void limitChild(pid_t parent, double memoryBytes) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);  // the parent died before the line above
  rlimit limit{};
  if (memoryBytes <= 0.0 || ::getrlimit(RLIMIT_AS, &limit) != 0) return;
  const double total = addressSpaceBytes() + memoryBytes;
  if (!(total < double(std::uint64_t{1} << 62))) return;  // no budget worth setting
  rlim_t cap = rlim_t(total);
  if (limit.rlim_max != RLIM_INFINITY && cap > limit.rlim_max) cap = limit.rlim_max;
  limit.rlim_cur = cap;
  ::setrlimit(RLIMIT_AS, &limit);
}

// Forks, runs TetGen in the child, and returns everything the child sent;
// `timedOut` when the child ran past `seconds` and was killed.
std::string runInChild(tetgenio& in, char* switches, const std::string& source, double seconds, double memoryBytes,
                       int& waitStatus, bool& timedOut) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) failMesh(source, std::string("cannot start TetGen: pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    failMesh(source, std::string("cannot start TetGen: fork: ") + std::strerror(error));
  }
  if (pid == 0) {
    limitChild(parent, memoryBytes);
    ::close(fds[0]);
    const int devNull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (devNull >= 0) {
      ::dup2(devNull, STDOUT_FILENO);
      ::dup2(devNull, STDERR_FILENO);
      ::close(devNull);
    }
    childMain(fds[1], in, switches);
  }
  ::close(fds[1]);
  std::string bytes;
  char buffer[1 << 16];
  const double deadline = monotonicSeconds() + seconds;
  timedOut = false;
  bool interrupted = false;
  while (true) {
    // A signal handler's request (the signal also ends poll with EINTR).
    if (interruptRequested()) {
      interrupted = true;
      ::kill(pid, SIGKILL);
      break;
    }
    const double left = deadline - monotonicSeconds();
    if (left <= 0.0) {
      timedOut = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd ready{fds[0], POLLIN, 0};
    const int waitMs = int(std::min(left * 1000.0 + 1.0, 1000.0 * 60.0));
    const int polled = ::poll(&ready, 1, waitMs);
    if (polled < 0 && errno == EINTR) continue;
    if (polled < 0) {  // cannot wait for it: stop it rather than block
      ::kill(pid, SIGKILL);
      break;
    }
    if (polled == 0) continue;  // the deadline is checked above
    const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fds[0]);
  waitStatus = 0;
  while (::waitpid(pid, &waitStatus, 0) < 0 && errno == EINTR) {
  }
  if (interrupted) throw Error(ErrorKind::Interrupted, source + ": TetGen stopped: interrupted");
  return bytes;
}

// Fills TetGen's input with the points and one polygon per facet.
// tetgenio frees its arrays with delete[] in its destructor, so they are
// allocated with new[] here and handed over.
void fillTetGenInput(tetgenio& in, const std::vector<Vec3d>& points, const std::vector<std::vector<uint32_t>>& facets,
                     const std::string& source) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(points.size());
  in.pointlist = new REAL[3 * points.size()];
  for (std::size_t i = 0; i < points.size(); ++i) {
    in.pointlist[3 * i] = points[i].x;
    in.pointlist[3 * i + 1] = points[i].y;
    in.pointlist[3 * i + 2] = points[i].z;
  }
  in.numberoffacets = static_cast<int>(facets.size());
  in.facetlist = new tetgenio::facet[facets.size()];
  for (std::size_t f = 0; f < facets.size(); ++f) tetgenio::init(&in.facetlist[f]);
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const std::vector<uint32_t>& corners = facets[f];
    if (corners.size() < 3) failMesh(source, "facet " + std::to_string(f) + " has fewer than 3 corners");
    tetgenio::facet& facet = in.facetlist[f];
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = static_cast<int>(corners.size());
    facet.polygonlist[0].vertexlist = new int[corners.size()];
    for (std::size_t k = 0; k < corners.size(); ++k) {
      if (corners[k] >= points.size()) {
        failMesh(source, "facet " + std::to_string(f) + " uses point " + std::to_string(corners[k]) +
                             " out of range (" + std::to_string(points.size()) + " points)");
      }
      facet.polygonlist[0].vertexlist[k] = static_cast<int>(corners[k]);
    }
  }
}

// The mesh from the child's bytes: its header checked, then points and
// tets, every tet made positive.
RawTetMesh unpackResult(const std::string& bytes, int waitStatus, const std::string& failed, const std::string& source) {
  ResultHeader header;
  if (bytes.size() < sizeof header) {
    if (WIFSIGNALED(waitStatus)) {
      failMesh(source, failed + "TetGen crashed (" + strsignal(WTERMSIG(waitStatus)) + ")");
    }
    failMesh(source, failed + "the TetGen process ended without a result");
  }
  std::memcpy(&header, bytes.data(), sizeof header);
  if (header.status == ResultHeader::kThrewInt) {
    failMesh(source, failed + describeTetGenFailure(header.code) + " (TetGen code " + std::to_string(header.code) + ")");
  }
  if (header.status != ResultHeader::kOk) failMesh(source, failed + "TetGen stopped abnormally");
  const std::size_t pointBytes = 3 * header.pointCount * sizeof(double);
  const std::size_t tetBytes = 4 * header.tetCount * sizeof(uint32_t);
  if (bytes.size() != sizeof header + pointBytes + tetBytes) {
    failMesh(source, failed + "incomplete result from the TetGen process");
  }
  if (header.tetCount == 0) failMesh(source, failed + "no tetrahedra produced");

  RawTetMesh raw;
  raw.source = source;
  raw.points.resize(header.pointCount);
  const char* cursor = bytes.data() + sizeof header;
  for (Vec3d& p : raw.points) {
    std::memcpy(&p.x, cursor, sizeof(double));
    std::memcpy(&p.y, cursor + sizeof(double), sizeof(double));
    std::memcpy(&p.z, cursor + 2 * sizeof(double), sizeof(double));
    cursor += 3 * sizeof(double);
  }
  raw.tets.resize(header.tetCount);
  std::memcpy(raw.tets.data(), cursor, tetBytes);
  raw.tetLine.assign(raw.tets.size(), 0);
  for (Tet& tet : raw.tets) {
    for (uint32_t v : tet) {
      if (v >= raw.points.size()) failMesh(source, failed + "TetGen returned an out-of-range vertex index");
    }
    // TetGen 1.5 already emits tets positive in the kTetFaces convention;
    // the check is cheap and keeps that a guarantee of this function rather
    // than an accident of one TetGen version.
    if (signedTetVolume(raw.points[tet[0]], raw.points[tet[1]], raw.points[tet[2]], raw.points[tet[3]]) < 0.0) {
      std::swap(tet[2], tet[3]);
    }
  }
  return raw;
}

}  // namespace

RawTetMesh tetrahedralizePolygons(const std::vector<Vec3d>& points,
                                  const std::vector<std::vector<uint32_t>>& facets, const std::string& switches,
                                  const std::string& source, const TetGenLimits& limits) {
  if (points.empty() || facets.empty()) failMesh(source, "nothing to tetrahedralize: no points or no facets");
  if (points.size() > static_cast<std::size_t>(INT_MAX) || facets.size() > static_cast<std::size_t>(INT_MAX)) {
    failMesh(source, "too many points or facets for TetGen");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!isFinite(points[i])) failMesh(source, "point " + std::to_string(i) + " has a non-finite coordinate");
  }
  TetGenSwitchInfo info;
  if (const std::string why = checkTetGenSwitches(switches, &info); !why.empty())
    failMesh(source, "TetGen switches \"" + printableSwitches(switches) + "\": " + why);
  requireVolume(points, source);
  tetgenio in;
  fillTetGenInput(in, points, facets, source);  // checks every facet's indices
  requireClosedSurface(facets, source);
  refuseHugeMesh(points, facets, info, switches, source);
  if (!(limits.seconds > 0.0) || !std::isfinite(limits.seconds))
    failMesh(source, limits.secondsName + " must be a positive number of seconds");

  // Quiet, because TetGen otherwise prints its progress report to stdout.
  std::string allSwitches = switches;
  if (allSwitches.find('Q') == std::string::npos) allSwitches += 'Q';
  std::vector<char> commandLine(allSwitches.begin(), allSwitches.end());
  commandLine.push_back('\0');

  const double memoryBytes = limits.memoryMb > 0.0 ? limits.memoryMb * 1048576.0 : defaultTetGenMemoryBytes();
  int waitStatus = 0;
  bool timedOut = false;
  const std::string bytes = runInChild(in, commandLine.data(), source, limits.seconds, memoryBytes, waitStatus, timedOut);
  const std::string failed = "TetGen failed with switches \"" + allSwitches + "\": ";
  if (timedOut) {
    char text[160];
    std::snprintf(text, sizeof text, "it ran past its budget of %g s (%s); a larger volume bound (a) makes fewer tets",
                  limits.seconds, limits.secondsName.c_str());
    failMesh(source, failed + text);
  }
  ResultHeader header;
  if (bytes.size() >= sizeof header) std::memcpy(&header, bytes.data(), sizeof header);
  if (header.status == ResultHeader::kThrewInt && header.code == 1) {
    char text[200];
    std::snprintf(text, sizeof text, "out of memory: its budget is %.0f MB (%s)", memoryBytes / 1048576.0,
                  limits.memoryName.c_str());
    failMesh(source, failed + text);
  }
  return unpackResult(bytes, waitStatus, failed, source);
}

}  // namespace csmfrac
