// The chi-square goodness-of-fit helper of the BSDF tests (tests/bsdf/chi_square.h) compiled
// into render_tests as well, so that the guided sampler tests use the same, tested statistics
// and quadrature instead of a second copy. Only this translation unit includes the source.
#include "bsdf/chi_square.cpp"
