// The per-cluster kernel of the CPU sweeps (src/sim/shape_match.hpp and
// src/core/rotation_extraction.hpp, sym_eigen3.hpp) in GLSL, operation for
// operation, so that the GPU's sweeps reach the CPU's result within
// float rounding. Quaternions are vec4(x, y, z, w); the buffers store them
// as the CPU does, (w, x, y, z).

// Every buffer of the sweep (one descriptor set; src/gpu/vulkan_sweeper.cpp
// lists the same bindings). Vectors are packed float triples, as the CPU's
// Vec3f arrays, so that uploads and readbacks are plain copies.
layout(std430, binding = 0) buffer Positions { float positions[]; };  // three rings of vertexCount triples
layout(std430, binding = 1) readonly buffer Pinned { uint pinnedBytes[]; };  // a byte per vertex
layout(std430, binding = 2) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 3) readonly buffer MemberVertex { uint memberVertex[]; };
layout(std430, binding = 4) readonly buffer MemberWeight { float memberWeight[]; };
layout(std430, binding = 5) readonly buffer MemberRest { float memberRest[]; };
layout(std430, binding = 6) readonly buffer InvTotalWeight { float invTotalWeight[]; };
layout(std430, binding = 7) readonly buffer InvAqq { float invAqq[]; };  // nine per cluster, column-major
layout(std430, binding = 8) buffer Rotations { float rotations[]; };  // (w, x, y, z) per cluster
layout(std430, binding = 9) readonly buffer Valid { uint validBytes[]; };  // a byte per cluster
layout(std430, binding = 10) buffer Warm { uint warmBytes[]; };  // a byte per cluster
layout(std430, binding = 11) buffer Goals { float goals[]; };  // a triple per member slot
layout(std430, binding = 12) readonly buffer Rows { uint rows[]; };  // per vertex: first and end in slotItems
layout(std430, binding = 13) readonly buffer SlotItems { uint slotItems[]; };
// Every cluster's lambdaMax, then per cluster: crack normal (3), stretch
// (6), centroid (3); then one word, the count of valid clusters whose
// lambdaMax passed pc.above (fit.comp's AnalysisCount, the same buffer).
layout(std430, binding = 14) buffer Analysis { float analysis[]; };
// The coloured sweep's clusters, colour after colour, then the overflow.
layout(std430, binding = 15) readonly buffer GroupClusters { uint groupClusters[]; };
// The compliant model (src/sim/compliance.hpp), with pc.compliant set:
// beta and the rotation metric M per cluster; per member slot the offset
// rest shape qr = q - d, the moment e = Aqq^-1 d, the gain 1 / h, the
// Gauss-Seidel step -1 / (h + beta) and the slot's cluster; and the
// corrections L, three rings of a triple per slot (Jacobi; the coloured
// sweep uses the first).
layout(std430, binding = 16) readonly buffer Beta { float beta[]; };
layout(std430, binding = 17) readonly buffer ShapeRest { float shapeRest[]; };
layout(std430, binding = 18) readonly buffer ShapeMoment { float shapeMoment[]; };
layout(std430, binding = 19) readonly buffer Metric { float metric[]; };  // nine per cluster, column-major
layout(std430, binding = 20) readonly buffer Gain { float gain[]; };
layout(std430, binding = 21) readonly buffer SlotStep { float slotStep[]; };
layout(std430, binding = 22) readonly buffer MemberCluster { uint memberCluster[]; };
layout(std430, binding = 23) buffer Lambda { float lambdas[]; };
// The rest of the step after the sweeps (motion.comp), with pc.phase set:
// the velocities, masses and loads acting after the solve (a triple per
// vertex); the GPU's scratch, in vec4: where each vertex starts the step
// for the damping's fits with its fit weight, each cluster's rigid
// velocity field (centre; linear; angular), each piece's momentum
// correction (centre, apply flag; shift; spin), then each momentum chunk's
// partial sums (five); and the pieces' vertex lists, as offsets
// (pieceCount + 1), the vertices piece after piece, every vertex's piece,
// each piece's range of chunks (pieceCount + 1) and the chunks (piece,
// first, end in the vertices).
layout(std430, binding = 24) buffer Velocity { float velocities[]; };
layout(std430, binding = 25) readonly buffer Mass { float masses[]; };
layout(std430, binding = 26) readonly buffer Accel { float accels[]; };
layout(std430, binding = 27) buffer Motion { vec4 motion[]; };
layout(std430, binding = 28) readonly buffer PieceList { uint pieceList[]; };  // three per cluster

