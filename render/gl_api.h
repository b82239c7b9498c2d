// The OpenGL entry points the renderer calls, declared as plain functions: the executable's GL
// provider (libOSMesa for headless frames, libGL for a window) defines them. See
// docs/rendering.md for why the provider is chosen at link time and not loaded at run time.
#pragma once
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
