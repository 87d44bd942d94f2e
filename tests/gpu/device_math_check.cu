// Compile-only check that the shared math in src/core is valid device code,
// so a CUDA backend can call the very functions the CPU sweeps use.
// Built by ctest (test core_math_compiles_for_device) when nvcc is present.
#include "core/rotation_extraction.hpp"
#include "core/sym_eigen3.hpp"

namespace csmfrac {

__global__ void deviceMathCheck(const Mat3f* a, Quatf* q, float* lambda, Vec3f* normal, int n) {
  int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  extractRotation(a[i], q[i], 3);
  q[i] = coldStartRotation(a[i]) * q[i];
  SymEigen3<float> e = symmetricEigen(a[i]);
  lambda[i] = e.values.x;
  normal[i] = e.maxVector;
}

}  // namespace csmfrac