layout(push_constant) uniform Push {
  uint clusterCount;
  uint vertexCount;
  uint posIn;   // first triple of the ring slot read
  uint posOut;  // written
  uint posOld;  // the iterate before (Chebyshev)
  float omega;
  uint analyze;  // fit.comp: 0 writes goals, 1 the stretch analysis
  int warmIterations;
  int coldIterations;
  uint groupFirst;  // colored.comp: the colour's clusters in groupClusters
  uint groupCount;
  uint serial;      // colored.comp: 1 runs them one after another
  uint compliant;   // 1: the compliant model's fits, goals and steps
  uint held;        // 1: warm clusters keep their rotation (holdsRotation)
  float relaxation; // the share of each compliant Jacobi correction taken
  uint lamIn;       // first slot of the L ring read (Jacobi), written, and the one before
  uint lamOut;
  uint lamOld;
  uint slotCount;   // member slots (a ring of L)
  uint phase;       // motion.comp: which part of the step after the sweeps
  uint pieceCount;
  float gravityX, gravityY, gravityZ;
  float dt;
  float alphaOverDt;
  float keep;       // 1 - solver.damping dt
  float share;      // the internal damping's share of non-rigid velocity removed
  float above;      // fit.comp's analysis: lambdaMax past this is counted (AnalysisCount)
} pc;

// The invocation's item: dispatches wider than the device's work-group
// count in x go on in y (ComputeResources::dispatch), 64 items a group.
uint invocationIndex() { return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u; }

uint byteOf(uint word, uint index) { return (word >> (8u * (index & 3u))) & 0xffu; }

vec3 loadPos(uint vertexIndex) {
  uint at = 3u * vertexIndex;
  return vec3(positions[at], positions[at + 1u], positions[at + 2u]);
}
void storePos(uint vertexIndex, vec3 x) {
  uint at = 3u * vertexIndex;
  positions[at] = x.x;
  positions[at + 1u] = x.y;
  positions[at + 2u] = x.z;
}
vec3 loadRest(uint slot) { return vec3(memberRest[3u * slot], memberRest[3u * slot + 1u], memberRest[3u * slot + 2u]); }
vec3 loadLambda(uint at) { return vec3(lambdas[3u * at], lambdas[3u * at + 1u], lambdas[3u * at + 2u]); }
void storeLambda(uint at, vec3 l) {
  lambdas[3u * at] = l.x;
  lambdas[3u * at + 1u] = l.y;
  lambdas[3u * at + 2u] = l.z;
}

