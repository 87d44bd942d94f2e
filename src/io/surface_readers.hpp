// The per-format halves of readSurface(): one reader per file format
// (obj_reader.cpp, stl_reader.cpp, ply_reader.cpp), with readSurface() in
// surface_readers.cpp choosing by extension and applying the checks common to
// all of them. The formats share only how they fail and how they cut
// polygons, so those two helpers live here and nothing else does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"

namespace csmfrac::io {

// True for the extensions readSurface reads (.obj, .stl, .ply, any case).
bool isSurfaceFile(const std::string& path);

// Each reader returns what the file holds, possibly without any triangles;
// readSurface() rejects an empty result for all formats at once.
TriangleSurface readObj(const std::string& path);
TriangleSurface readStl(const std::string& path);  // ascii or binary, detected from the bytes
TriangleSurface readPly(const std::string& path);  // ascii or binary, either byte order

// Error(Parse) "<path>:<line>: <message>"; line 0 for binary data, which has
// no lines (the message then names a byte offset instead).
[[noreturn]] inline void failAt(const std::string& path, std::size_t line, const std::string& message) {
  throw Error(ErrorKind::Parse, locate(path, line, message));
}

// Polygons of any size become a fan around their first corner; the formats
// here store convex faces in practice, and TetGen re-triangulates anyway.
inline void addFan(const std::vector<uint32_t>& polygon, std::vector<Tri>& triangles) {
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
}

}  // namespace csmfrac::io
