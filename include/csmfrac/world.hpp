// The simulation world: a tet mesh, its clusters and handles, stepped in
// time. Settings are fixed at construction (but for LiveSettings); the
// state changes each step. A step is an ordered list of timed stages (see
// stageNames() and lastProfile()); docs/architecture.md follows one.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// A cluster whose largest principal stretch passed the threshold after the
// sweeps of the step (measured on their result) and is not cooling down
// (thesis §4.3).
struct FractureCandidate {
  uint32_t cluster = 0;
  float lambdaMax = 0.0f;
  Vec3f restNormal{};    // crack normal, rest frame: the largest stretch of its neighbourhood
  Vec3f restCentroid{};  // crack plane point, rest frame
  Vec3f centroid{};      // current centroid
};

// One cut of the mesh (thesis §4.3, §5): which cluster broke, along which
// rest-frame plane, and what it did to the mesh.
struct FractureEvent {
  uint64_t step = 0;  // step index (0-based) in which it happened
  double timeSeconds = 0.0;
  uint32_t centerVertex = 0;  // the broken cluster's centre vertex
  float lambdaMax = 0.0f;
  Vec3f restNormal{};
  Vec3f restPoint{};
  uint32_t tetsCut = 0;        // tets invalidated by the edge splits
  uint32_t tetsAdded = 0;
  uint32_t verticesAdded = 0;  // edge vertices and separation copies
  uint32_t crackFaces = 0;
  uint32_t snappedVertices = 0;  // vertices taken onto the plane instead of splitting near them
  // The plane cut nothing, so the crack followed existing faces nearest the
  // plane (a neighbourhood refined by earlier cracks).
  bool alongFaces = false;
  uint32_t piece = kInvalidIndex;  // id of the piece it cut (World::pieceHistory), as it was before the cut
  // Ids of the parts, when the cut broke that piece apart (it then has an id
  // no more); empty when the piece still holds together.
  std::vector<uint32_t> newPieces;
};

// A piece in the fracture history (World::pieceHistory). Ids are stable: a
// piece keeps its id until it breaks, and its parts get new ids that name it
// as their parent. The pieces of the mesh as built are 0, 1, ... in the
// order of their smallest tet.
struct PieceRecord {
  uint32_t id = 0;
  uint32_t parent = kInvalidIndex;  // the piece it broke off from; none for the pieces as built
  int64_t bornStep = -1;            // step (0-based) in which it broke off; -1 for the pieces as built
  int64_t brokenStep = -1;          // step in which it broke apart; -1 while it lasts
  double bornSeconds = 0.0;         // time it broke off: the end of bornStep, as its FractureEvent's (0 as built)
};

// The settings that may change while a world runs (the viewer's controls).
struct LiveSettings {
  double alpha = 0.9;        // (0, 1]
  int iterations = 100;      // [1, 10000]
  SweepType sweep = SweepType::GaussSeidel;
  int threads = 1;           // [1, 256]
  bool fracture = true;
  double threshold = 1.5;    // > 1
  FractureMode mode = FractureMode::Thesis;
};

// Where the time of a step went, in milliseconds. The stages run in this
// order; the fracture stage's parts add up to its time.
struct StepProfile {
  static constexpr std::size_t kStageCount = 7;  // handles, sweeps, momentum, integrate, contact, detect, fracture
  static constexpr std::size_t kFracturePartCount = 5;  // select, cut, separate, rebuild, compact
  static constexpr std::size_t kFractureStage = 6;
  // Index of each part in fractureMs.
  enum FracturePart : std::size_t { kSelect, kCut, kSeparate, kRebuild, kCompact };
  std::array<double, kStageCount> stageMs{};
  std::array<double, kFracturePartCount> fractureMs{};
  StepProfile& operator+=(const StepProfile& other);
};

struct ClusterSet;  // internal (src/sim/clusters.hpp)

