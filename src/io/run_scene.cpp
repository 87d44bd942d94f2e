// The frame loop behind `csmfrac run`. Simulation time (the world's steps)
// is measured apart from output time, so ms_per_frame is what a real-time
// user would pay per frame; file writing is reported separately.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/world.hpp"
#include "io/run_health.hpp"
#include "io/scene_errors.hpp"

namespace csmfrac {

namespace fs = std::filesystem;

TimingStats timingStats(std::vector<double> samples) {
  TimingStats s;
  if (samples.empty()) return s;
  double sum = 0.0;
  for (double x : samples) sum += x;
  s.mean = sum / double(samples.size());
  std::sort(samples.begin(), samples.end());
  s.max = samples.back();
  std::size_t k = std::size_t(std::ceil(0.95 * double(samples.size()))) - 1;
  s.p95 = samples[std::min(k, samples.size() - 1)];
  return s;
}

namespace {

// Removes frame files of an earlier run so the directory shows this run only.
void clearOldFrames(const fs::path& framesDir) {
  std::error_code ec;
  if (!fs::exists(framesDir, ec)) return;
  for (const auto& entry : fs::directory_iterator(framesDir, ec)) {
    std::string name = entry.path().filename().string();
    bool ours = (name.rfind("surface_", 0) == 0 || name.rfind("rest_surface_", 0) == 0 ||
                 name.rfind("tets_", 0) == 0);  // .obj, .glb, .vtu
    if (ours && entry.is_regular_file()) fs::remove(entry.path(), ec);
  }
}

}  // namespace

World makeSceneWorld(const Scene& scene, BuildReport* report, TriangleSurface* inputSurface) {
  std::vector<uint32_t> newIds;
  TriangleSurface local;
  TriangleSurface& surface = inputSurface ? *inputSurface : local;
  std::vector<uint32_t> objectStarts;
  RawTetMesh raw = loadSceneMesh(scene, &newIds, &surface, &objectStarts);
  const char* meshKey = scene.objects.empty() ? sceneMeshKey(scene) : "objects";
  TetMesh mesh =
      withSceneKey(scene, meshKey, [&] { return buildTetMesh(raw, scene.world.material.density, report); });
  WorldSettings settings = sceneWorldSettings(scene, newIds, objectStarts);
  if (!surface.texcoords.empty()) settings.fracture.seatOuterSurface = false;  // UVs are looked up on the sides
  // Each selection checked here, so its error names its handle's key (the
  // world makes the same selections again: one pass over the vertices each).
  std::vector<std::string> handleKeys(settings.handles.size());
  for (std::size_t h = 0; h < handleKeys.size(); ++h) handleKeys[h] = "handles." + std::to_string(h);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    for (std::size_t j = 0; j < scene.objects[i].handles.size(); ++j)
      handleKeys[scene.objects[i].handles[j]] = "objects." + std::to_string(i) + ".handles." + std::to_string(j);
  for (std::size_t h = 0; h < settings.handles.size(); ++h)
    withSceneKey(scene, handleKeys[h] + ".select", [&] { (void)selectHandleVertices(mesh, settings.handles[h]); });
  for (std::size_t c = 0; c < settings.colliders.size(); ++c)
    withSceneKey(scene, "colliders." + std::to_string(c),
                 [&] { checkCollider(mesh, settings.colliders[c], settings.objectMotions); });
  return withSceneKey(scene, meshKey, [&] { return World(std::move(mesh), settings); });
}

namespace {

// The files of one run. The folder is checked when the run is set up, and
// touched only when the first frame is done (start): an earlier run's
// results stay whole until this run has a frame to replace them with, and a
// run that fails before that leaves the folder as it was. Then the earlier
// results go (should this run fail half way, the folder holds its frames so
// far and no summary, never a mix of two runs), timings.csv is streamed to
// a temporary file and renamed at the end, frames are written as they come,
// the summary last, so its presence means the run finished (or stopped,
// marked "interrupted"). The temporary file goes on every exit path.
class RunFiles {
 public:
  RunFiles(const Scene& scene, const std::string& outDir)
      : m_scene(scene), m_outDir(outDir), m_framesDir(m_outDir / "frames"), m_csvPath(m_outDir / "timings.csv"),
        m_csvTmp(m_outDir / ("timings.csv.tmp" + std::to_string(::getpid()))) {
    requireWritableFolder(m_outDir.string());
    requireWritableFolder(m_framesDir.string());
  }
  ~RunFiles() {
    if (m_csv) std::fclose(m_csv);
    std::error_code ec;
    if (m_started && !m_renamed) fs::remove(m_csvTmp, ec);  // a failed run, or a failed finish()
  }
  RunFiles(const RunFiles&) = delete;
  RunFiles& operator=(const RunFiles&) = delete;

