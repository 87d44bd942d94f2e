// TinyGLTF (Debian's libtinygltf-dev) is a header library: its code is
// compiled here, once, with the settings of io/tinygltf.hpp. So the library
// and its installed package need no TinyGLTF at link time.
#define TINYGLTF_IMPLEMENTATION
#include "io/tinygltf.hpp"