// A read-only look at the world's clusters (the viewer's overlay, tests).
// Cluster ids are stable between cuts; a cut invalidates the clusters it
// changes and appends new ones.
class ClusterView {
 public:
  std::size_t size() const;  // stored clusters, valid or not
  std::size_t validCount() const;
  bool valid(uint32_t c) const;
  uint32_t centerVertex(uint32_t c) const;
  std::span<const uint32_t> members(uint32_t c) const;  // vertex ids, ascending
  Vec3f centroid(uint32_t c) const;                      // current, on the sweeps' result
  float lambdaMax(uint32_t c) const;                     // largest principal stretch, on the sweeps' result
  int cooldown(uint32_t c) const;                        // steps before it may break again

 private:
  friend class World;
  explicit ClusterView(const ClusterSet& set) : m_set(&set) {}
  const ClusterSet* m_set;
};

// The vertices `handle` selects on `mesh` (in the rest frame, sorted), as
// the world will hold them. Throws Error(Scene) when it selects none or
// names a vertex id the mesh does not have: a way to check a handle before
// building a world.
std::vector<uint32_t> selectHandleVertices(const TetMesh& mesh, const HandleSpec& handle);

// Throws Error(Usage) when `collider` is not a valid shape (a zero normal
// or axis, a radius or box extent not above 0, a negative friction, a
// restitution outside [0, 1]), or when a valid vertex of `mesh` starts
// inside it by more than 1e-4 of the mesh's size (what a world built from
// them would refuse): a way to check a collider before building a world.
void checkCollider(const TetMesh& mesh, const ColliderSpec& collider, const std::vector<ObjectMotion>& objects = {});

// A piece as a rigid body, where it is now (World::pieces).
struct PieceInfo {
  uint32_t piece = 0;     // its number in World::vertexPieces()
  uint32_t id = 0;        // its stable id (World::pieceHistory)
  uint32_t vertices = 0;  // valid vertices
  double mass = 0.0;      // kg
  double restVolume = 0.0;  // m^3, of its valid tets at rest
  Vec3d centerOfMass;     // m
  Vec3d linearVelocity;   // m/s, of the centre of mass
  // rad/s about the centre of mass: the inertia tensor's inverse applied to
  // the angular momentum (zero where the inertia is singular: one vertex)
  Vec3d angularVelocity;
  Vec3f boundsMin, boundsMax;  // of its vertices' positions
  bool held = false;           // has a vertex a handle or a grab holds
};

// Where the sweeps run (solver.backend, docs/gpu.md) and, on a GPU, what
// crossed between host and device since the world was made.
struct BackendReport {
  std::string backend = "cpu";  // "cpu" or "vulkan"
  std::string device;           // the GPU (vulkan)
  // Why the sweeps run on the CPU: "auto" found no GPU or settings it runs,
  // or a GPU world's live settings are ones the GPU does not run.
  std::string fallback;
  uint64_t steps = 0;           // steps the GPU swept
  uint64_t integratedSteps = 0;  // of those, steps it integrated too (docs/gpu.md: all but after a separating cut or with compliant force loads)
  uint64_t analysisSteps = 0;    // steps whose analysis came back (else only a count of the clusters past the lowest threshold did)
  uint64_t analysisSubmits = 0;  // of those, by one more submit (a stretched cluster; World::clusters(), internal readers)
  uint64_t analysisRows = 0;     // clusters' rows of the analysis brought back (docs/gpu.md: fracture reads few)
  uint64_t uploadBytes = 0, downloadBytes = 0;
  uint64_t clusterBytes = 0;      // uploads of cluster data (after cuts), part of uploadBytes
  uint64_t clusterUploads = 0;    // steps that uploaded cluster data
  uint64_t fullClusterBytes = 0;  // what re-uploading all cluster data at those steps would have cost
  uint64_t dispatches = 0, submits = 0;
  uint64_t growths = 0;  // GPU buffers regrown past their preallocation
};