  // Clears the earlier run's results and opens timings.csv: once, when the
  // first frame is there to write.
  void start() {
    if (m_started) return;
    m_started = true;
    std::error_code ec;
    fs::create_directories(m_framesDir, ec);
    if (ec) throw Error(ErrorKind::Io, m_outDir.string() + ": cannot create output directory: " + ec.message());
    for (const char* name : {"summary.json", "timings.csv", "series.pvd"}) fs::remove(m_outDir / name, ec);
    clearOldFrames(m_framesDir);
    writeFileAtomic((m_outDir / "materials.mtl").string(), surfaceMtlText());
    m_csv = std::fopen(m_csvTmp.c_str(), "w");
    if (!m_csv) throw Error(ErrorKind::Io, m_csvPath.string() + ": cannot open for writing");
    std::fprintf(m_csv, "frame,time_s,frame_ms");
    for (const char* name : World::stageNames()) std::fprintf(m_csv, ",%s_ms", name);
    for (const char* name : World::fracturePartNames()) std::fprintf(m_csv, ",fracture_%s_ms", name);
    std::fprintf(m_csv, ",fracture_events,pieces\n");
  }

  void setTexcoords(TexcoordSource texcoords) { m_texcoords.emplace(std::move(texcoords)); }

  // The frame's surfaces and tets, as the scene's output settings ask.
  void writeFrame(const World& world, int frame) {
    start();
    const Scene& scene = m_scene;
    const BoundarySurface& surface = world.surface();
    const std::string comment = "csmfrac " + scene.name + " frame " + std::to_string(frame);
    // UVs come from rest positions: the same until a cut or compaction.
    const bool withUv = m_texcoords && scene.output.uv && (scene.output.surfaceObj || scene.output.glb);
    if (withUv && (m_uv.empty() || world.topologyVersion() != m_uvVersion)) {
      m_texcoords->assign(surface, world.restPositions(), m_uv);
      m_uvVersion = world.topologyVersion();
    }
    if (scene.output.surfaceObj)
      writeFileAtomic((m_framesDir / frameFileName("surface", frame, "obj")).string(),
                      surfaceObjText(surface, world.positions(), "../materials.mtl", comment, true, m_uv));
    if (scene.output.restObj)
      writeFileAtomic((m_framesDir / frameFileName("rest_surface", frame, "obj")).string(),
                      surfaceObjText(surface, world.restPositions(), "../materials.mtl", comment + " (rest)", false));
    if (scene.output.glb)
      writeFileAtomic((m_framesDir / frameFileName("surface", frame, "glb")).string(),
                      surfaceGlb(surface, world.positions(), comment, m_uv));
    if (scene.output.vtu) {
      const std::string name = frameFileName("tets", frame, "vtu");
      writeFileAtomic((m_framesDir / name).string(), tetsVtuText(world.mesh(), world.positions(), world.velocities(),
                                                                  world.tetPieceIds(), scene.output.format));
      m_pvdEntries.emplace_back(world.time(), "frames/" + name);
    }
  }

  void writeTimingRow(const World& world, int frame, double ms) {
    start();
    std::fprintf(m_csv, "%d,%.6f,%.6f", frame, world.time(), ms);
    for (double stage : world.lastFrameProfile().stageMs) std::fprintf(m_csv, ",%.6f", stage);
    for (double part : world.lastFrameProfile().fractureMs) std::fprintf(m_csv, ",%.6f", part);
    std::fprintf(m_csv, ",%llu,%u\n", static_cast<unsigned long long>(world.fractureEvents()), world.pieceCount());
  }

  void finish(const RunSummary& summary) {
    start();
    const bool csvOk = std::fclose(m_csv) == 0;
    m_csv = nullptr;
    if (!csvOk) throw Error(ErrorKind::Io, m_csvPath.string() + ": write failed (disk full?)");
    std::error_code ec;
    fs::rename(m_csvTmp, m_csvPath, ec);
    if (ec) throw Error(ErrorKind::Io, m_csvPath.string() + ": cannot replace file: " + ec.message());
    m_renamed = true;
    if (m_scene.output.vtu) writeFileAtomic((m_outDir / "series.pvd").string(), pvdText(m_pvdEntries));
    writeFileAtomic((m_outDir / "summary.json").string(), summaryJsonText(summary));
  }

 private:
  const Scene& m_scene;
  const fs::path m_outDir, m_framesDir, m_csvPath, m_csvTmp;
  std::FILE* m_csv = nullptr;
  bool m_started = false;
  bool m_renamed = false;  // timings.csv is in place: its temporary name is gone
  std::vector<std::pair<double, std::string>> m_pvdEntries;
  std::optional<TexcoordSource> m_texcoords;
  std::vector<TexCoord> m_uv;  // 3 per surface triangle, for World::topologyVersion() m_uvVersion
  uint64_t m_uvVersion = 0;
};

// Per-frame timing samples of a run, summarized at the end.
struct RunTimings {
  std::vector<float> frameMs;
  std::vector<std::vector<float>> stageMs{World::stageNames().size()};
  std::vector<std::vector<float>> partMs{World::fracturePartNames().size()};
  double beforeFractureSum = 0.0;
  int beforeFractureFrames = 0;

