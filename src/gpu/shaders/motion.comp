#version 450
// The step after the sweeps on the GPU (src/world/step.cpp, the momentum
// and integrate stages), one phase a dispatch (pc.phase):
//   1 prepare   per vertex, before the sweeps: where it starts the step for
//               the damping's fits (a kinematic vertex where it was, x - dt v)
//               and its fit weight, mass / (clusters holding it)
//   2, 3 momentum  per chunk of a piece's vertices, then per piece: the net
//               impulse and torque of the sweeps' corrections, and the rigid
//               motion that carries them (src/sim/momentum_projection.cpp),
//               for pieces no handle holds
//   4 velocity  per free vertex: the goal less that motion, then
//               v += alpha (g - x) / dt + dt (gravity + a)  (eq. 4.16)
//   5 damp fit  per cluster: the rigid velocity field of its members
//               (src/sim/deformation_damping.cpp, fitRigidVelocity)
//   6 advance   per free vertex: share of the way to its clusters' fields,
//               v *= keep, x += dt v  (eq. 4.17), x into ring slot 0
// Vertex flags (the pinned bytes): 1 kinematic, 2 not valid; both stay.
// The sweeps' result is the ring slot at pc.posIn. Sums run in float, in a
// fixed order (the CPU's in double), so two runs give the same bits.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;
#include "shape_match.glsl"

// The scratch (shape_match.glsl, Motion): the vertices' starts, then the
// clusters' velocity fields (three vec4 each), then the pieces' motion
// (three vec4 each) and the momentum chunks' partial sums.
uint clusterVelocityBase() { return pc.vertexCount; }
uint pieceMotionBase() { return pc.vertexCount + 3u * pc.clusterCount; }

vec3 loadTriple(uint at) { return vec3(velocities[at], velocities[at + 1u], velocities[at + 2u]); }
vec3 loadVel(uint v) { return loadTriple(3u * v); }
void storeVel(uint v, vec3 u) {
  velocities[3u * v] = u.x;
  velocities[3u * v + 1u] = u.y;
  velocities[3u * v + 2u] = u.z;
}
vec3 loadAccel(uint v) { return vec3(accels[3u * v], accels[3u * v + 1u], accels[3u * v + 2u]); }
uint flagsOf(uint v) { return byteOf(pinnedBytes[v >> 2], v); }

void prepare(uint v) {
  vec3 x = loadPos(v);
  vec3 start = (flagsOf(v) & 1u) != 0u ? x - loadVel(v) * pc.dt : x;
  uint count = rows[2u * v + 1u] - rows[2u * v];
  motion[v] = vec4(start, count > 0u ? masses[v] / float(count) : 0.0);
}

// Momentum, in two phases. Phase 2: one work group per chunk of a piece's
// vertex list (at most kChunk vertices), each thread a strided share, then
// a tree in shared memory, into the chunk's partial sums. Phase 3: one
// invocation per piece adds its chunks' sums in order and solves. Sums are
// about the piece's first vertex, so nothing cancels.
const uint kSums = 16u;  // mass, m r (3), m d (3), m r x d (3), m r r^T (6)
shared float partial[64][kSums];
shared uint heldBy[64];

// The lists' parts (shape_match.glsl, PieceList): vertex lists, vertex
// pieces, the pieces' chunk ranges, the chunks (piece, first, end).
uint itemsBase() { return pc.pieceCount + 1u; }
uint vertexPieceBase() { return itemsBase() + pieceList[pc.pieceCount]; }
uint chunkOffsetsBase() { return vertexPieceBase() + pc.vertexCount; }
uint chunksBase() { return chunkOffsetsBase() + pc.pieceCount + 1u; }
uint chunkCount() { return pieceList[chunkOffsetsBase() + pc.pieceCount]; }
vec3 pieceOrigin(uint piece) { return motion[pieceList[itemsBase() + pieceList[piece]]].xyz; }
uint partialsBase() { return 3u * pc.pieceCount; }  // after the pieces' motion, five vec4 a chunk