class World {
 public:
  // Takes the mesh (masses are recomputed from `settings.material.density`).
  // Throws csmfrac::Error when a handle selects no vertex or names a vertex
  // that does not exist.
  World(TetMesh mesh, WorldSettings settings);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // Advances one time step of settings().solver.dtSeconds.
  void step();
  // Advances one output frame: settings().solver.substeps steps.
  void stepFrame();

  const WorldSettings& settings() const;
  const TetMesh& mesh() const;
  // On the GPU, the first call after a step whose analysis
  // stayed there brings it back (one more submit; it may throw Error(Gpu)).
  ClusterView clusters() const;
  std::size_t validClusterCount() const;  // clusters().validCount(), without that
  std::span<const Vec3f> positions() const;
  std::span<const Vec3f> velocities() const;
  std::span<const Vec3f> restPositions() const;
  double time() const;
  uint64_t stepCount() const;

  // Boundary of the current mesh (cached until the topology changes); its
  // `piece` per triangle is the stable piece id (pieceIds()).
  const BoundarySurface& surface() const;
  // For bindings that hand out views of the vertex arrays (the Python
  // module): moves the storage of the arrays below into `keep` and goes on
  // with copies of them, so that views into the old storage stay valid,
  // showing the state of this moment, however the world later grows or
  // compacts. One copy of each array; `keep`'s earlier contents are
  // dropped. Should a copy fail (out of memory), nothing has changed.
  struct ArrayStorage {
    std::vector<Vec3f> positions, velocities, restPositions;
    std::vector<uint8_t> vertexValid;
    std::vector<uint32_t> vertexPieces, pieceIds;
  };
  void detachArrays(ArrayStorage& keep);
  // Grows each time a cut or a compaction changes the tets, and only then:
  // surface() and anything made from it and the rest positions (UVs, say)
  // are the same while it stays the same.
  uint64_t topologyVersion() const;
  uint32_t pieceCount() const;
  // Piece of every vertex, in 0 .. pieceCount() - 1 (kInvalidIndex for a
  // vertex in no valid tet). Kept current through cuts without labelling
  // the whole mesh again; the numbering is not computePieces' numbering.
  std::span<const uint32_t> vertexPieces() const;
  // The stable id of each piece number (see PieceRecord), and every piece
  // there has been, by id (the pieces as built, then one record per part of
  // each break, in the order of the breaks).
  std::span<const uint32_t> pieceIds() const;
  std::span<const PieceRecord> pieceHistory() const;
  // The number a piece id has now, or kInvalidIndex when there is no such
  // piece or it has broken.
  uint32_t pieceNumber(uint32_t id) const;
  // The stable piece id of every stored tet (kInvalidIndex for an invalid one).
  std::vector<uint32_t> tetPieceIds() const;

  // Candidates found by the last step, largest lambdaMax first.
  const std::vector<FractureCandidate>& candidates() const;
  // Fracture events applied so far, and their log: a queue that only grows,
  // so a caller that keeps how many it has read reads the new ones as
  // fractureLog()[read ..].
  uint64_t fractureEvents() const;
  const std::vector<FractureEvent>& fractureLog() const;
  // Called with each fracture event at the end of the step that made it,
  // inside step() (a game loop's sound or particles), in the order of the
  // log. It may read the event and the world's const accessors, and replace
  // or remove itself (from then on it hears no more, and a replacement
  // hears from the next step), but must not step or write to the world; if it
  // throws, the exception leaves step() and the step's later events are not
  // heard (they are in the log). In multi mode a later cut of the same step
  // may break one of an event's newPieces again: pieceNumber() then says
  // kInvalidIndex for it. An empty function removes the listener.
  void setFractureListener(std::function<void(const FractureEvent&)> listener);
  // Compactions of dead tets and vertices so far (vertex ids change then;
  // FractureEvent::centerVertex keeps the id it had at the time of its cut).
  uint64_t compactions() const;
  // Iterations the contact solve has run so far, over every step (at most
  // material.iterations a step with contact; fewer once it settles,
  // contact.settle).
  uint64_t contactIterations() const;
  BackendReport backendReport() const;

