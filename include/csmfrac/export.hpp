// Writers for simulation output (DESIGN.md §4): surface OBJ per frame, VTU
// tet meshes and the ParaView .pvd series. Files are written to a temporary
// name and renamed into place, so a failed write never leaves half a file
// where a good one was.
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Writes `content` to `path` atomically (temp file + rename). Throws Error(Io).
void writeFileAtomic(const std::string& path, const std::string& content);

// Throws Error(Io) naming `path` when writeFileAtomic(path, ...) could not
// succeed because of the path itself: it exists and is not a regular file
// (a directory, say), or its folder does not exist or cannot be written.
// For checking every output before a long job or a first write.
void requireWritableFile(const std::string& path);

// Throws Error(Io) naming `path` when it could not be used as an output
// folder: it exists and is not a folder, or cannot be written, or it does
// not exist and its nearest existing parent is not a writable folder.
// Creates nothing.
void requireWritableFolder(const std::string& path);

// The boundary as OBJ: the used vertices at `positions`, then one
// "o piece_K" block per piece with "usemtl surface" and "usemtl fracture"
// groups. `mtllib` (may be empty) names a material library to reference.
std::string surfaceObjText(const BoundarySurface& surface, std::span<const Vec3f> positions,
                           const std::string& mtllib, const std::string& comment);

// Material library for the two face kinds.
std::string surfaceMtlText();

// Valid tets at `positions` as a VTK XML UnstructuredGrid (ASCII), with
// point data "velocity" and "rest_position" and cell data "piece":
// `tetPiece[t]` for each stored tet t (World::tetPieceIds(), the stable
// ids), or computePieces' numbers when it is empty.
std::string tetsVtuText(const TetMesh& mesh, std::span<const Vec3f> positions, std::span<const Vec3f> velocities,
                        std::span<const uint32_t> tetPiece = {});

// ParaView collection: (time, relative file name) pairs.
std::string pvdText(const std::vector<std::pair<double, std::string>>& entries);

}  // namespace csmfrac
