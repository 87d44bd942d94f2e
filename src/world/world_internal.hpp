// What the library's own tools and tests may read of a World beyond its
// public API: the cluster arrays themselves (the public view is ClusterView).
#pragma once

#include "csmfrac/world.hpp"
#include "sim/clusters.hpp"

namespace csmfrac {

const ClusterSet& clusterSetOf(const World& world);

}  // namespace csmfrac
