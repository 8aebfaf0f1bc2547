#include "guiding/field_export.h"

#include <cmath>

#include "guiding/vmf_lobe.h"
#include "guiding/vmm_math.h"

namespace guiding {

size_t FieldExport::byteSize() const {
    return sizeof(header) + nodes.size() * sizeof(guiding_layout::GuidingKdNode) +
           regions.size() * sizeof(guiding_layout::GuidingRegion) +
           lobes.size() * sizeof(guiding_layout::GuidingLobe);
}

FieldExport exportField(const Field& field) {
    FieldExport exported;
    const PositionBounds& bounds = field.sceneBounds();
    exported.header.sceneLower = glm::vec4(bounds.lower, 0.0f);
    exported.header.sceneUpper = glm::vec4(bounds.upper, 0.0f);
    exported.header.layoutVersion = GUIDING_LAYOUT_VERSION;

    for (const KdNode& node : field.tree().nodes())
        exported.nodes.push_back({node.axis, node.splitPosition, node.payload, 0u});

    for (const FieldRegion& region : field.regions()) {
        const RegionFitState& fit = region.fit;
        guiding_layout::GuidingRegion packed{};
        packed.referencePoint = glm::vec4(fit.referencePoint, 0.0f);
        packed.firstLobe = static_cast<uint32_t>(exported.lobes.size());
        packed.lobeCount = fit.valid ? static_cast<uint32_t>(fit.mixture.lobeCount) : 0u;
        packed.flags = fit.valid ? GUIDING_REGION_VALID : 0u;
        for (uint32_t k = 0; k < packed.lobeCount; ++k) {
            const VMFMixture& mixture = fit.mixture;
            if (std::isfinite(mixture.distance[k])) packed.flags |= GUIDING_REGION_PARALLAX;
            guiding_layout::GuidingLobe lobe{};
            lobe.meanAndKappa =
                glm::vec4(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k], mixture.kappa[k]);
            lobe.weightAndDistance = glm::vec4(mixture.weight[k], mixture.distance[k], 0.0f, 0.0f);
            exported.lobes.push_back(lobe);
        }
        if (!field.config().fit.parallax) packed.flags &= ~GUIDING_REGION_PARALLAX;
        exported.regions.push_back(packed);
    }
    exported.header.nodeCount = static_cast<uint32_t>(exported.nodes.size());
    exported.header.regionCount = static_cast<uint32_t>(exported.regions.size());
    exported.header.lobeCount = static_cast<uint32_t>(exported.lobes.size());
    return exported;
}

float exportedMixturePdf(const FieldExport& exported, const glm::vec3& position,
                         const glm::vec3& direction) {
    uint32_t node = 0;
    while (exported.nodes[node].axis != GUIDING_NODE_LEAF) {
        const guiding_layout::GuidingKdNode& inner = exported.nodes[node];
        node = inner.payload + (position[inner.axis] < inner.splitPosition ? 0u : 1u);
    }
    const guiding_layout::GuidingRegion& region = exported.regions[exported.nodes[node].payload];
    if ((region.flags & GUIDING_REGION_VALID) == 0) return 0.0f;
    // Rebuild the mixture from the packed lobes and evaluate it with the library's kernels.
    VMFMixture mixture{};
    mixture.lobeCount = static_cast<int32_t>(region.lobeCount);
    for (uint32_t k = 0; k < region.lobeCount; ++k) {
        const guiding_layout::GuidingLobe& lobe = exported.lobes[region.firstLobe + k];
        mixture.meanX[k] = lobe.meanAndKappa.x;
        mixture.meanY[k] = lobe.meanAndKappa.y;
        mixture.meanZ[k] = lobe.meanAndKappa.z;
        mixture.kappa[k] = lobe.meanAndKappa.w;
        mixture.weight[k] = lobe.weightAndDistance.x;
        mixture.distance[k] = lobe.weightAndDistance.y;
    }
    if (region.flags & GUIDING_REGION_PARALLAX)
        mixture = warpMixtureScalar(mixture, glm::vec3(region.referencePoint), position);
    return mixturePdfScalar(mixture, direction);
}

}  // namespace guiding
