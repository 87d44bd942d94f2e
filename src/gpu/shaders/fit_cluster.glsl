// One cluster's fit on the positions starting at triple posBase
// (src/sim/shape_match.hpp, fitCluster): the weighted centroid, Apq about
// the first member (fitMoments), and the rotation, warm-started from the
// cluster's last one or cold, of Apq (or, compliant, of Apq M:
// rotationSource). With `held`, a warm cluster keeps its rotation. The
// rotation and the warm flag are written back. Shared by the Jacobi fit (fit.comp) and the coloured
// Gauss-Seidel pass (colored.comp).

struct ClusterFit {
  vec3 center;
  vec4 rot;  // (x, y, z, w)
  mat3 apq;
};

mat3 loadMat9(uint at) {
  return mat3(vec3(metric[at], metric[at + 1u], metric[at + 2u]), vec3(metric[at + 3u], metric[at + 4u], metric[at + 5u]),
              vec3(metric[at + 6u], metric[at + 7u], metric[at + 8u]));
}

ClusterFit fitCluster(uint c, uint posBase, bool held) {
  uint begin = offsets[c], end = offsets[c + 1u];
  vec3 r = loadPos(posBase + memberVertex[begin]);
  vec3 sum = vec3(0.0);
  ClusterFit fit;
  fit.apq = mat3(0.0);
  for (uint s = begin; s < end; ++s) {
    vec3 d = (loadPos(posBase + memberVertex[s]) - r) * memberWeight[s];
    vec3 q = loadRest(s);
    sum += d;
    fit.apq[0] += d * q.x;
    fit.apq[1] += d * q.y;
    fit.apq[2] += d * q.z;
  }
  fit.center = r + sum * invTotalWeight[c];
  mat3 source = pc.compliant != 0u ? fit.apq * loadMat9(9u * c) : fit.apq;
  // An atomic read: neighbours set their bytes of the same word.
  bool warm = byteOf(atomicOr(warmBytes[c >> 2], 0u), c) != 0u;
  if (warm) {
    vec4 last = vec4(rotations[4u * c + 1u], rotations[4u * c + 2u], rotations[4u * c + 3u], rotations[4u * c]);
    if (held) {
      fit.rot = last;
      return fit;
    }
    fit.rot = extractRotation(source, last, pc.warmIterations);
  } else {
    fit.rot = extractRotation(source, quatFromMatrix(source), pc.coldIterations);
    atomicOr(warmBytes[c >> 2], 1u << (8u * (c & 3u)));
  }
  rotations[4u * c] = fit.rot.w;
  rotations[4u * c + 1u] = fit.rot.x;
  rotations[4u * c + 2u] = fit.rot.y;
  rotations[4u * c + 3u] = fit.rot.z;
  return fit;
}

// Member slot s's goal: R q + c, or, compliant (MemberGoals), c + R qr + Apq e.
vec3 memberGoal(ClusterFit fit, mat3 rm, uint s) {
  if (pc.compliant == 0u) return rm * loadRest(s) + fit.center;
  vec3 qr = vec3(shapeRest[3u * s], shapeRest[3u * s + 1u], shapeRest[3u * s + 2u]);
  vec3 e = vec3(shapeMoment[3u * s], shapeMoment[3u * s + 1u], shapeMoment[3u * s + 2u]);
  return (rm * qr + fit.center) + fit.apq * e;
}
