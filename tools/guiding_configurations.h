// Named guiding configurations that the benchmark (bench_guided_render) and the evaluation
// program (pg_evaluate) run: each is a name and how it changes RenderOptions, starting from the
// renderer's defaults (unguided). Three sets:
//   knobs:  one knob that trades speed for accuracy changed at a time from "guided (defaults)";
//   ladder: the paper's Fig. 8 ladder, each step adding one feature to the one before:
//           Li (radiance only, no parallax, no split/merge, no NEE-aware training) -> +parallax
//           -> +split/merge -> +cos (cosine product) -> +product (BSDF product) -> +NEE;
//   table1: the paper's Table 1, incremental (Sec. 4.2) vs exponential (Mueller et al. 2017)
//           training, everything else at the defaults.
// Header-only: tools/*.cpp are one executable each.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "host/render_options.h"

namespace pg::tools {

struct GuidingConfiguration {
    std::string name;
    std::function<void(RenderOptions&)> apply;
};

namespace configuration_detail {

inline std::function<void(RenderOptions&)> guided(
    std::function<void(GuidingOptions&)> change = nullptr) {
    return [change](RenderOptions& options) {
        options.guiding.enabled = true;
        if (change) change(options.guiding);
    };
}

// The Fig. 8 ladder's first rung: guiding by the incident radiance alone, as the early VMM
// guiding did (no parallax, plain weighted EM without split/merge, no NEE-aware weighting).
inline void ladderBase(GuidingOptions& g) {
    g.product = GuidingProduct::Radiance;
    g.field.fit.parallax = false;
    g.field.fit.splitAndMerge = false;
    g.neeAwareTraining = false;
}

}  // namespace configuration_detail

inline std::vector<GuidingConfiguration> knobConfigurations() {
    using configuration_detail::guided;
    return {
        {"unguided", [](RenderOptions&) {}},
        {"guided (defaults)", guided()},
        {"product radiance", guided([](auto& g) { g.product = GuidingProduct::Radiance; })},
        {"product bsdf", guided([](auto& g) { g.product = GuidingProduct::Bsdf; })},
        // The BSDF product with the cosine product's alpha (its own default is 0.25).
        {"product bsdf alpha 0.5", guided([](auto& g) {
             g.product = GuidingProduct::Bsdf;
             g.bsdfSelectionProbability = 0.5f;
         })},
        {"alpha 0.25", guided([](auto& g) { g.bsdfSelectionProbability = 0.25f; })},
        {"alpha 0.75", guided([](auto& g) { g.bsdfSelectionProbability = 0.75f; })},
        {"train 8 spp", guided([](auto& g) { g.trainingSamplesPerPixel = 8; })},
        {"train 128 spp", guided([](auto& g) { g.trainingSamplesPerPixel = 128; })},
        {"max lobes 4", guided([](auto& g) {
             g.field.fit.maxLobes = 4;
             g.field.fit.initialLobes = 4;
         })},
        {"max lobes 8", guided([](auto& g) {
             g.field.fit.maxLobes = 8;
             g.field.fit.initialLobes = 8;
         })},
        {"split 2.0", guided([](auto& g) { g.field.fit.splitThreshold = 2.0f; })},
        {"split significance 0", guided([](auto& g) { g.field.fit.splitSignificance = 0.0f; })},
        {"split significance 1", guided([](auto& g) { g.field.fit.splitSignificance = 1.0f; })},
        {"weight prior 0.001", guided([](auto& g) { g.field.fit.weightPrior = 0.001f; })},
        // First fits keep the lobes their initialisation left without data (lobe_pruning.h).
        {"prune 0", guided([](auto& g) { g.field.fit.pruneShare = 0.0f; })},
        // Updates iterate wEM to convergence (the default takes one incremental EM step).
        {"EM steps 0", guided([](auto& g) { g.field.fit.incrementalEmSteps = 0; })},
        {"merge 0.1", guided([](auto& g) { g.field.fit.mergeThreshold = 0.1f; })},
        {"tree 4k", guided([](auto& g) { g.field.splitSampleThreshold = 4096; })},
        {"tree 128k", guided([](auto& g) { g.field.splitSampleThreshold = 131072; })},
        {"NEE-aware off", guided([](auto& g) { g.neeAwareTraining = false; })},
        {"exponential",
         guided([](auto& g) { g.field.scheme = guiding::TrainingScheme::Exponential; })},
        {"parallax off", guided([](auto& g) { g.field.fit.parallax = false; })},
        {"splatting off", guided([](auto& g) { g.field.spatialSplatting = false; })},
    };
}

inline std::vector<GuidingConfiguration> ladderConfigurations() {
    using configuration_detail::guided;
    using configuration_detail::ladderBase;
    return {
        {"unguided", [](RenderOptions&) {}},
        {"Li", guided([](auto& g) { ladderBase(g); })},
        {"+parallax", guided([](auto& g) {
             ladderBase(g);
             g.field.fit.parallax = true;
         })},
        {"+split/merge", guided([](auto& g) {
             ladderBase(g);
             g.field.fit.parallax = true;
             g.field.fit.splitAndMerge = true;
         })},
        {"+cos", guided([](auto& g) {
             ladderBase(g);
             g.field.fit.parallax = true;
             g.field.fit.splitAndMerge = true;
             g.product = GuidingProduct::Cosine;
         })},
        {"+product", guided([](auto& g) {
             ladderBase(g);
             g.field.fit.parallax = true;
             g.field.fit.splitAndMerge = true;
             g.product = GuidingProduct::Bsdf;
         })},
        {"+NEE", guided([](auto& g) {
             ladderBase(g);
             g.field.fit.parallax = true;
             g.field.fit.splitAndMerge = true;
             g.product = GuidingProduct::Bsdf;
             g.neeAwareTraining = true;
         })},
    };
}

inline std::vector<GuidingConfiguration> table1Configurations() {
    using configuration_detail::guided;
    return {
        {"unguided", [](RenderOptions&) {}},
        {"incremental", guided()},
        {"exponential",
         guided([](auto& g) { g.field.scheme = guiding::TrainingScheme::Exponential; })},
    };
}

// Every configuration of the three sets once (by name, in set order).
inline std::vector<GuidingConfiguration> allConfigurations() {
    std::vector<GuidingConfiguration> all;
    for (const auto& set : {knobConfigurations(), ladderConfigurations(), table1Configurations()}) {
        for (const GuidingConfiguration& configuration : set) {
            bool known = false;
            for (const GuidingConfiguration& existing : all)
                known = known || existing.name == configuration.name;
            if (!known) all.push_back(configuration);
        }
    }
    return all;
}

}  // namespace pg::tools
