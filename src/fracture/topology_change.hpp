// A cut as a value (thesis §5): what the fracture kernels did to the mesh,
// handed to the world, which brings everything that indexes vertices up to
// date from it. Produced in two kernel calls so each can be timed:
// cutRegion (edge splits, or faces followed; crumbs kept joined) and
// separateCut (vertices copied along the crack). Both keep the caller's
// vertex -> tet adjacency current, row by row, with results equal to
// rebuilding it. These kernels see the mesh and nothing of the simulation.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "csmfrac/tet_mesh.hpp"
#include "fracture/compaction.hpp"
#include "fracture/plane_cut.hpp"
#include "fracture/separation.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac {

// Where the plane cuts no edge, the crack may follow the region's existing
// faces nearest to it (crackAlongFaces).
enum class FaceFallback { Follow, Never };

struct TopologyChange {
  uint32_t firstNewVertex = 0;  // the vertex count before the cut: new vertices follow
  CutResult cut;
  SeparationResult separation;
  bool followedFaces = false;    // the crack faces came from crackAlongFaces
  // After separateCut: the parents of every new vertex (index v - firstNewVertex).
  std::vector<VertexParents> parents;
  // After separateCut, ascending: vertices whose incident tets changed (those
  // of split tets and their children, copies and their originals, and every
  // vertex of a tet that moved to a copy: its 1-ring changed).
  std::vector<uint32_t> changedVertices;
  // Set by the world when this change was followed by a compaction: the
  // vertex ids of everything before it are stale then.
  std::optional<CompactionMap> compaction;

  // The plane cut nothing and the mesh is as it was.
  // (cutRegion undoes the seats of a cut that split nothing and kept no
  // crack face, so a cut that seated is never empty.)
  bool empty() const { return cut.crackFaces.empty() && cut.newVertices.empty(); }
  // Something separated (else edges may have been split, refining the mesh).
  bool separates() const { return !cut.crackFaces.empty(); }
};

// Cuts `regionTets` (ascending) by `plane` (or, with FaceFallback::Follow
// where it splits nothing, along the nearest faces) and removes the crack
// faces that would cut off a piece under `minPieceVolume`.
TopologyChange cutRegion(TetMesh& mesh, Csr& vertexTets, const CutPlane& plane, const std::vector<uint32_t>& regionTets,
                         const CutOptions& options, FaceFallback fallback, double minPieceVolume);

// Separates the mesh along the change's crack faces and fills in the
// parents and the changed vertices. Call only when !change.empty(). Crack
// faces that copy no vertex (every one stays joined round the crack's edge)
// are dropped, so the change is empty afterwards when it split no edge
// either (its seats are undone then).
void separateCut(TetMesh& mesh, Csr& vertexTets, TopologyChange& change);

// Rest masses of exactly `vertices` from their tets (each gives density *
// volume / 4), summed in computeRestVolumesAndMasses' order (ascending
// tets): the same bits as recomputing every mass. A vertex left with no
// mass is no longer valid. `tetDensity`, when given, is each tet's density
// instead of `density`.
void updateMassesAt(TetMesh& mesh, const Csr& vertexTets, std::span<const uint32_t> vertices, double density,
                    std::span<const double> tetDensity = {});

}  // namespace csmfrac
