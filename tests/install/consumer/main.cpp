// A program outside the project, built against an installed csmfrac (by
// find_package, by pkg-config, or with add_subdirectory of a library-only
// build): it must compile from the public headers alone and link with what
// the package says. It tetrahedralizes a box with TetGen, pulls the bar
// apart until it breaks and exits 0 only if it came apart.
#include <cstdio>

#include "csmfrac/csmfrac.hpp"

int main() {
  using namespace csmfrac;
  try {
    TetMesh mesh = buildTetMesh(makeTetGenBox({0, 0, 0}, {1.0, 0.25, 0.25}, "pq1.414a0.001"), 1000.0);

    WorldSettings settings;
    HandleSpec held;
    held.name = "held";
    held.type = HandleSpec::Type::Fixed;
    held.select.kind = Selection::Kind::Box;
    held.select.boxMin = {-1, -1, -1};
    held.select.boxMax = {0.05, 1, 1};
    settings.handles.push_back(held);
    HandleSpec pulled = held;
    pulled.name = "pulled";
    pulled.type = HandleSpec::Type::Scripted;
    pulled.select.boxMin = {0.95, -1, -1};
    pulled.select.boxMax = {2, 1, 1};
    pulled.keyframes = {{0.0, {0, 0, 0}}, {1.0, {0.8, 0, 0}}};
    settings.handles.push_back(pulled);

    World world(std::move(mesh), settings);
    for (int i = 0; i < 90; ++i) world.step();
    std::printf("consumer: %zu tets, %llu cuts, %u pieces\n", world.mesh().tetCount(),
                static_cast<unsigned long long>(world.fractureEvents()), unsigned(world.pieceCount()));
    return world.pieceCount() >= 2 ? 0 : 1;
  } catch (const Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