void momentumChunk() {
  uint chunk = invocationIndex() / 64u, t = gl_LocalInvocationID.x;
  bool inRange = chunk < chunkCount();
  uint at = chunksBase() + 3u * chunk;
  uint piece = inRange ? pieceList[at] : 0u;
  uint first = inRange ? pieceList[at + 1u] : 0u, end = inRange ? pieceList[at + 2u] : 0u;
  vec3 origin = inRange ? pieceOrigin(piece) : vec3(0.0);
  float sums[kSums];
  for (uint i = 0u; i < kSums; ++i) sums[i] = 0.0;
  uint held = 0u;
  for (uint k = first + t; k < end; k += 64u) {
    uint v = pieceList[itemsBase() + k];
    held |= flagsOf(v) & 1u;
    float m = masses[v];
    vec3 x = motion[v].xyz;
    vec3 r = x - origin, d = loadPos(pc.posIn + v) - x;
    vec3 rd = cross(r, d);
    sums[0] += m;
    sums[1] += m * r.x; sums[2] += m * r.y; sums[3] += m * r.z;
    sums[4] += m * d.x; sums[5] += m * d.y; sums[6] += m * d.z;
    sums[7] += m * rd.x; sums[8] += m * rd.y; sums[9] += m * rd.z;
    sums[10] += m * r.x * r.x; sums[11] += m * r.y * r.y; sums[12] += m * r.z * r.z;
    sums[13] += m * r.x * r.y; sums[14] += m * r.x * r.z; sums[15] += m * r.y * r.z;
  }
  for (uint i = 0u; i < kSums; ++i) partial[t][i] = sums[i];
  heldBy[t] = held;
  barrier();
  for (uint width = 32u; width > 0u; width >>= 1) {
    if (t < width) {
      for (uint i = 0u; i < kSums; ++i) partial[t][i] += partial[t + width][i];
      heldBy[t] |= heldBy[t + width];
    }
    barrier();
  }
  if (t != 0u || !inRange) return;
  uint dst = partialsBase() + 5u * chunk;
  dst += pieceMotionBase();
  for (uint j = 0u; j < 4u; ++j)
    motion[dst + j] = vec4(partial[0][4u * j], partial[0][4u * j + 1u], partial[0][4u * j + 2u], partial[0][4u * j + 3u]);
  motion[dst + 4u] = vec4(float(heldBy[0]), 0.0, 0.0, 0.0);
}

void momentumSolve(uint piece) {
  float s[kSums];
  for (uint i = 0u; i < kSums; ++i) s[i] = 0.0;
  bool held = false;
  uint chunks = chunkOffsetsBase();
  for (uint k = pieceList[chunks + piece]; k < pieceList[chunks + piece + 1u]; ++k) {
    uint at = pieceMotionBase() + partialsBase() + 5u * k;
    for (uint j = 0u; j < 4u; ++j) {
      vec4 q = motion[at + j];
      s[4u * j] += q.x; s[4u * j + 1u] += q.y; s[4u * j + 2u] += q.z; s[4u * j + 3u] += q.w;
    }
    held = held || motion[at + 4u].x != 0.0;
  }
  vec3 origin = pieceList[piece] < pieceList[piece + 1u] ? pieceOrigin(piece) : vec3(0.0);
  float mass = s[0];
  uint own = pieceMotionBase() + 3u * piece;
  motion[own] = vec4(origin, 0.0);
  motion[own + 1u] = vec4(0.0);
  motion[own + 2u] = vec4(0.0);
  if (held || !(mass > 0.0)) return;
  vec3 mean = vec3(s[1], s[2], s[3]) / mass;
  vec3 impulse = vec3(s[4], s[5], s[6]);
  // About the centre of mass: the torque less mean x impulse, the second
  // moment less M mean mean^T; the inertia is tr(C) 1 - C.
  vec3 torque = vec3(s[7], s[8], s[9]) - cross(mean, impulse);
  float xx = s[10] - mass * mean.x * mean.x, yy = s[11] - mass * mean.y * mean.y;
  float zz = s[12] - mass * mean.z * mean.z, xy = s[13] - mass * mean.x * mean.y;
  float xz = s[14] - mass * mean.x * mean.z, yz = s[15] - mass * mean.y * mean.z;
  float tr = xx + yy + zz;
  mat3 inertia = mat3(vec3(tr - xx, -xy, -xz), vec3(-xy, tr - yy, -yz), vec3(-xz, -yz, tr - zz));
  mat3 inv;
  if (!invert3(inertia, inv)) return;
  motion[own] = vec4(origin + mean, 1.0);
  motion[own + 1u] = vec4(impulse / mass, 0.0);
  motion[own + 2u] = vec4(inv * torque, 0.0);
}

