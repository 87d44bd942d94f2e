// GLB bytes read back with TinyGLTF, for the tests of what csmfrac writes.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "io/tinygltf.hpp"

namespace csmfrac::test {

// The model in `bytes`; a test failure (with TinyGLTF's message) and
// false when TinyGLTF cannot read it.
inline bool loadGlb(const std::string& bytes, tinygltf::Model& model) {
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              unsigned(bytes.size()));
  EXPECT_TRUE(ok) << err;
  return ok;
}

}  // namespace csmfrac::test