  // Stages of a step, in order, and the parts of the fracture stage.
  static std::span<const char* const> stageNames();
  static std::span<const char* const> fracturePartNames();
  // Times of the last step, and of the last stepFrame (its steps added up).
  const StepProfile& lastProfile() const;
  const StepProfile& lastFrameProfile() const;

  // FNV-1a over the bits of the state the next steps start from: rest
  // positions, positions, velocities, masses, the tets and every validity
  // flag, the clusters' warm starts and cooldowns, the pins, the time, and
  // the crack front (priority list, crack planes). Two worlds with equal
  // hashes step on alike (but for a collision); settings are not hashed. Printed by `csmfrac bench` and pinned in a test, so
  // any change of results shows.
  uint64_t stateHash() const;

  // Vertices each handle selected, in handle order, ascending, with the
  // vertices cuts made from two of them (for tools and tests). A copy of a
  // held vertex that a crack along the grip's face left on the far side is
  // let go, and leaves the lists of the fixed and scripted handles.
  const std::vector<std::vector<uint32_t>>& handleVertices() const;

  // An interactive pull (the viewer's mouse): from the next step on, each
  // of `vertices` is held at its target (a kinematic handle, like a
  // scripted one), until releaseGrab. Throws csmfrac::Error (Usage) for a
  // vertex that does not exist or a target that is not finite. A cut that
  // copies a grabbed vertex leaves the copy free; a compaction renumbers
  // the grab with the mesh.
  void grab(std::span<const uint32_t> vertices, std::span<const Vec3f> targets);
  void releaseGrab();

  // Adds a collider from the next step on (the viewer's thrown ball): its
  // keyframes' times are the world's. Throws csmfrac::Error (Usage) for a
  // shape checkCollider refuses; it is not checked against the object
  // (a ball thrown into it pushes it out of the way).
  void addCollider(const ColliderSpec& collider);
  std::span<const uint32_t> grabbedVertices() const;

  // Every piece as a rigid body: mass, centre of mass, linear and angular
  // velocity, bounds; in the order of vertexPieces()' numbers. A piece's
  // number holds until the next step: a step that breaks pieces adds
  // numbers and may move one, so a caller that keeps a piece between steps
  // keeps its stable id (PieceInfo::id) and finds its number again with
  // pieceNumber(id). The piece writes below take the number.
  std::vector<PieceInfo> pieces() const;
  // Writes to the motion of free vertices, for the next step (a game loop's
  // impulse, a thrown piece). Held vertices (handles, grabs) move as their
  // handle says: the vertex forms throw csmfrac::Error (Usage) for one, and
  // for a vertex or piece that does not exist; the piece forms leave them
  // alone. An impulse is in N s: a vertex gains impulse / its mass; a piece
  // gains impulse / M at its centre and the spin I^-1 (r x impulse), r from
  // the centre to `point` (with M the whole piece's mass, held vertices'
  // included: a held piece takes less than `impulse`).
  void setVertexVelocity(uint32_t vertex, const Vec3f& velocity);
  void addVertexImpulse(uint32_t vertex, const Vec3f& impulse);
  void setPieceVelocity(uint32_t piece, const Vec3d& linear, const Vec3d& angular);
  void addPieceImpulse(uint32_t piece, const Vec3d& impulse, const Vec3d& point);

  LiveSettings liveSettings() const;
  // Takes effect from the next step. A sweep whose cluster weights differ
  // (Jacobi against the Gauss-Seidel kinds) rebuilds the clusters, keeping
  // their warm starts. Throws csmfrac::Error (Usage) naming a value out of range.
  void setLiveSettings(const LiveSettings& live);

 private:
  struct State;
  friend const ClusterSet& clusterSetOf(const World& world);

  std::unique_ptr<State> m_state;
};

}  // namespace csmfrac
