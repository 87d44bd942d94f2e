// TinyGLTF as csmfrac uses it: no image loading or writing (its glTF has no
// textures), and in a namespace of its own, so that a program linking
// libcsmfrac.a with its own TinyGLTF (of another version or settings) gets
// no duplicate or mixed-up symbols. Every file that uses TinyGLTF includes
// it through here, so all of them see the declarations that
// src/io/tinygltf_impl.cpp compiles; they write `tinygltf::`.
#pragma once

#define tinygltf csmfrac_tinygltf
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
