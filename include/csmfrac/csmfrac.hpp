// csmfrac public API, all in one include.
#pragma once

#include "csmfrac/error.hpp"
#include "csmfrac/generators.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"
#include "csmfrac/vec3.hpp"
#include "csmfrac/world.hpp"