void velocity(uint v) {
  if (flagsOf(v) != 0u) return;
  vec3 x = motion[v].xyz, g = loadPos(pc.posIn + v);
  uint p = pieceList[vertexPieceBase() + v];
  uint at = pieceMotionBase() + 3u * p;
  if (p < pc.pieceCount && motion[at].w != 0.0)
    g = g - motion[at + 1u].xyz - cross(motion[at + 2u].xyz, x - motion[at].xyz);
  vec3 gravity = vec3(pc.gravityX, pc.gravityY, pc.gravityZ);
  storeVel(v, loadVel(v) + (g - x) * pc.alphaOverDt + (gravity + loadAccel(v)) * pc.dt);
}

void dampFit(uint c) {
  if (byteOf(validBytes[c >> 2], c) == 0u) return;
  uint begin = offsets[c], end = offsets[c + 1u];
  vec3 origin = motion[memberVertex[begin]].xyz;
  float total = 0.0;
  vec3 d = vec3(0.0), u = vec3(0.0), dxv = vec3(0.0);
  float xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;
  for (uint s = begin; s < end; ++s) {
    uint i = memberVertex[s];
    vec4 start = motion[i];
    float w = start.w;
    vec3 r = start.xyz - origin, vel = loadVel(i);
    total += w;
    d += r * w;
    u += vel * w;
    dxv += cross(r, vel) * w;
    xx += w * r.x * r.x; yy += w * r.y * r.y; zz += w * r.z * r.z;
    xy += w * r.x * r.y; xz += w * r.x * r.z; yz += w * r.y * r.z;
  }
  uint at = clusterVelocityBase() + 3u * c;
  motion[at] = vec4(origin, 0.0);
  motion[at + 1u] = vec4(0.0);
  motion[at + 2u] = vec4(0.0);
  if (!(total > 0.0)) return;
  vec3 mean = d / total, linear = u / total;
  vec3 momentum = dxv - cross(mean, linear) * total;
  xx -= total * mean.x * mean.x; yy -= total * mean.y * mean.y; zz -= total * mean.z * mean.z;
  xy -= total * mean.x * mean.y; xz -= total * mean.x * mean.z; yz -= total * mean.y * mean.z;
  float tr = xx + yy + zz;
  mat3 inertia = mat3(vec3(tr - xx, -xy, -xz), vec3(-xy, tr - yy, -yz), vec3(-xz, -yz, tr - zz));
  mat3 inv;
  vec3 omega = vec3(0.0);
  if (invert3(inertia, inv)) {
    omega = inv * momentum;
  } else {
    float reg = 1e-6 * (2.0 * tr);  // a cluster squashed onto a line
    if (invert3(inertia + mat3(reg), inv)) omega = inv * momentum;
  }
  motion[at] = vec4(origin + mean, 0.0);
  motion[at + 1u] = vec4(linear, 0.0);
  motion[at + 2u] = vec4(omega, 0.0);
}

void advance(uint v) {
  if (flagsOf(v) != 0u) return;
  vec4 start = motion[v];
  vec3 vel = loadVel(v);
  uint first = rows[2u * v], end = rows[2u * v + 1u];
  if (pc.share > 0.0 && end > first) {
    vec3 delta = vec3(0.0);
    for (uint k = first; k < end; ++k) {
      uint at = clusterVelocityBase() + 3u * memberCluster[slotItems[k]];
      vec3 rigid = motion[at + 1u].xyz + cross(motion[at + 2u].xyz, start.xyz - motion[at].xyz);
      delta += rigid - vel;
    }
    vel = vel + delta * (pc.share / float(end - first));
  }
  vel *= pc.keep;
  storeVel(v, vel);
  storePos(v, start.xyz + vel * pc.dt);
}

void main() {
  if (pc.phase == 2u) {
    momentumChunk();
    return;
  }
  uint i = invocationIndex();
  if (pc.phase == 3u) {
    if (i < pc.pieceCount) momentumSolve(i);
    return;
  }
  if (pc.phase == 5u) {
    if (i < pc.clusterCount) dampFit(i);
    return;
  }
  if (i >= pc.vertexCount) return;
  if (pc.phase == 1u) prepare(i);
  if (pc.phase == 4u) velocity(i);
  if (pc.phase == 6u) advance(i);
}
