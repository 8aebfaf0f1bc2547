// Shared fixtures of the guided direction sampler tests (guided_sampler_test.cpp,
// guided_sampler_helpers_test.cpp): a real guiding::Field trained on synthetic samples of a
// three-emitter target, the query point and a tilted shading frame, the materials the sampler
// must handle, and the random numbers of one vertex.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "bsdf/bsdf_test_support.h"
#include "guiding/field.h"
#include "guiding/synthetic_samples.h"
#include "host/bsdf/bsdf.h"
#include "host/cpu/guided_direction_sampler.h"
#include "host/guiding_options.h"
#include "host/surface_interaction.h"

namespace pg::test {

// Three emitters at infinity (no parallax): two above the shading normal used below, one
// below it (so that two-sided materials seen from below and transmission get guided light).
inline guiding::SyntheticTarget guidingTestTarget() {
    guiding::SyntheticTarget target;
    target.emitters.push_back({true, glm::normalize(glm::vec3(0.3f, 0.4f, 0.87f)), 25.0f, 2.0f});
    target.emitters.push_back({true, glm::normalize(glm::vec3(-0.7f, 0.2f, 0.6f)), 60.0f, 1.0f});
    target.emitters.push_back({true, glm::normalize(glm::vec3(0.1f, -0.6f, -0.8f)), 8.0f, 1.0f});
    return target;
}

inline guiding::PositionBounds guidingTestBox() {
    guiding::PositionBounds box;
    box.lower = glm::vec3(0.0f);
    box.upper = glm::vec3(1.0f);
    return box;
}

// A field with a single region (the tree never splits), fitted by two incremental updates on
// 6000 synthetic samples each. Built once per test binary.
inline const guiding::Field& guidingTestField() {
    static const guiding::Field field = [] {
        guiding::FieldConfig config;
        config.splitSampleThreshold = uint64_t(1) << 40;
        config.threads = 1;
        config.seed = 4242;
        guiding::Field trained(guidingTestBox(), config);
        const guiding::SyntheticTarget target = guidingTestTarget();
        for (uint64_t batch = 0; batch < 2; ++batch) {
            trained.addSamples(guiding::generateSyntheticSamples(target, guidingTestBox(), 6000,
                                                                 99, 0.5f, batch * 6000));
            trained.update();
        }
        return trained;
    }();
    return field;
}

inline glm::vec3 guidingQueryPoint() { return glm::vec3(0.45f, 0.55f, 0.5f); }

// A shading normal away from the world axes, so that world and local directions differ.
inline ShadingFrame tiltedShadingFrame() {
    return ShadingFrame::fromNormal(glm::normalize(glm::vec3(0.15f, -0.1f, 0.98f)));
}

struct GuidedTestMaterial {
    std::string name;
    BsdfParams params;
    glm::vec3 woLocal;
};

// Materials with a non-delta component: the sampler guides them.
inline std::vector<GuidedTestMaterial> guidableTestMaterials() {
    const glm::vec3 above = directionFromAngles(0.7f, 0.9f);
    const glm::vec3 below = directionFromAngles(kTestPi - 0.6f, 2.2f);
    std::vector<GuidedTestMaterial> materials;
    BsdfParams diffuse = diffuseParams(Rgb(0.6f, 0.5f, 0.4f));
    materials.push_back({"diffuse one-sided", diffuse, above});
    materials.push_back({"diffuse one-sided, wo below", diffuse, below});
    BsdfParams twoSided = diffuse;
    twoSided.twoSided = true;
    materials.push_back({"diffuse two-sided, wo below", twoSided, below});
    materials.push_back({"rough conductor", conductorParams(true, 0.25f, 0.25f), above});
    materials.push_back(
        {"rough conductor anisotropic", conductorParams(true, 0.12f, 0.35f), above});
    materials.push_back(
        {"rough plastic", plasticParams(true, Rgb(0.4f, 0.3f, 0.2f), 1.5f, 0.2f), above});
    materials.push_back(
        {"smooth plastic", plasticParams(false, Rgb(0.5f, 0.4f, 0.3f), 1.5f), above});
    materials.push_back({"smooth plastic, grazing",
                         plasticParams(false, Rgb(0.5f, 0.4f, 0.3f), 1.5f),
                         directionFromAngles(1.35f, 0.4f)});
    materials.push_back({"rough dielectric, wo outside",
                         dielectricParams(MaterialType::RoughDielectric, 1.5f, 0.3f, 0.3f), above});
    materials.push_back({"rough dielectric, wo inside",
                         dielectricParams(MaterialType::RoughDielectric, 1.5f, 0.3f, 0.3f), below});
    // Mitsuba 3's principled (reflecting, and with spec_trans) and principledthin (reflecting
    // only, and translucent).
    auto principled = [](MaterialType type, float specTrans, float diffTrans) {
        BsdfParams p;
        p.type = type;
        p.reflectance = Rgb(0.7f, 0.5f, 0.3f);
        p.eta1 = 1.5f;
        p.principled = {0.35f, 0.2f, specTrans, 0.3f, 0.4f, 0.2f, 0.1f, 0.5f, 0.4f, 1, 1, 1,
                        0.0f, diffTrans, 1, 1};
        if (type == MaterialType::PrincipledThin) p.principled.metallic = p.principled.clearcoat = 0.0f;
        p.alphaU = p.alphaV = 0.35f * 0.35f;
        return p;
    };
    materials.push_back({"principled", principled(MaterialType::Principled, 0.0f, 0.0f), above});
    materials.push_back({"principled with spec_trans",
                         principled(MaterialType::Principled, 0.6f, 0.0f), above});
    materials.push_back({"principledthin, reflecting only",
                         principled(MaterialType::PrincipledThin, 0.0f, 0.0f), above});
    materials.push_back({"principledthin, translucent, wo below",
                         principled(MaterialType::PrincipledThin, 0.4f, 0.3f), below});
    return materials;
}

// Purely specular materials: the sampler must stay plain BSDF sampling.
inline std::vector<GuidedTestMaterial> pureDeltaTestMaterials() {
    const glm::vec3 above = directionFromAngles(0.7f, 0.9f);
    std::vector<GuidedTestMaterial> materials;
    materials.push_back({"smooth conductor", conductorParams(false, 0.1f, 0.1f), above});
    materials.push_back({"smooth dielectric", dielectricParams(MaterialType::Dielectric, 1.5f),
                         above});
    materials.push_back(
        {"thin dielectric", dielectricParams(MaterialType::ThinDielectric, 1.5f), above});
    materials.push_back({"index-matched rough dielectric",
                         dielectricParams(MaterialType::RoughDielectric, 1.0f, 0.3f, 0.3f),
                         above});
    return materials;
}

inline constexpr GuidingProduct kAllGuidingProducts[] = {
    GuidingProduct::Radiance, GuidingProduct::Cosine, GuidingProduct::Bsdf};
inline constexpr float kTestBsdfSelectionProbabilities[] = {0.25f, 0.5f, 1.0f};

// The random numbers of one vertex's direction choice, all independent.
inline VertexDirectionRandom drawVertexRandom(TestRandom& random) {
    VertexDirectionRandom out;
    out.component = random.uniform();
    out.bsdf = random.uniform2();
    out.guideSelect = random.uniform();
    const float a = random.uniform();
    const float b = random.uniform();
    out.guide = glm::vec3(a, b, random.uniform());
    return out;
}

// The guiding distribution of `material` at the query point for `product` (asserts it exists).
inline guiding::GuidingDistribution vertexDistribution(const GuidedTestMaterial& material,
                                                       const ShadingFrame& frame,
                                                       GuidingProduct product) {
    guiding::GuidingDistribution distribution;
    const bool built = buildVertexGuidingDistribution(guidingTestField(), guidingQueryPoint(),
                                                      material.params, frame, material.woLocal,
                                                      product, &distribution);
    if (!built) ADD_FAILURE() << "no guiding distribution for " << material.name;
    return distribution;
}

}  // namespace pg::test
