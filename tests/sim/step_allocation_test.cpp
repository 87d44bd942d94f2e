// A step without a cut allocates nothing (CPU-speed issue: no allocation
// inside a step): every buffer a step needs is kept between steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "csmfrac/mesh_io.hpp"
#include "csmfrac/world.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// Counting replacements of the global allocation functions (for this test
// binary; they only count while g_counting is set).
void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
// The nothrow forms too (std::stable_sort's buffer uses them): left to the
// runtime, they would allocate with its new and free here with std::free,
// a mismatch AddressSanitizer reports.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return ::operator new(size, tag); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace csmfrac {
namespace {

long allocationsInSteps(World& world, int steps) {
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < steps; ++i) world.step();
  g_counting = false;
  return g_allocations.load();
}

// Each world is a cantilever sagging under gravity (test::heldBarSettings):
// nothing breaks, so no step has a reason to allocate.
TEST(WorldSteps, AStepAllocatesNothingGaussSeidel) {
  World world(test::gridBox({0, 0, 0}, {1, 0.25, 0.25}, 16, 4, 4),
              test::heldBarSettings(SweepType::GaussSeidel, 10));
  allocationsInSteps(world, 3);  // first steps size the buffers
  EXPECT_EQ(allocationsInSteps(world, 10), 0);
}

// Big enough (2601 clusters) for the Jacobi sweep to use both threads; 14
// iterations, so that its Chebyshev acceleration (from the 11th) runs too.
TEST(WorldSteps, AStepAllocatesNothingJacobi) {
  World world(test::gridBox({0, 0, 0}, {1, 1, 0.5}, 16, 16, 8),
              test::heldBarSettings(SweepType::Jacobi, 14, 2));
  allocationsInSteps(world, 3);
  EXPECT_EQ(allocationsInSteps(world, 10), 0);
}

// Big enough (9375 clusters) for the coloured sweep to use both threads;
// its colouring is made in the first step and then only read.
TEST(WorldSteps, AStepAllocatesNothingColoredGaussSeidel) {
  World world(test::gridBox({0, 0, 0}, {1, 1, 0.6}, 24, 24, 14),
              test::heldBarSettings(SweepType::ColoredGaussSeidel, 10, 2));
  allocationsInSteps(world, 3);
  EXPECT_EQ(allocationsInSteps(world, 10), 0);
}

}  // namespace
}  // namespace csmfrac
