#include "host/render_fingerprint.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "guiding/fnv1a_hash.h"

namespace pg {
namespace {

// Feeds lengths before contents, so that ("ab", "c") and ("a", "bc") hash differently.
class FingerprintHash {
public:
    template <typename T>
    void vector(const std::vector<T>& values) {
        const uint64_t count = values.size();
        hash_.add(&count, sizeof count);
        if (!values.empty()) hash_.add(values.data(), values.size() * sizeof(T));
    }
    void text(const std::string& value) {
        const uint64_t count = value.size();
        hash_.add(&count, sizeof count);
        hash_.add(value.data(), value.size());
    }
    // A file's bytes; `what` names it in the error when it cannot be read.
    void file(const std::string& path, const char* what) {
        std::ifstream stream(path, std::ios::binary);
        if (!stream)
            throw std::runtime_error(path + ": cannot reopen " + what + " to fingerprint it");
        text(std::string((std::istreambuf_iterator<char>(stream)),
                         std::istreambuf_iterator<char>()));
    }
    std::string hex() const {
        char out[17];
        std::snprintf(out, sizeof out, "%016llx",
                      static_cast<unsigned long long>(hash_.value()));
        return out;
    }

private:
    guiding::Fnv1a64 hash_;
};

std::string number(double value) {
    char text[40];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

const char* strategyName(LightingStrategy strategy) {
    switch (strategy) {
        case LightingStrategy::NeeMis: return "nee-mis";
        case LightingStrategy::BsdfSamplingOnly: return "bsdf-only";
        case LightingStrategy::LightSamplingOnly: return "light-only";
    }
    return "?";
}

}  // namespace

std::string sceneFingerprint(const Scene& scene,
                             const std::map<std::string, std::string>& parameters) {
    FingerprintHash hash;
    if (scene.sourcePath.empty() || scene.sourcePath.front() == '<') {
        hash.text(scene.sourcePath);  // the built-in scene ("<built-in>")
    } else {
        hash.file(scene.sourcePath, "the scene file");
    }
    for (const std::string& path : scene.sourceFiles) hash.file(path, "this file of the scene");
    for (const auto& [name, value] : parameters) hash.text(name + "=" + value);
    for (const Mesh& mesh : scene.meshes) {
        hash.vector(mesh.positions);
        hash.vector(mesh.normals);
        hash.vector(mesh.uvs);
        hash.vector(mesh.triangles);
    }
    // Instance placements (hashed only where there are any, so that the fingerprints of scenes
    // without instances stay what they were before instancing).
    if (!scene.instances.empty()) {
        std::vector<glm::mat4> placements;
        for (const Instance& instance : scene.instances) placements.push_back(instance.toWorld);
        hash.vector(placements);
    }
    for (const Image& image : scene.images) hash.vector(image.rgb);
    return hash.hex();
}

Provenance renderSettings(const Scene& scene, const RenderOptions& options) {
    Provenance settings;
    settings["film"] = std::to_string(scene.film.width) + "x" + std::to_string(scene.film.height);
    settings["seed"] =
        std::to_string(options.seed >= 0 ? uint64_t(options.seed) : scene.settings.seed);
    settings["max_depth"] =
        std::to_string(options.maxDepth >= -1 ? options.maxDepth : scene.settings.maxDepth);
    settings["rr"] = (options.russianRoulette < 0 ? scene.settings.russianRoulette
                                                  : options.russianRoulette != 0)
                         ? "on"
                         : "off";
    settings["rr_depth"] = std::to_string(scene.settings.russianRouletteDepth);
    settings["strategy"] = strategyName(options.lightingStrategy);
    const GuidingOptions& g = options.guiding;
    settings["guiding"] = g.enabled ? "on" : "off";
    if (!g.enabled) return settings;
    settings["guide_train_spp"] = g.trainingSamplesPerPixel == kUnboundedTrainingPasses
                                      ? std::string("none")
                                      : std::to_string(g.trainingSamplesPerPixel);
    settings["guide_iteration_spp"] = std::to_string(g.samplesPerIteration);
    settings["guide_product"] = guidingProductName(g.product);
    settings["guide_bsdf_prob"] = number(g.resolvedBsdfSelectionProbability());
    settings["guide_nee_aware"] = g.neeAwareTraining ? "on" : "off";
    settings["guide_nee_burn_in"] = std::to_string(g.neeBurnInSamplesPerPixel);
    settings["guide_overlap"] = g.overlapTraining ? "on" : "off";
    const guiding::FieldConfig& f = g.field;
    settings["guide_tree_threshold"] = std::to_string(f.splitSampleThreshold);
    settings["guide_max_tree_depth"] = std::to_string(f.maxTreeDepth);
    settings["guide_splatting"] = f.spatialSplatting ? "on" : "off";
    settings["guide_splatting_size"] = number(f.splattingRelativeSize);
    settings["guide_scheme"] = std::to_string(uint32_t(f.scheme));
    settings["guide_field_seed"] = std::to_string(f.seed);
    const guiding::FitConfig& fit = f.fit;
    settings["guide_initial_lobes"] = std::to_string(fit.initialLobes);
    settings["guide_max_lobes"] = std::to_string(fit.maxLobes);
    settings["guide_split_threshold"] = number(fit.splitThreshold);
    settings["guide_split_significance"] = number(fit.splitSignificance);
    settings["guide_merge_threshold"] = number(fit.mergeThreshold);
    settings["guide_split_merge"] = fit.splitAndMerge ? "on" : "off";
    settings["guide_parallax"] = fit.parallax ? "on" : "off";
    settings["guide_weight_prior"] = number(fit.weightPrior);
    settings["guide_prune_share"] = number(fit.pruneShare);
    settings["guide_mean_cosine_prior"] = number(fit.meanCosinePrior);
    settings["guide_prior_samples"] = number(fit.priorSampleCount);
    settings["guide_loglik_threshold"] = number(fit.relativeLogLikelihoodThreshold);
    settings["guide_max_em_iterations"] = std::to_string(fit.maxEmIterations);
    settings["guide_incremental_em_steps"] = std::to_string(fit.incrementalEmSteps);
    settings["guide_subdivision_decay"] = number(fit.subdivisionDecay);
    settings["guide_initial_kappa"] = number(fit.initialKappa);
    settings["guide_max_split_rounds"] = std::to_string(fit.maxSplitRounds);
    settings["guide_max_partial_em"] = std::to_string(fit.maxPartialEmIterations);
    settings["guide_merge_check_points"] = std::to_string(fit.mergeCheckPoints);
    return settings;
}

namespace {

// renderSettings as "setting.<key>" entries of `out`.
void addSettings(const Scene& scene, const RenderOptions& options, Provenance& out) {
    for (const auto& [key, value] : renderSettings(scene, options)) out["setting." + key] = value;
}

}  // namespace

Provenance fieldProvenance(const Scene& scene, const std::string& fingerprint,
                           const RenderOptions& options, int trainingPasses) {
    Provenance provenance;
    provenance["scene"] = fingerprint;
    provenance["scene_file"] = scene.sourcePath;
    provenance["training_passes"] = std::to_string(trainingPasses);
    addSettings(scene, options, provenance);
    return provenance;
}

Provenance trainedFieldProvenance(const Scene& scene, const std::string& fingerprint,
                                  const RenderOptions& options, const GuidingStats& training) {
    if (!(options.guiding.trainingTimeSeconds > 0.0 || options.totalTimeSeconds > 0.0))
        return fieldProvenance(scene, fingerprint, options, training.trainingPasses);
    RenderOptions asTrained = options;
    asTrained.guiding.trainingSamplesPerPixel = training.trainingPasses;
    Provenance provenance = fieldProvenance(scene, fingerprint, asTrained, training.trainingPasses);
    provenance["training_time_budget"] = number(training.trainingTimeBudgetSeconds);
    provenance["training_iterations"] = std::to_string(training.trainingIterations);
    return provenance;
}

std::string bytesFingerprint(const std::vector<uint8_t>& bytes) {
    FingerprintHash hash;
    hash.vector(bytes);
    return hash.hex();
}

Provenance shardIdentity(const Scene& scene, const std::string& fingerprint,
                         const RenderOptions& options, const std::string& fieldFingerprint,
                         const std::string& backend, const std::string& simd) {
    Provenance identity;
    addSettings(scene, options, identity);
    identity["scene"] = fingerprint;
    identity["field"] = fieldFingerprint;
    identity["backend"] = backend;
    identity["simd"] = simd;
    identity["info_scene_file"] = scene.sourcePath;
    return identity;
}

std::string formatProvenance(const Provenance& provenance) {
    std::string text;
    for (const auto& [key, value] : provenance) text += key + "=" + value + "\n";
    return text;
}

Provenance parseProvenance(const std::string& text, const std::string& source) {
    Provenance provenance;
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
        ++number;
        if (line.empty()) continue;
        const size_t equals = line.find('=');
        if (equals == std::string::npos || equals == 0) {
            throw std::runtime_error(source + ": provenance line " + std::to_string(number) +
                                     " is not key=value: '" + line + "'");
        }
        provenance[line.substr(0, equals)] = line.substr(equals + 1);
    }
    return provenance;
}

// Settings that later builds added to the provenance, with the value that a field saved before
// them was trained with (what older field files read as, guiding/field_io.cpp).
constexpr std::pair<const char*, const char*> kSettingsAddedLater[] = {
    {"setting.guide_split_significance", "0"},
    {"setting.guide_incremental_em_steps", "0"},
    {"setting.guide_prune_share", "0"},
};

std::string provenanceMismatch(const Provenance& saved, const Provenance& current,
                               const std::string& fieldPath) {
    auto value = [](const Provenance& p, const std::string& key) {
        const auto it = p.find(key);
        if (it != p.end()) return it->second;
        for (const auto& [added, implied] : kSettingsAddedLater)
            if (key == added) return std::string(implied);
        return std::string("(none)");
    };
    if (value(saved, "scene") != value(current, "scene")) {
        return fieldPath + " was trained for another scene (fingerprint " + value(saved, "scene") +
               " of '" + value(saved, "scene_file") + "'; this render's scene is " +
               value(current, "scene") + " of '" + value(current, "scene_file") +
               "'): train it again for this scene";
    }
    std::string differences;
    Provenance keys = saved;
    keys.insert(current.begin(), current.end());
    for (const auto& [key, unused] : keys) {
        if (key.rfind("setting.", 0) != 0) continue;
        const std::string a = value(saved, key), b = value(current, key);
        if (a == b) continue;
        if (!differences.empty()) differences += ", ";
        differences += key.substr(8) + " " + a + " (this render: " + b + ")";
    }
    if (differences.empty()) return "";
    return fieldPath + " was trained with other settings: " + differences +
           "; pass the same options as the training run";
}

}  // namespace pg
