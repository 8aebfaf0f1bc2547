// Consistency test of the field lookup on the device (tests/vulkan/guiding_consistency_test.cpp):
// point i -> kd-tree leaf, region and pdf (pgFindGuidingDistribution + pgMixturePdf), reading the
// field through uniform texel buffers (shaders/include/guiding_field.glsl). The _storage twin
// reads it through storage buffers. Layouts: shaders/shared/guiding_test_layout.h.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "shaders/tests/guiding_kdtree_lookup.glsl"
