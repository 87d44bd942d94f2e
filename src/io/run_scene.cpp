// The frame loop behind `csmfrac run`. Simulation time (the world's steps)
// is measured apart from output time, so ms_per_frame is what a real-time
// user would pay per frame; file writing is reported separately.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/world.hpp"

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

std::string frameName(const char* prefix, int frame, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%05d.%s", prefix, frame, ext);
  return buf;
}

// Removes frame files of an earlier run so the directory shows this run only.
void clearOldFrames(const fs::path& framesDir) {
  std::error_code ec;
  if (!fs::exists(framesDir, ec)) return;
  for (const auto& entry : fs::directory_iterator(framesDir, ec)) {
    std::string name = entry.path().filename().string();
    bool ours = (name.rfind("surface_", 0) == 0 || name.rfind("rest_surface_", 0) == 0 ||
                 name.rfind("tets_", 0) == 0);
    if (ours && entry.is_regular_file()) fs::remove(entry.path(), ec);
  }
}

}  // namespace

World makeSceneWorld(const Scene& scene, BuildReport* report) {
  std::vector<uint32_t> newIds;
  RawTetMesh raw = loadSceneMesh(scene, &newIds);
  return World(buildTetMesh(raw, scene.world.material.density, report), sceneWorldSettings(scene, newIds));
}

RunSummary runScene(const Scene& scene, const RunOptions& options) {
  // Everything that can fail on bad input happens before the first write.
  BuildReport report;
  World world = makeSceneWorld(scene, &report);

  RunSummary summary;
  summary.reorientedTets = report.reorientedTets;
  summary.scene = scene.name;
  summary.outputDir = options.outDir.empty() ? scene.output.dir : options.outDir;
  summary.frames = scene.frames;
  summary.restVolumeInitial = totalRestVolume(world.mesh());
  summary.massInitial = totalMass(world.mesh());

  const fs::path outDir(summary.outputDir);
  const fs::path framesDir = outDir / "frames";
  const fs::path csvPath = outDir / "timings.csv";
  const fs::path csvTmp = outDir / ("timings.csv.tmp" + std::to_string(::getpid()));
  std::error_code ec;
  std::FILE* csv = nullptr;
  struct CloseFile {
    std::FILE*& f;
    ~CloseFile() {
      if (f) std::fclose(f);
    }
  } closeCsv{csv};
  const auto stageNames = World::stageNames();
  const auto partNames = World::fracturePartNames();
  if (options.writeFiles) {
    fs::create_directories(framesDir, ec);
    if (ec) throw Error(ErrorKind::Io, summary.outputDir + ": cannot create output directory: " + ec.message());
    // An earlier run's results go first: should this run fail half way, the
    // folder holds its frames so far and no summary, never a mix of two runs.
    for (const char* name : {"summary.json", "timings.csv", "series.pvd"}) fs::remove(outDir / name, ec);
    clearOldFrames(framesDir);
    writeFileAtomic((outDir / "materials.mtl").string(), surfaceMtlText());

    // timings.csv is streamed to a temporary file and renamed at the end.
    csv = std::fopen(csvTmp.c_str(), "w");
    if (!csv) throw Error(ErrorKind::Io, csvPath.string() + ": cannot open for writing");
    std::fprintf(csv, "frame,time_s,frame_ms");
    for (const char* name : stageNames) std::fprintf(csv, ",%s_ms", name);
    for (const char* name : partNames) std::fprintf(csv, ",fracture_%s_ms", name);
    std::fprintf(csv, ",fracture_events,pieces\n");
  }

  std::vector<std::vector<float>> stageSamples(stageNames.size());
  std::vector<float> frameMs;
  std::vector<std::pair<double, std::string>> pvdEntries;
  double beforeFractureSum = 0.0;
  int beforeFractureFrames = 0;
  std::vector<std::vector<float>> partSamples(partNames.size());
  if (options.onWorld) {
    auto w0 = std::chrono::steady_clock::now();
    options.onWorld(world, 0);
    summary.outputSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  }
  for (int frame = 1; frame <= scene.frames; ++frame) {
    auto t0 = std::chrono::steady_clock::now();
    world.stepFrame();
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    frameMs.push_back(float(ms));
    const StepProfile& profile = world.lastFrameProfile();
    for (std::size_t i = 0; i < stageNames.size(); ++i) stageSamples[i].push_back(float(profile.stageMs[i]));
    for (std::size_t i = 0; i < partNames.size(); ++i) partSamples[i].push_back(float(profile.fractureMs[i]));
    if (world.fractureEvents() == 0) {
      beforeFractureSum += ms;
      ++beforeFractureFrames;
    }

    auto w0 = std::chrono::steady_clock::now();
    if (options.writeFiles && (frame % scene.output.every == 0 || frame == scene.frames)) {
      const BoundarySurface& surface = world.surface();
      std::string comment = "csmfrac " + scene.name + " frame " + std::to_string(frame);
      if (scene.output.surfaceObj)
        writeFileAtomic((framesDir / frameName("surface", frame, "obj")).string(),
                        surfaceObjText(surface, world.positions(), "../materials.mtl", comment));
      if (scene.output.restObj)
        writeFileAtomic((framesDir / frameName("rest_surface", frame, "obj")).string(),
                        surfaceObjText(surface, world.restPositions(), "../materials.mtl", comment + " (rest)"));
      if (scene.output.vtu) {
        std::string name = frameName("tets", frame, "vtu");
        writeFileAtomic((framesDir / name).string(), tetsVtuText(world.mesh(), world.positions(), world.velocities()));
        pvdEntries.emplace_back(world.time(), "frames/" + name);
      }
      ++summary.framesWritten;
    }
    if (csv) {
      std::fprintf(csv, "%d,%.6f,%.6f", frame, world.time(), ms);
      for (double stage : world.lastFrameProfile().stageMs) std::fprintf(csv, ",%.6f", stage);
      for (double part : world.lastFrameProfile().fractureMs) std::fprintf(csv, ",%.6f", part);
      std::fprintf(csv, ",%llu,%u\n", static_cast<unsigned long long>(world.fractureEvents()), world.pieceCount());
    }
    if (options.onWorld) options.onWorld(world, frame);
    summary.outputSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    if (options.onFrame) options.onFrame(frame, scene.frames);
  }

  summary.steps = world.stepCount();
  summary.vertices = world.mesh().validVertexCount();
  summary.tets = world.mesh().validTetCount();
  summary.clusters = world.clusters().validCount();
  summary.pieces = world.pieceCount();
  {
    uint32_t pieces = 0;
    const std::vector<uint32_t> tetPiece = computePieces(world.mesh(), &pieces);
    summary.pieceRestVolumes.assign(pieces, 0.0);
    for (uint32_t t = 0; t < world.mesh().tetCount(); ++t)
      if (world.mesh().tetValid[t]) summary.pieceRestVolumes[tetPiece[t]] += world.mesh().tetRestVolume[t];
    std::sort(summary.pieceRestVolumes.rbegin(), summary.pieceRestVolumes.rend());
  }
  summary.fractureEvents = world.fractureEvents();
  summary.events = world.fractureLog();
  summary.compactions = world.compactions();
  summary.substeps = scene.world.solver.substeps;
  summary.stateHash = world.stateHash();
  summary.restVolumeFinal = totalRestVolume(world.mesh());
  summary.massFinal = totalMass(world.mesh());
  for (std::size_t v = 0; v < world.mesh().vertexCount(); ++v)
    if (world.mesh().vertexValid[v]) summary.maxSpeed = std::max(summary.maxSpeed, double(norm(world.velocities()[v])));
  summary.msPerFrame = timingStats({frameMs.begin(), frameMs.end()});
  summary.msPerFrameBeforeFirstFracture = beforeFractureFrames > 0 ? beforeFractureSum / beforeFractureFrames : 0.0;
  for (std::size_t i = 0; i < stageNames.size(); ++i)
    summary.stages.emplace_back(stageNames[i], timingStats({stageSamples[i].begin(), stageSamples[i].end()}));
  for (std::size_t i = 0; i < partNames.size(); ++i)
    summary.fractureParts.emplace_back(partNames[i], timingStats({partSamples[i].begin(), partSamples[i].end()}));

  if (!options.writeFiles) return summary;
  const bool csvOk = std::fclose(csv) == 0;
  csv = nullptr;
  if (!csvOk) throw Error(ErrorKind::Io, csvPath.string() + ": write failed (disk full?)");
  fs::rename(csvTmp, csvPath, ec);
  if (ec) throw Error(ErrorKind::Io, csvPath.string() + ": cannot replace file: " + ec.message());
  if (scene.output.vtu) writeFileAtomic((outDir / "series.pvd").string(), pvdText(pvdEntries));
  // Last, so its presence means the run finished.
  writeFileAtomic((outDir / "summary.json").string(), summaryJsonText(summary));
  return summary;
}

