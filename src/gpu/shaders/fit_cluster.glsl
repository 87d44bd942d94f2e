// One cluster's fit on the positions starting at triple posBase
// (src/sim/shape_match.hpp, fitCluster): the weighted centroid, Apq about
// the first member (fitMoments), and the rotation, warm-started from the
// cluster's last one or cold from Apq. The rotation and the warm flag are
// written back. Shared by the Jacobi fit (fit.comp) and the coloured
// Gauss-Seidel pass (colored.comp).

struct ClusterFit {
  vec3 center;
  vec4 rot;  // (x, y, z, w)
  mat3 apq;
};

ClusterFit fitCluster(uint c, uint posBase) {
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
  // An atomic read: neighbours set their bytes of the same word.
  bool warm = byteOf(atomicOr(warmBytes[c >> 2], 0u), c) != 0u;
  if (warm) {
    vec4 last = vec4(rotations[4u * c + 1u], rotations[4u * c + 2u], rotations[4u * c + 3u], rotations[4u * c]);
    fit.rot = extractRotation(fit.apq, last, pc.warmIterations);
  } else {
    fit.rot = extractRotation(fit.apq, quatFromMatrix(fit.apq), pc.coldIterations);
    atomicOr(warmBytes[c >> 2], 1u << (8u * (c & 3u)));
  }
  rotations[4u * c] = fit.rot.w;
  rotations[4u * c + 1u] = fit.rot.x;
  rotations[4u * c + 2u] = fit.rot.y;
  rotations[4u * c + 3u] = fit.rot.z;
  return fit;
}
