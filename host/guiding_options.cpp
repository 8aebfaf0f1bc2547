#include "host/guiding_options.h"

#include <cmath>
#include <sstream>

namespace pg {

const char* guidingProductName(GuidingProduct product) {
    switch (product) {
        case GuidingProduct::Radiance:
            return "radiance";
        case GuidingProduct::Cosine:
            return "cosine";
        case GuidingProduct::Bsdf:
            return "bsdf";
    }
    return "unknown";
}

bool parseGuidingProduct(const std::string& name, GuidingProduct* product) {
    for (GuidingProduct candidate :
         {GuidingProduct::Radiance, GuidingProduct::Cosine, GuidingProduct::Bsdf}) {
        if (name == guidingProductName(candidate)) {
            *product = candidate;
            return true;
        }
    }
    return false;
}

const char* trainingEndName(TrainingEnd end) {
    switch (end) {
        case TrainingEnd::NotRun:
            return "none";
        case TrainingEnd::SppBudget:
            return "spp";
        case TrainingEnd::TimeBudget:
            return "time";
        case TrainingEnd::Cancelled:
            return "cancelled";
    }
    return "unknown";
}

std::string validateGuidingOptions(const GuidingOptions& options) {
    std::ostringstream problem;
    if (options.trainingSamplesPerPixel < 0) {
        problem << "training samples per pixel " << options.trainingSamplesPerPixel
                << " must be >= 0";
    } else if (options.samplesPerIteration < 1) {
        problem << "samples per training iteration " << options.samplesPerIteration
                << " must be >= 1";
    } else if (!std::isfinite(options.trainingTimeSeconds) || options.trainingTimeSeconds < 0.0) {
        problem << "training time " << options.trainingTimeSeconds
                << " s must be finite and >= 0 (0: none)";
    } else if (!(options.trainingShareOfTotalTime > 0.0 &&
                 options.trainingShareOfTotalTime < 1.0)) {
        problem << "training share of the total time " << options.trainingShareOfTotalTime
                << " must be in (0, 1)";
    } else if (options.neeBurnInSamplesPerPixel < 0) {
        problem << "NEE burn-in samples per pixel " << options.neeBurnInSamplesPerPixel
                << " must be >= 0";
    } else if (!(options.bsdfSelectionProbability <= 1.0f) ||
               (options.bsdfSelectionProbability >= 0.0f &&
                options.bsdfSelectionProbability < 1e-3f)) {
        // alpha = 0 would leave directions the guide misses with zero density: biased (Eq. 3
        // needs a defensive strategy); alpha = 1 is plain BSDF sampling, allowed for comparisons.
        problem << "BSDF selection probability " << options.bsdfSelectionProbability
                << " must be in [0.001, 1] (negative: the paper's default)";
    } else if (options.product != GuidingProduct::Radiance &&
               options.product != GuidingProduct::Cosine &&
               options.product != GuidingProduct::Bsdf) {
        problem << "unknown guiding product " << static_cast<uint32_t>(options.product);
    } else if (!std::isfinite(options.field.fit.splitThreshold) ||
               !(options.field.fit.splitThreshold > 0.0f)) {
        problem << "split threshold " << options.field.fit.splitThreshold
                << " must be finite and > 0";
    } else if (!std::isfinite(options.field.fit.mergeThreshold) ||
               options.field.fit.mergeThreshold < 0.0f) {
        problem << "merge threshold " << options.field.fit.mergeThreshold
                << " must be finite and >= 0";
    } else {
        const std::string field = guiding::validateFieldConfig(options.field);
        if (!field.empty()) problem << "guiding field: " << field;
    }
    return problem.str();
}

}  // namespace pg
