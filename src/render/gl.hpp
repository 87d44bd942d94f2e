// OpenGL 3.3 core entry points. Linked from glvnd's libOpenGL, which exports
// every core function, so no loader is needed.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
