// The rotation extraction of src/core/rotation_extraction.hpp (Müller et al.
// 2016 with Newton scaling and half turns), step for step; see there for
// why each branch exists. Returns the updated quaternion (x, y, z, w).
float traceRtA(mat3 r, mat3 a) { return dot(r[0], a[0]) + dot(r[1], a[1]) + dot(r[2], a[2]); }

vec4 extractRotation(mat3 source, vec4 q, int maxIterations) {
  const float tolerance = 1e-6;
  float scale = 0.0;
  for (int j = 0; j < 3; ++j) scale += abs(source[j].x) + abs(source[j].y) + abs(source[j].z);
  if (!(scale > 1e-30)) return q;
  mat3 a = source * (1.0 / scale);
  const float guard = 1e-9, minorEps = 1e-6, slack = 1e-4;
  const float kHalfTurn = 3.14159265358979323846, kMaxStep = 1.5707963267948966;
  int halfTurns = 0;
  int iterations = 0;
  for (int guardLoop = 0; guardLoop < 1024; ++guardLoop) {
    mat3 r = quatMatrix(q);
    vec3 g = cross(r[0], a[0]) + cross(r[1], a[1]) + cross(r[2], a[2]);
    float tr = traceRtA(r, a);
    mat3 n = outerProduct(a[0], r[0]) + outerProduct(a[1], r[1]) + outerProduct(a[2], r[2]);
    float s00 = n[0][0], s11 = n[1][1], s22 = n[2][2];
    float s01 = 0.5 * (n[1][0] + n[0][1]), s02 = 0.5 * (n[2][0] + n[0][2]), s12 = 0.5 * (n[2][1] + n[1][2]);
    {
      float a01 = abs(s01), a02 = abs(s02), a12 = abs(s12);
      float lower = min(min(tr - s00 - a01 - a02, tr - s11 - a01 - a12), tr - s22 - a02 - a12);
      if (lower > minorEps && dot(g, g) < tolerance * tolerance * lower * lower) return q;
    }
    mat3 h = mat3(vec3(tr - s00, -s01, -s02), vec3(-s01, tr - s11, -s12), vec3(-s02, -s12, tr - s22));
    mat3 hInv;
    bool positive = h[0][0] > minorEps && h[0][0] * h[1][1] - s01 * s01 > minorEps * minorEps &&
                    determinant(h) > minorEps * minorEps * minorEps && invert3(h, hInv);
    if (!positive && halfTurns < 4) {
      vec3 axis;
      vec3 values = symmetricEigen(mat3(vec3(s00, s01, s02), vec3(s01, s11, s12), vec3(s02, s12, s22)), axis);
      if (values.x > tr + slack) {
        if (iterations >= maxIterations) return q;
        q = quatNormalized(quatMul(quatAxisAngle(axis, kHalfTurn), q));
        ++halfTurns;
        ++iterations;
        continue;
      }
    }
    vec3 omega = positive ? hInv * g : g / (abs(tr) + guard);
    float w = length(omega);
    if (w < tolerance) return q;
    if (iterations >= maxIterations) return q;
    if (positive && w <= 0.25) {
      vec3 v = omega * 0.5;
      q = quatNormalized(quatMul(vec4(v, 1.0), q));
      if (++iterations >= maxIterations) return q;
      continue;
    }
    vec3 axis = omega / w;
    w = w > kMaxStep ? kMaxStep : w;
    vec4 next = quatNormalized(quatMul(quatAxisAngle(axis, w), q));
    for (int halving = 0; halving < 12; ++halving) {
      if (traceRtA(quatMatrix(next), a) >= tr) break;
      w *= 0.5;
      next = quatNormalized(quatMul(quatAxisAngle(axis, w), q));
    }
    q = next;
    if (++iterations >= maxIterations) return q;
  }
  return q;
}
