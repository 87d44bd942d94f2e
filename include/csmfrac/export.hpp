// Writers for simulation output (DESIGN.md §4): surface OBJ per frame, VTU
// tet meshes and the ParaView .pvd series. Files are written to a temporary
// name and renamed into place, so a failed write never leaves half a file
// where a good one was.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// The name of a frame's file in a run's frames/ folder: "surface_00042.obj"
// for ("surface", 42, "obj").
std::string frameFileName(const char* stem, int frame, const char* ext);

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

struct TriangleSurface;

// Texture coordinates for a boundary surface's corners (docs/output.md,
// "Texture coordinates"). Outer faces take the UVs of the surface the mesh
// was made from where its faces had them (an OBJ's "vt"): each face is found
// on that surface by its rest-space centroid and its corners interpolated in
// the input triangle it lies in, so a face a cut made keeps its texture and
// seams stay seams. Every other face (cracks, and outer faces that had no
// UVs) is projected onto the coordinate plane its rest normal faces most
// (box mapping), scaled so that the mesh's rest bounds span 0..1 and never
// mirrored. UVs come from rest positions only: they move with the material.
class TexcoordSource {
 public:
  // Box mapping only, over the bounds of `restPositions` (the mesh as loaded).
  explicit TexcoordSource(std::span<const Vec3f> restPositions);
  // Outer faces from `input` (its triangleTexcoords), the rest box-mapped.
  TexcoordSource(std::span<const Vec3f> restPositions, const TriangleSurface& input);

  // True when some input face had UVs.
  bool hasInputUvs() const { return m_anyInputUv; }
  // Three per triangle of `surface` (corner c of triangle i at 3 i + c),
  // from the rest positions `rest` of its vertices.
  void assign(const BoundarySurface& surface, std::span<const Vec3f> rest, std::vector<TexCoord>& out) const;

 private:
  void buildGrid();
  uint32_t inputTriangleAt(const Vec3f& p) const;
  TexCoord boxUv(const Vec3f& p, int axis, bool negative) const;

  Vec3f m_min{}, m_max{};
  float m_invExtent = 1.0f;
  // The input surface (when it had UVs), the UVs of each triangle's corners
  // (m_inputHasUv[t] false where a corner had none: box-mapped), and a
  // uniform grid over the triangles' bounds: cell k holds
  // m_cellTris[m_cellStart[k] .. m_cellStart[k + 1]).
  bool m_anyInputUv = false;
  std::vector<Vec3f> m_inputPoints;
  std::vector<Tri> m_inputTris;
  std::vector<std::array<TexCoord, 3>> m_inputUv;
  std::vector<uint8_t> m_inputHasUv;
  Vec3f m_gridMin{};
  float m_cellSize = 1.0f, m_tolerance = 0.0f;
  std::array<int, 3> m_dims{};
  std::vector<std::size_t> m_cellStart;
  std::vector<uint32_t> m_cellTris;
};

// The boundary as OBJ: the used vertices at `positions`, then one
// "o piece_K" block per piece with "usemtl surface" and "usemtl fracture"
// groups. `mtllib` (may be empty) names a material library to reference.
// `normals`: shading normals ("vn", faces as "f v//vn"), smooth within the
// renderer's crease angle and flat on cracks, each distinct one (to three
// decimals) written once. `uv` (3 per triangle, or empty for none): "vt"
// lines, each distinct one (to six decimals) once, and faces as "f v/vt/vn".
std::string surfaceObjText(const BoundarySurface& surface, std::span<const Vec3f> positions,
                           const std::string& mtllib, const std::string& comment, bool normals = true,
                           std::span<const TexCoord> uv = {});

// The boundary as binary glTF 2.0 (GLB): one node per piece, named
// "piece_K" after `surface.piece` (the stable id, also in the node's extras
// as "piece_id"), with a mesh of up to two triangle primitives, the outer
// faces (material "surface") and the crack faces (material "fracture"),
// sharing the piece's positions and normals (smooth within the renderer's
// crease angle, flat on cracks) and, where `uv` is not empty (3 per
// triangle, OBJ's convention: v up from the image's bottom), TEXCOORD_0 as
// glTF has it (v down from the top: 1 - v). `comment` goes into asset.extras.
std::string surfaceGlb(const BoundarySurface& surface, std::span<const Vec3f> positions, const std::string& comment,
                       std::span<const TexCoord> uv = {});

// Checks a GLB file's bytes against the glTF 2.0 specification (header,
// chunks, buffers, views, accessors and their bounds, index ranges, unit
// normals, meshes, nodes, scenes). Returns the first problem, or "".
std::string glbProblem(std::string_view bytes);

// A surface OBJ that csmfrac wrote (surfaceObjText), read back: its
// positions, and its triangles with their tags ("usemtl fracture": crack)
// and stable piece ids ("o piece_K"). Throws Error (Io, Mesh) naming the
// file, and the line where there is one, for anything else.
struct SurfaceFrame {
  std::vector<Vec3f> positions;
  BoundarySurface surface;  // ownerTet is empty: an OBJ has no tets
  std::vector<TexCoord> uv;  // 3 per triangle, or empty when the file has no "vt" on every face
};
SurfaceFrame readSurfaceFrame(const std::string& objPath);

// The frames of a run folder (`csmfrac run --out DIR`) that have a surface
// OBJ, ascending. Throws Error(Io) when DIR/frames is not there.
std::vector<int> runSurfaceFrames(const std::string& runDir);

// Writes the GLB of frame `frame` of run folder `runDir`, from its surface
// OBJ, to `outPath` (empty: DIR/export/surface_NNNNN.glb, so that a GLB the
// run wrote itself is never replaced), checks it with glbProblem, and
// returns the path written.
std::string exportFrameGlb(const std::string& runDir, int frame, const std::string& outPath);

// Material library for the two face kinds.
std::string surfaceMtlText();

// How a VTU frame holds its arrays (the scene's output.format): Binary
// puts them in the appended section, zlib-compressed in VTK's block layout
// (what ParaView reads fastest, and under a third of the size); Ascii as
// text in the XML.
enum class VtuEncoding { Binary, Ascii };

// Valid tets at `positions` as a VTK XML UnstructuredGrid, with point data
// "velocity" and "rest_position" and cell data "piece": `tetPiece[t]` for
// each stored tet t (World::tetPieceIds(), the stable ids), or
// computePieces' numbers when it is empty.
std::string tetsVtuText(const TetMesh& mesh, std::span<const Vec3f> positions, std::span<const Vec3f> velocities,
                        std::span<const uint32_t> tetPiece = {}, VtuEncoding encoding = VtuEncoding::Ascii);

// ParaView collection: (time, relative file name) pairs.
std::string pvdText(const std::vector<std::pair<double, std::string>>& entries);

}  // namespace csmfrac
