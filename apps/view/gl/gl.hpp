// OpenGL 3.3 core as libGL exports it (Mesa through libglvnd exports every core entry point), and GLFW without
// its own GL header.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
