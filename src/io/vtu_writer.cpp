// ParaView output: one VTK XML UnstructuredGrid per frame (ASCII, so it is
// easy to inspect and diff) and a .pvd collection that ties them to times.
#include <cstdio>

#include "csmfrac/export.hpp"

namespace csmfrac {

namespace {

void appendVec(std::string& out, const Vec3f& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.7g %.7g %.7g\n", v.x, v.y, v.z);
  out += buf;
}

}  // namespace

std::string tetsVtuText(const TetMesh& mesh, std::span<const Vec3f> positions, std::span<const Vec3f> velocities,
                        std::span<const uint32_t> tetPiece) {
  // Points: every vertex (invalid ones too, so ids match the mesh); cells:
  // valid tets only.
  std::vector<uint32_t> numbered;
  if (tetPiece.size() != mesh.tetCount()) {
    numbered = computePieces(mesh, nullptr);
    tetPiece = numbered;
  }
  const std::span<const uint32_t> piece = tetPiece;
  std::size_t cells = mesh.validTetCount();
  std::string out;
  out.reserve(positions.size() * 90 + cells * 60 + 1024);
  char buf[160];
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "<UnstructuredGrid>\n";
  std::snprintf(buf, sizeof buf, "<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", positions.size(), cells);
  out += buf;
  out += "<PointData Vectors=\"velocity\">\n<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3f& v : velocities) appendVec(out, v);
  out += "</DataArray>\n<DataArray type=\"Float32\" Name=\"rest_position\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3f& v : mesh.restPos) appendVec(out, v);
  out += "</DataArray>\n</PointData>\n";
  out += "<CellData Scalars=\"piece\">\n<DataArray type=\"UInt32\" Name=\"piece\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    std::snprintf(buf, sizeof buf, "%u\n", piece[t]);
    out += buf;
  }
  out += "</DataArray>\n</CellData>\n";
  out += "<Points>\n<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3f& p : positions) appendVec(out, p);
  out += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    std::snprintf(buf, sizeof buf, "%u %u %u %u\n", tet[0], tet[1], tet[2], tet[3]);
    out += buf;
  }
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 1; i <= cells; ++i) {
    std::snprintf(buf, sizeof buf, "%zu\n", i * 4);
    out += buf;
  }
  out += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < cells; ++i) out += "10\n";  // VTK_TETRA
  out += "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

std::string pvdText(const std::vector<std::pair<double, std::string>>& entries) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  char buf[512];
  for (const auto& [time, file] : entries) {
    std::snprintf(buf, sizeof buf, "<DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\"/>\n", time, file.c_str());
    out += buf;
  }
  out += "</Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace csmfrac
