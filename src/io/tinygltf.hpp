// TinyGLTF as csmfrac uses it: no image loading or writing (its glTF has no
// textures). Every file that includes TinyGLTF includes it through here, so
// that all of them see the same declarations as src/io/tinygltf_impl.cpp.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
