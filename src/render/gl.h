// OpenGL declarations for the renderer's sources (the entry points come from libOSMesa).
#pragma once
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