std::string stateHashText(uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string summaryJsonText(const RunSummary& s) {
  auto stats = [](const TimingStats& t) { return nlohmann::json{{"mean", t.mean}, {"p95", t.p95}, {"max", t.max}}; };
  nlohmann::json j;
  j["scene"] = s.scene;
  j["frames"] = s.frames;
  j["steps"] = s.steps;
  j["vertices"] = s.vertices;
  j["tets"] = s.tets;
  j["clusters"] = s.clusters;
  j["mesh_reoriented_tets"] = s.reorientedTets;
  j["pieces"] = s.pieces;
  j["piece_rest_volumes"] = s.pieceRestVolumes;
  j["fracture_events"] = s.fractureEvents;
  nlohmann::json events = nlohmann::json::array();
  for (const FractureEvent& e : s.events) {
    auto vec = [](const Vec3f& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
    events.push_back({{"frame", e.step / uint64_t(std::max(1, s.substeps)) + 1},
                      {"step", e.step},
                      {"time", e.timeSeconds},
                      {"center_vertex", e.centerVertex},
                      {"lambda_max", e.lambdaMax},
                      {"normal", vec(e.restNormal)},
                      {"point", vec(e.restPoint)},
                      {"tets_cut", e.tetsCut},
                      {"tets_added", e.tetsAdded},
                      {"vertices_added", e.verticesAdded},
                      {"crack_faces", e.crackFaces},
                      {"snapped_vertices", e.snappedVertices},
                      {"along_faces", e.alongFaces}});
  }
  j["events"] = events;
  j["compactions"] = s.compactions;
  j["rest_volume_initial"] = s.restVolumeInitial;
  j["rest_volume_final"] = s.restVolumeFinal;
  j["mass_initial"] = s.massInitial;
  j["mass_final"] = s.massFinal;
  j["max_speed"] = s.maxSpeed;
  j["ms_per_frame"] = stats(s.msPerFrame);
  j["ms_per_frame_before_first_fracture"] = s.msPerFrameBeforeFirstFracture;
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, t] : s.stages) stages[name] = stats(t);
  j["stages_ms_per_frame"] = stages;
  nlohmann::json parts = nlohmann::json::object();
  for (const auto& [name, t] : s.fractureParts) parts[name] = stats(t);
  j["fracture_parts_ms_per_frame"] = parts;
  j["state_hash"] = stateHashText(s.stateHash);
  j["frames_written"] = s.framesWritten;
  j["output_seconds"] = s.outputSeconds;
  return j.dump(2) + "\n";
}

}  // namespace csmfrac
