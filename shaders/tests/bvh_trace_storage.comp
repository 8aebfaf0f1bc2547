// The same as bvh_trace.comp with the BVH read from storage buffers (for the measurement of
// texel against storage buffers, and for devices where storage buffers are faster).
#version 460
#extension GL_GOOGLE_include_directive : require

#define PG_BVH_STORAGE_BUFFERS
#include "shaders/include/bvh_trace_kernel.glsl"
