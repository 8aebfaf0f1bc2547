// Traces a buffer of rays through the scene's BVH read from uniform texel buffers (the
// traversal the path tracer uses): shaders/include/bvh_trace_kernel.glsl.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "shaders/include/bvh_trace_kernel.glsl"