  void add(const World& world, double ms) {
    frameMs.push_back(float(ms));
    const StepProfile& profile = world.lastFrameProfile();
    for (std::size_t i = 0; i < stageMs.size(); ++i) stageMs[i].push_back(float(profile.stageMs[i]));
    for (std::size_t i = 0; i < partMs.size(); ++i) partMs[i].push_back(float(profile.fractureMs[i]));
    if (world.fractureEvents() == 0) {
      beforeFractureSum += ms;
      ++beforeFractureFrames;
    }
  }

  void into(RunSummary& summary) const {
    auto stats = [](const std::vector<float>& v) { return timingStats({v.begin(), v.end()}); };
    summary.msPerFrame = stats(frameMs);
    summary.msPerFrameBeforeFirstFracture = beforeFractureFrames > 0 ? beforeFractureSum / beforeFractureFrames : 0.0;
    for (std::size_t i = 0; i < stageMs.size(); ++i) summary.stages.emplace_back(World::stageNames()[i], stats(stageMs[i]));
    for (std::size_t i = 0; i < partMs.size(); ++i)
      summary.fractureParts.emplace_back(World::fracturePartNames()[i], stats(partMs[i]));
  }
};

// The summary's figures of the world as the run left it.
void summarizeWorld(const World& world, RunSummary& summary) {
  const TetMesh& mesh = world.mesh();
  summary.steps = world.stepCount();
  summary.vertices = mesh.validVertexCount();
  summary.tets = mesh.validTetCount();
  summary.clusters = world.validClusterCount();
  summary.pieces = world.pieceCount();
  summary.pieceHistory.assign(world.pieceHistory().begin(), world.pieceHistory().end());
  summary.finalPieces = world.pieces();
  for (const PieceInfo& piece : summary.finalPieces) summary.pieceRestVolumes.push_back(piece.restVolume);
  std::sort(summary.pieceRestVolumes.rbegin(), summary.pieceRestVolumes.rend());
  summary.fractureEvents = world.fractureEvents();
  summary.events = world.fractureLog();
  summary.compactions = world.compactions();
  summary.contactIterations = world.contactIterations();
  summary.substeps = world.settings().solver.substeps;
  summary.stateHash = world.stateHash();
  summary.backend = world.backendReport();
  summary.restVolumeFinal = totalRestVolume(mesh);
  summary.massFinal = totalMass(mesh);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    if (mesh.vertexValid[v]) summary.maxSpeed = std::max(summary.maxSpeed, norm(world.velocities()[v].cast<double>()));
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RunSummary runScene(const Scene& scene, const RunOptions& options) {
  // Everything that can fail on bad input happens before the first write,
  // the output folder's check first (it is quick; a mesh can take minutes).
  RunSummary summary;
  summary.outputDir = options.outDir.empty() ? scene.output.dir : options.outDir;
  std::optional<RunFiles> files;
  if (options.writeFiles) files.emplace(scene, summary.outputDir);
  BuildReport report;
  TriangleSurface input;
  World world = makeSceneWorld(scene, &report, &input);
  if (files) files->setTexcoords(TexcoordSource(world.restPositions(), input));
  if (interruptRequested()) throw Error(ErrorKind::Interrupted, scene.path + ": interrupted before the first frame");

  summary.reorientedTets = report.reorientedTets;
  summary.scene = scene.name;
  summary.frames = scene.frames;
  summary.restVolumeInitial = totalRestVolume(world.mesh());
  summary.tetsInitial = world.mesh().validTetCount();
  summary.massInitial = totalMass(world.mesh());

  if (options.onWarning)
    for (const std::string& warning : firstStepWarnings(scene, world)) options.onWarning(warning);
  RunTimings timings;
  HealthWatch health(world);
  if (options.onWorld) {
    const auto w0 = std::chrono::steady_clock::now();
    options.onWorld(world, 0);
    summary.outputSeconds += secondsSince(w0);
  }
  for (int frame = 1; frame <= scene.frames; ++frame) {
    const auto t0 = std::chrono::steady_clock::now();
    withSceneKey(scene, "solver", [&] { world.stepFrame(); });  // "simulation diverged at step N" names the scene
    const double ms = secondsSince(t0) * 1000.0;
    timings.add(world, ms);
    // Read once: the frame a run stops at is written, as a last frame is.
    const bool stop = interruptRequested() && frame < scene.frames;

    const auto w0 = std::chrono::steady_clock::now();
    if (files && (frame % scene.output.every == 0 || frame == scene.frames || stop)) {
      files->writeFrame(world, frame);
      ++summary.framesWritten;
    }
    if (files) files->writeTimingRow(world, frame, ms);
    if (health.check(world, frame) && options.onWarning) options.onWarning(health.warning());
    if (options.onWorld) options.onWorld(world, frame);
    summary.outputSeconds += secondsSince(w0);
    if (options.onFrame) options.onFrame(frame, scene.frames);
    if (stop) {  // with a summary of what was done
      summary.interrupted = true;
      summary.frames = frame;
      break;
    }
  }
  summarizeWorld(world, summary);
  summary.health = measureHealth(world, health);
  timings.into(summary);
  if (files) files->finish(summary);
  return summary;
}
}  // namespace csmfrac
