// guiding_kdtree_lookup.comp with the field read through storage buffers
// (GUIDING_FIELD_STORAGE_BUFFERS), for the consistency test and the texel-vs-storage measurement.
#version 460
#extension GL_GOOGLE_include_directive : require

#define GUIDING_FIELD_STORAGE_BUFFERS
#include "shaders/tests/guiding_kdtree_lookup.glsl"
