// summary.json (docs/output.md): the run's counts, piece ids, events,
// timings and health, as written at the end of `csmfrac run`.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "csmfrac/run.hpp"

namespace csmfrac {

std::string stateHashText(uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

namespace {

// The frame whose output first shows the result of a step.
int64_t frameOfStep(int64_t step, int substeps) { return step / int64_t(std::max(1, substeps)) + 1; }

// piece_history (docs/output.md "Piece ids").
void historyJson(const RunSummary& s, nlohmann::json& j) {
  auto frameOf = [&s](int64_t step) { return frameOfStep(step, s.substeps); };
  nlohmann::json history = nlohmann::json::array();
  for (const PieceRecord& r : s.pieceHistory) {
    nlohmann::json rec = {{"id", r.id}, {"parent", nullptr}, {"born_frame", 0}, {"born_step", nullptr},
                          {"broken_frame", nullptr}, {"broken_step", nullptr}};
    if (r.parent != kInvalidIndex) rec["parent"] = r.parent;
    if (r.bornStep >= 0) {
      rec["born_step"] = r.bornStep;
      rec["born_frame"] = frameOf(r.bornStep);
    }
    if (r.brokenStep >= 0) {
      rec["broken_step"] = r.brokenStep;
      rec["broken_frame"] = frameOf(r.brokenStep);
    }
    history.push_back(rec);
  }
  j["piece_history"] = history;
}

nlohmann::json vec3(const Vec3f& v) { return nlohmann::json::array({v.x, v.y, v.z}); }
nlohmann::json vec3(const Vec3d& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// "final_pieces": each piece as a rigid body.
nlohmann::json piecesArray(std::span<const PieceInfo> pieces) {
  nlohmann::json out = nlohmann::json::array();
  for (const PieceInfo& p : pieces)
    out.push_back({{"id", p.id},
                   {"vertices", p.vertices},
                   {"mass", p.mass},
                   {"rest_volume", p.restVolume},
                   {"center_of_mass", vec3(p.centerOfMass)},
                   {"linear_velocity", vec3(p.linearVelocity)},
                   {"angular_velocity", vec3(p.angularVelocity)},
                   {"bounds_min", vec3(p.boundsMin)},
                   {"bounds_max", vec3(p.boundsMax)},
                   {"held", p.held}});
  return out;
}

// "events": one object per cut.
nlohmann::json eventsArray(std::span<const FractureEvent> events, int substeps) {
  nlohmann::json out = nlohmann::json::array();
  for (const FractureEvent& e : events)
    out.push_back({{"frame", frameOfStep(int64_t(e.step), substeps)},
                   {"piece", e.piece},
                   {"new_pieces", e.newPieces},
                   {"step", e.step},
                   {"time", e.timeSeconds},
                   {"center_vertex", e.centerVertex},
                   {"lambda_max", e.lambdaMax},
                   {"normal", vec3(e.restNormal)},
                   {"point", vec3(e.restPoint)},
                   {"tets_cut", e.tetsCut},
                   {"tets_added", e.tetsAdded},
                   {"vertices_added", e.verticesAdded},
                   {"crack_faces", e.crackFaces},
                   {"snapped_vertices", e.snappedVertices},
                   {"along_faces", e.alongFaces}});
  return out;
}

// Where the sweeps ran; on a GPU, what crossed the bus (totals and per
// step) and how many dispatches and submits a step took (docs/gpu.md).
nlohmann::json backendJson(const BackendReport& b) {
  nlohmann::json j = {{"name", b.backend}};
  if (!b.fallback.empty()) j["fallback"] = b.fallback;
  if (b.device.empty()) return j;  // no GPU was opened
  const double steps = double(std::max<uint64_t>(1, b.steps));
  j["device"] = b.device;
  j["steps"] = b.steps;
  j["upload_bytes"] = b.uploadBytes;
  j["download_bytes"] = b.downloadBytes;
  j["upload_bytes_per_step"] = double(b.uploadBytes) / steps;
  j["download_bytes_per_step"] = double(b.downloadBytes) / steps;
  j["cluster_upload_steps"] = b.clusterUploads;
  j["integrated_steps"] = b.integratedSteps;
  j["analysis_steps"] = b.analysisSteps;
  j["analysis_submits"] = b.analysisSubmits;
  j["analysis_rows_per_step"] = double(b.analysisRows) / steps;
  j["cluster_upload_bytes"] = b.clusterBytes;
  j["cluster_full_upload_bytes"] = b.fullClusterBytes;
  j["dispatches_per_step"] = double(b.dispatches) / steps;
  j["submits_per_step"] = double(b.submits) / steps;
  j["buffer_growths"] = b.growths;
  return j;
}

}  // namespace

std::string summaryJsonText(const RunSummary& s) {
  auto stats = [](const TimingStats& t) { return nlohmann::json{{"mean", t.mean}, {"p95", t.p95}, {"max", t.max}}; };
  nlohmann::json j;
  j["scene"] = s.scene;
  j["frames"] = s.frames;
  j["interrupted"] = s.interrupted;
  j["steps"] = s.steps;
  j["vertices"] = s.vertices;
  j["tets"] = s.tets;
  j["tets_initial"] = s.tetsInitial;
  j["clusters"] = s.clusters;
  j["mesh_reoriented_tets"] = s.reorientedTets;
  j["pieces"] = s.pieces;
  j["piece_rest_volumes"] = s.pieceRestVolumes;
  historyJson(s, j);
  j["final_pieces"] = piecesArray(s.finalPieces);
  j["fracture_events"] = s.fractureEvents;
  j["events"] = eventsArray(s.events, s.substeps);
  j["compactions"] = s.compactions;
  j["contact_iterations"] = s.contactIterations;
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
  const RunHealth& h = s.health;
  j["health"] = {{"max_speed", h.maxSpeed},
                 {"speed_limit", h.speedLimit},
                 {"worst_edge_stretch", h.worstEdgeStretch},
                 {"worst_tet_stretch", h.worstTetStretch},
                 {"surface_edges", h.surfaceEdges},
                 {"surface_edges_over_3x", h.stretchedSurfaceEdges},
                 {"inverted_tets", h.invertedTets},
                 {"non_finite_vertices", h.nonFinite},
                 {"escaped_vertices", h.escapedVertices},
                 {"unstable_frame", h.unstableFrame},
                 {"unstable", h.unstable}};
  j["backend"] = backendJson(s.backend);
  j["frames_written"] = s.framesWritten;
  j["output_seconds"] = s.outputSeconds;
  return j.dump(2) + "\n";
}

std::string fractureEventsJsonText(std::span<const FractureEvent> events, int substeps) {
  return eventsArray(events, substeps).dump();
}

std::string piecesJsonText(std::span<const PieceInfo> pieces) { return piecesArray(pieces).dump(); }

}  // namespace csmfrac
