// Fitting the parallax-aware VMM of one spatial region (Sec. 4.1-4.3, Sec. 5): weighted EM with
// MAP priors, chi-square split and merge, incremental updates on sufficient statistics, sample
// reprojection to the reference point. The field (kd-tree) calls only what is declared here.
// This is the contract between the fitting code and the field; members and functions may be
// added, but what is declared here keeps its meaning.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/training_sample.h"
#include "guiding/vmm.h"

namespace guiding {

struct FitConfig {
    int initialLobes = 16;            // spherical Fibonacci initialisation (Sec. 5)
    int maxLobes = kMaxLobes;         // split never exceeds this
    float splitThreshold = 0.5f;      // t_split (Sec. 4.1)
    float mergeThreshold = 0.025f;    // t_merge (Sec. 4.1)
    bool splitAndMerge = true;        // off: plain weighted EM (the baseline of Fig. 2)
    bool parallax = true;             // Sec. 4.3 reprojection + warping
    float weightPrior = 0.01f;        // pi_prior (Eq. 37)
    float meanCosinePrior = 0.0f;     // rbar_prior (Eq. 37)
    float priorSampleCount = 0.2f;    // N_prior (Eq. 37)
    float relativeLogLikelihoodThreshold = 0.005f;  // EM stopping criterion
    int maxEmIterations = 100;
    float subdivisionDecay = 0.25f;   // alpha of Eq. 30
};

// Everything a region keeps between iterations: the mixture, the per-lobe sufficient
// statistics of the incremental scheme (Eq. 28-29) and what parallax needs.
struct RegionFitState;  // defined in region_fit_state.h (owned by the fitting code)

// Bounds of the region in world space (used to draw the 3 random merge-check points, Sec. 5).
struct RegionBounds {
    glm::vec3 lower{0.0f};
    glm::vec3 upper{0.0f};
};

}  // namespace guiding
