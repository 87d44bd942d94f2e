// Simulation settings. A World copies these at construction; only the
// LiveSettings subset (World::setLiveSettings) changes them afterwards.
// Everything that changes per step lives in the world's state.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "csmfrac/vec3.hpp"

namespace csmfrac {

enum class SweepType { GaussSeidel, Jacobi, ColoredGaussSeidel };
// Where the sweeps run (docs/gpu.md): the CPU; a Vulkan GPU (the Jacobi
// sweep of the rigid model; fracture stays on the CPU); or the GPU where
// it can, else the CPU with a warning.
enum class Backend { Cpu, Vulkan, Auto };
enum class FractureMode { Thesis, Multi };

const char* toString(SweepType s);
const char* toString(Backend b);
const char* toString(FractureMode m);

// A set of vertices chosen in the rest frame.
struct Selection {
  enum class Kind { Box, Sphere, Ids };
  Kind kind = Kind::Box;
  Vec3d boxMin{}, boxMax{};   // Box: inclusive bounds
  Vec3d center{};             // Sphere
  double radius = 0.0;        // Sphere: inclusive
  std::vector<uint32_t> ids;  // Ids
  // Only vertices in [firstVertex, endVertex) (one object of several; ids
  // count from firstVertex).
  uint32_t firstVertex = 0;
  uint32_t endVertex = UINT32_MAX;
};

inline constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

struct Keyframe {
  double timeSeconds = 0.0;
  Vec3d offset{};             // displacement from the rest position
  double angleDegrees = 0.0;  // rotation about the handle's axis through its pivot, applied before the offset
};

// The offset of a keyframe path at time t: linear between keyframes, held
// constant before the first and after the last (zero for no keyframes).
// Scripted handles and colliders move along such paths.
Vec3d keyframeOffset(const std::vector<Keyframe>& keys, double timeSeconds);

// Fixed: held at the rest position. Scripted: rest position turned by an
// angle about `axis` through `pivot`, plus an offset (keyframes, linear
// interpolation of both, held at the ends): twisting and bending as well
// as pulling. Force: a total force in newtons spread over the selection by
// mass, active in [start, end).
struct HandleSpec {
  enum class Type { Fixed, Scripted, Force };
  std::string name;
  Type type = Type::Fixed;
  Selection select;
  std::vector<Keyframe> keyframes;  // Scripted
  Vec3d axis{0.0, 0.0, 1.0};        // Scripted: unit rotation axis, rest frame
  std::optional<Vec3d> pivot;       // Scripted: a point on the axis; default: the selection's rest centroid
  Vec3d force{};                    // Force
  double startSeconds = 0.0;        // Force
  double endSeconds = std::numeric_limits<double>::infinity();
};

struct MaterialSettings {
  double density = 1000.0;  // kg/m^3
  double alpha = 0.9;       // stiffness in (0, 1] (thesis eq. 4.16)
  int iterations = 100;     // sweeps per step (thesis "反復回数")
  // Internal damping, per second: the share of every cluster's non-rigid
  // velocity removed per second (1 - exp(-damping dt) per step); rigid
  // motion is kept (src/sim/deformation_damping.hpp).
  double damping = 10.0;
  // Young's modulus in Pa (no Poisson effect): every cluster is a spring of
  // this stiffness towards its goals, solved XPBD-style in the sweeps
  // (src/sim/compliance.hpp), so the material is as stiff at 10 iterations
  // as at 1000 once they converge, and a force handle's load strains it by
  // about F / (E A). 0: the thesis's update, which moves every member onto
  // its goal, a rigid limit that more iterations approach.
  double youngsModulus = 0.0;
};

struct SolverSettings {
  SweepType sweep = SweepType::GaussSeidel;
  Backend backend = Backend::Cpu;
  int gpu = 0;                    // the Vulkan device (csmfrac gpu list) of the vulkan and auto backends
  double dtSeconds = 1.0 / 60.0;
  Vec3d gravity{0.0, -9.81, 0.0};
  int threads = 1;                // Jacobi and coloured Gauss-Seidel; plain Gauss-Seidel is sequential
  int substeps = 1;               // steps per output frame (World::stepFrame)
  int rotationIterations = 2;     // rotation updates per cluster per sweep (warm-started, Newton-scaled)
  int coldRotationIterations = 30;  // iterations when a cluster has no warm start
  double damping = 0.0;           // fraction of velocity removed per second
  // Jacobi sweep: Chebyshev acceleration with this estimate of plain Jacobi's
  // spectral radius, in [0, 0.99999] (0: plain Jacobi, the thesis's eq. 6.1)
  double chebyshevRho = 0.999;
};

struct FractureSettings {
  bool enabled = true;
  FractureMode mode = FractureMode::Thesis;
  int maxPerStep = 1;        // multi mode only
  int cooldownSteps = 10;
  double threshold = 1.5;    // gamma: principal stretch that breaks a cluster
  double snap = 0.05;        // vertices nearer the crack plane than snap * edge length are put on it
  double seat = 0.45;        // an edge the plane cuts within seat of an end moves that end onto the plane
  // Whether seating may move vertices of the outer surface (within a flat
  // side). makeSceneWorld turns it off for an input surface with texture
  // coordinates: a vertex moved within a side could leave the input
  // triangle its UVs are looked up in (across a seam).
  bool seatOuterSurface = true;
  double minPiece = 2.0;       // no crack cuts off a piece smaller than this many median tet volumes of the loaded mesh
  bool run = true;             // a crack runs on through neighbouring clusters stretched along its normal
  double runFraction = 0.25;   // ... stretched past 1 + runFraction * (threshold - 1)
  double priorityRatio = 0.5;  // thesis mode: a crack-front candidate wins while its stretch is at least this times the largest
  double recoil = 0.0;         // share of the strain a cut releases that becomes speed (1: the thesis, all of it)
  // How far a new crack's plane may move along its normal, in radii of the
  // cluster that starts it ([0, 1]), into the neck nearest it (the smallest
  // section; fracture/weakest_section.hpp). 0: through the cluster's
  // centroid, as the thesis.
  double neck = 1.0;
};

// A rigid turn: `degrees` about the unit `axis` (right-handed).
struct AxisAngle {
  Vec3d axis{0.0, 0.0, 1.0};
  double degrees = 0.0;
};

// A rigid obstacle the object cannot enter (docs/contact.md): a plane (its
// free side is where the normal points), a box (axis-aligned corners, then
// turned about its centre) or a sphere. It may move along translation
// keyframes (offsets only), as a hammer, a press or a moving wall. A vertex
// that ends a step inside is put back on its surface; its velocity
// relative to the collider loses the part into it (a share `restitution`
// of it comes back, above a small approach speed), and Coulomb friction
// takes up to `friction` times that change off the sliding velocity.
struct ColliderSpec {
  enum class Shape { Plane, Box, Sphere };
  std::string name;
  Shape shape = Shape::Plane;
  Vec3d point{};                   // Plane: a point on it
  Vec3d normal{0.0, 1.0, 0.0};     // Plane: unit, towards the free side
  Vec3d boxMin{}, boxMax{};        // Box: corners before the turn
  AxisAngle rotate;                // Box: turn about the box's centre
  Vec3d center{};                  // Sphere
  double radius = 0.0;             // Sphere
  double friction = 0.5;           // Coulomb coefficient, >= 0
  double restitution = 0.0;        // [0, 1]
  std::vector<Keyframe> keyframes;  // offsets over time (angles 0); empty: it stays put
};

// How the object moves at t = 0: a rigid motion about its centre of mass.
struct InitialMotion {
  Vec3d velocity{};         // m/s
  Vec3d angularVelocity{};  // rad/s, about the centre of mass
};

// Contact between pieces (docs/contact.md): a vertex of one piece that
// ends a step deeper than `thickness` inside another is pushed back out in
// the contact solve, both pieces giving way by mass.
struct ContactSettings {
  bool enabled = true;
  double thickness = 0.0;  // m; 0: 1% of the object's largest rest extent
  double friction = 0.5;   // Coulomb coefficient between pieces
  // The contact solve ends at an iteration that moved no vertex by more
  // than this share of the tolerance (a quarter of the thickness); 0 runs
  // all material.iterations; at most 0.1 (docs/contact.md).
  double settle = 0.02;
};

// What one object of several may have of its own instead of the world's
// material and fracture settings (scene "objects[i].material" and
// "objects[i].fracture"). A negative value means the world's.
struct ObjectMaterial {
  double density = -1.0;        // kg/m^3
  double youngsModulus = -1.0;  // Pa; 0: the thesis's rigid update (the stiff limit among compliant objects)
  bool breakable = true;        // false: its clusters never break
  double threshold = -1.0;      // gamma, > 1
  bool overrides() const { return density >= 0.0 || youngsModulus >= 0.0 || !breakable || threshold >= 0.0; }
};

// The vertices [firstVertex, endVertex) of one object of several: its
// initial motion (about its own centre of mass) and its material.
struct ObjectMotion {
  uint32_t firstVertex = 0;
  uint32_t endVertex = 0;
  InitialMotion motion;
  ObjectMaterial material;
  std::string name;  // in messages; empty: "object <i>"
};

// The object of settings.objectMotions whose vertices hold v (as the mesh
// was built; objects.size() for a vertex a cut added, or without objects).
std::size_t objectHolding(const std::vector<ObjectMotion>& objects, uint32_t v);
// A vertex as messages name it: with objects, `object "name"'s vertex k`,
// k counted in its own object (the scene's numbering); otherwise, or for a
// vertex a cut added, `vertex v`.
std::string vertexName(const std::vector<ObjectMotion>& objects, uint32_t v);
// An object as messages name it: `object "name"` (`object <i>` unnamed).
std::string objectName(const std::vector<ObjectMotion>& objects, std::size_t i);

struct WorldSettings {
  ContactSettings contact;
  MaterialSettings material;
  SolverSettings solver;
  FractureSettings fracture;
  std::vector<HandleSpec> handles;
  std::vector<ColliderSpec> colliders;
  InitialMotion initial;                    // of the whole mesh (the single-object form)
  std::vector<ObjectMotion> objectMotions;  // per object, after `initial`
};

}  // namespace csmfrac