// --- Quaternions (core/mat3.hpp) ---
vec4 quatMul(vec4 a, vec4 b) {
  return vec4(a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
              a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
}
vec4 quatNormalized(vec4 q) {
  float n = sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return n > 0.0 ? vec4(q.x / n, q.y / n, q.z / n, q.w / n) : vec4(0.0, 0.0, 0.0, 1.0);
}
vec4 quatAxisAngle(vec3 axis, float angle) {
  float h = angle * 0.5;
  float s = sin(h);
  return vec4(axis * s, cos(h));
}
mat3 quatMatrix(vec4 q) {
  float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z, xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return mat3(vec3(1.0 - 2.0 * (yy + zz), 2.0 * (xy + wz), 2.0 * (xz - wy)),
              vec3(2.0 * (xy - wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz + wx)),
              vec3(2.0 * (xz + wy), 2.0 * (yz - wx), 1.0 - 2.0 * (xx + yy)));
}
// m[j][i] is row i of column j, as the CPU's m(i, j).
vec4 quatFromMatrix(mat3 m) {
  float m00 = m[0][0], m11 = m[1][1], m22 = m[2][2];
  float tr = m00 + m11 + m22;
  vec4 q;  // (x, y, z, w)
  if (tr >= m00 && tr >= m11 && tr >= m22) {
    float s = sqrt(max(tr + 1.0, 0.0)) * 2.0;
    if (s < 1e-12) return vec4(0.0, 0.0, 0.0, 1.0);
    q = vec4((m[1][2] - m[2][1]) / s, (m[2][0] - m[0][2]) / s, (m[0][1] - m[1][0]) / s, 0.25 * s);
  } else if (m00 >= m11 && m00 >= m22) {
    float s = sqrt(max(1.0 + m00 - m11 - m22, 0.0)) * 2.0;
    if (s < 1e-12) return vec4(0.0, 0.0, 0.0, 1.0);
    q = vec4(0.25 * s, (m[1][0] + m[0][1]) / s, (m[2][0] + m[0][2]) / s, (m[1][2] - m[2][1]) / s);
  } else if (m11 >= m22) {
    float s = sqrt(max(1.0 + m11 - m00 - m22, 0.0)) * 2.0;
    if (s < 1e-12) return vec4(0.0, 0.0, 0.0, 1.0);
    q = vec4((m[1][0] + m[0][1]) / s, 0.25 * s, (m[2][1] + m[1][2]) / s, (m[2][0] - m[0][2]) / s);
  } else {
    float s = sqrt(max(1.0 + m22 - m00 - m11, 0.0)) * 2.0;
    if (s < 1e-12) return vec4(0.0, 0.0, 0.0, 1.0);
    q = vec4((m[2][0] + m[0][2]) / s, (m[2][1] + m[1][2]) / s, 0.25 * s, (m[0][1] - m[1][0]) / s);
  }
  return quatNormalized(q);
}

// --- The symmetric eigenproblem (core/sym_eigen3.hpp) ---
float nullVector(mat3 s, float lambda, out vec3 v) {
  vec3 r0 = vec3(s[0][0] - lambda, s[1][0], s[2][0]);
  vec3 r1 = vec3(s[0][1], s[1][1] - lambda, s[2][1]);
  vec3 r2 = vec3(s[0][2], s[1][2], s[2][2] - lambda);
  vec3 c01 = cross(r0, r1), c02 = cross(r0, r2), c12 = cross(r1, r2);
  float n01 = dot(c01, c01), n02 = dot(c02, c02), n12 = dot(c12, c12);
  if (n01 >= n02 && n01 >= n12) { v = c01; return n01; }
  if (n02 >= n12) { v = c02; return n02; }
  v = c12;
  return n12;
}
vec3 anyOrthogonal(vec3 v) {
  vec3 a = abs(v.x) < abs(v.y) ? (abs(v.x) < abs(v.z) ? vec3(1, 0, 0) : vec3(0, 0, 1))
                               : (abs(v.y) < abs(v.z) ? vec3(0, 1, 0) : vec3(0, 0, 1));
  return normalize(cross(v, a));
}
// Largest eigenvalue (values.x; values descending) and its unit vector.
vec3 symmetricEigen(mat3 s, out vec3 maxVector) {
  float a00 = s[0][0], a11 = s[1][1], a22 = s[2][2];
  float a01 = 0.5 * (s[1][0] + s[0][1]), a02 = 0.5 * (s[2][0] + s[0][2]), a12 = 0.5 * (s[2][1] + s[1][2]);
  mat3 m = mat3(vec3(a00, a01, a02), vec3(a01, a11, a12), vec3(a02, a12, a22));
  float p1 = a01 * a01 + a02 * a02 + a12 * a12;
  float q = (a00 + a11 + a22) / 3.0;
  float b00 = a00 - q, b11 = a11 - q, b22 = a22 - q;
  float p2 = b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * p1;
  float p = sqrt(p2 / 6.0);
  float scale = abs(q) + p;
  if (!(p > 1e-7 * scale) || p == 0.0) {
    maxVector = vec3(1, 0, 0);
    return vec3(q);
  }
  mat3 b = mat3(vec3(b00 / p, a01 / p, a02 / p), vec3(a01 / p, b11 / p, a12 / p), vec3(a02 / p, a12 / p, b22 / p));
  float r = clamp(determinant(b) / 2.0, -1.0, 1.0);
  float phi = acos(r) / 3.0;
  float e1 = q + 2.0 * p * cos(phi);
  float e3 = q + 2.0 * p * cos(phi + 2.0943951023931954923);
  float e2 = clamp(3.0 * q - e1 - e3, e3, e1);
  vec3 v;
  float n2 = nullVector(m, e1, v);
  float gapScale = p * p;
  if (n2 > 1e-8 * gapScale * gapScale) {
    maxVector = v / sqrt(n2);
  } else {
    vec3 w;
    float m2 = nullVector(m, e3, w);
    maxVector = m2 > 0.0 ? anyOrthogonal(w / sqrt(m2)) : vec3(1, 0, 0);
  }
  return vec3(e1, e2, e3);
}

bool invert3(mat3 m, out mat3 inverse) {
  vec3 r0 = cross(m[1], m[2]), r1 = cross(m[2], m[0]), r2 = cross(m[0], m[1]);
  float det = dot(m[0], r0);
  float scale = length(m[0]) * length(m[1]) * length(m[2]);
  inverse = mat3(1.0);
  if (!(abs(det) > 1e-12 * scale) || scale == 0.0) return false;
  float inv = 1.0 / det;
  inverse = transpose(mat3(r0 * inv, r1 * inv, r2 * inv));
  return true;
}

#include "rotation.glsl"
