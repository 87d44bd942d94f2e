// The csmfrac API in one page: build a mesh, set up a world, pull on it,
// step it, and read back positions, the surface and the stage timings.
#include <cstdio>

#include "csmfrac/csmfrac.hpp"

int main() {
  using namespace csmfrac;

  // A 1 x 0.25 x 0.25 bar made of 8 x 2 x 2 grid cells (6 tets each).
  TetMesh mesh = buildTetMesh(makeGridBox({0, 0, 0}, {1.0, 0.25, 0.25}, 8, 2, 2), 1000.0);

  WorldSettings settings;
  settings.material.alpha = 0.9;
  settings.material.iterations = 20;
  settings.fracture.threshold = 1.5;

  HandleSpec left;  // hold the left end
  left.name = "left";
  left.type = HandleSpec::Type::Fixed;
  left.select.kind = Selection::Kind::Box;
  left.select.boxMin = {-0.01, -1, -1};
  left.select.boxMax = {0.01, 1, 1};
  settings.handles.push_back(left);

  HandleSpec right = left;  // and pull the right end away over one second
  right.name = "right";
  right.type = HandleSpec::Type::Scripted;
  right.select.boxMin = {0.99, -1, -1};
  right.select.boxMax = {1.01, 1, 1};
  right.keyframes = {{0.0, {0, 0, 0}}, {1.0, {0.5, 0, 0}}};
  settings.handles.push_back(right);

  World world(std::move(mesh), settings);
  for (int i = 0; i < 60; ++i) world.step();

  float stretch = 0.0f;
  const ClusterView clusters = world.clusters();
  for (uint32_t c = 0; c < clusters.size(); ++c)
    if (clusters.valid(c)) stretch = clusters.lambdaMax(c) > stretch ? clusters.lambdaMax(c) : stretch;
  std::printf("t = %.2f s: %zu vertices, %zu boundary triangles, largest stretch %.3f, %zu candidates\n",
              world.time(), world.positions().size(), world.surface().triangles.size(), stretch,
              world.candidates().size());
  const StepProfile& profile = world.lastProfile();
  for (std::size_t i = 0; i < StepProfile::kStageCount; ++i)
    std::printf("  %-10s %.3f ms\n", World::stageNames()[i], profile.stageMs[i]);
  return stretch > 1.0f ? 0 : 1;  // the bar must have been stretched
}
