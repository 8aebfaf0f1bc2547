#include "guiding/field_export.h"

#include <algorithm>
#include <cmath>

namespace guiding {

// The shader layout's constants are the library's (the layout's sizes and offsets are
// static_asserted in guiding_layout.h itself).
static_assert(GUIDING_MAX_LOBES == kMaxLobes);
static_assert(GUIDING_NODE_LEAF == KdNode::kLeaf);

size_t FieldExport::byteSize() const {
    return sizeof(header) + nodes.size() * sizeof(guiding_layout::GuidingKdNode) +
           regions.size() * sizeof(guiding_layout::GuidingRegion) +
           lobes.size() * sizeof(guiding_layout::GuidingLobe);
}

void appendExportedRegion(FieldExport& exported, const VMFMixture& mixture,
                          const glm::vec3& referencePoint, bool valid, bool parallax) {
    guiding_layout::GuidingRegion packed{};
    packed.referencePoint = glm::vec4(referencePoint, 0.0f);
    packed.firstLobe = static_cast<uint32_t>(exported.lobes.size());
    packed.lobeCount =
        valid ? static_cast<uint32_t>(std::clamp<int32_t>(mixture.lobeCount, 0, kMaxLobes)) : 0u;
    packed.flags = valid ? GUIDING_REGION_VALID : 0u;
    for (uint32_t k = 0; k < packed.lobeCount; ++k) {
        if (parallax && std::isfinite(mixture.distance[k])) packed.flags |= GUIDING_REGION_PARALLAX;
        guiding_layout::GuidingLobe lobe{};
        lobe.meanAndKappa =
            glm::vec4(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k], mixture.kappa[k]);
        lobe.weightAndDistance = glm::vec4(mixture.weight[k], mixture.distance[k], 0.0f, 0.0f);
        exported.lobes.push_back(lobe);
    }
    exported.regions.push_back(packed);
    exported.header.regionCount = static_cast<uint32_t>(exported.regions.size());
    exported.header.lobeCount = static_cast<uint32_t>(exported.lobes.size());
}

FieldExport exportField(const Field& field) {
    FieldExport exported;
    const PositionBounds& bounds = field.sceneBounds();
    exported.header.sceneLower = glm::vec4(bounds.lower, 0.0f);
    exported.header.sceneUpper = glm::vec4(bounds.upper, 0.0f);
    exported.header.layoutVersion = GUIDING_LAYOUT_VERSION;

    for (const KdNode& node : field.tree().nodes())
        exported.nodes.push_back({node.axis, node.splitPosition, node.payload, 0u});
    exported.header.nodeCount = static_cast<uint32_t>(exported.nodes.size());

    for (const FieldRegion& region : field.regions()) {
        appendExportedRegion(exported, region.fit.mixture, region.fit.referencePoint,
                             region.fit.valid, field.config().fit.parallax);
    }
    return exported;
}

uint32_t exportedLeafNode(const FieldExport& exported, const glm::vec3& position) {
    uint32_t node = 0;
    while (exported.nodes[node].axis != GUIDING_NODE_LEAF) {
        const guiding_layout::GuidingKdNode& inner = exported.nodes[node];
        node = inner.payload + (position[inner.axis] < inner.splitPosition ? 0u : 1u);
    }
    return node;
}

bool exportedRegionDistribution(const FieldExport& exported, uint32_t regionIndex,
                                const glm::vec3& position, pg_shared::PgVmfMixture& out) {
    out.lobeCount = 0u;
    const guiding_layout::GuidingRegion& region = exported.regions[regionIndex];
    if ((region.flags & GUIDING_REGION_VALID) == 0) return false;
    // pgLoadGuidingRegion: the lobes, then the warp (Eq. 31-32).
    out.lobeCount = std::min<uint32_t>(region.lobeCount, GUIDING_MAX_LOBES);
    for (uint32_t k = 0; k < out.lobeCount; ++k) {
        const guiding_layout::GuidingLobe& lobe = exported.lobes[region.firstLobe + k];
        out.lobes[k] = pg_shared::pgUnpackGuidingLobe(lobe.meanAndKappa, lobe.weightAndDistance);
    }
    if (region.flags & GUIDING_REGION_PARALLAX) {
        pg_shared::pgWarpMixture(out, glm::vec3(region.referencePoint), position);
    }
    return true;
}

bool exportedDistribution(const FieldExport& exported, const glm::vec3& position,
                          pg_shared::PgVmfMixture& out, uint32_t* regionIndex) {
    const uint32_t index = exported.nodes[exportedLeafNode(exported, position)].payload;
    if (regionIndex) *regionIndex = index;
    return exportedRegionDistribution(exported, index, position, out);
}

float exportedMixturePdf(const FieldExport& exported, const glm::vec3& position,
                         const glm::vec3& direction) {
    pg_shared::PgVmfMixture mixture;
    if (!exportedDistribution(exported, position, mixture)) return 0.0f;
    return pg_shared::pgMixturePdf(mixture, direction);
}

pg_shared::PgVmfMixture toSharedMixture(const VMFMixture& mixture) {
    pg_shared::PgVmfMixture shared;
    shared.lobeCount = static_cast<uint32_t>(std::clamp<int32_t>(mixture.lobeCount, 0, kMaxLobes));
    for (int k = 0; k < kMaxLobes; ++k) {
        // Every lane is written (padding too) so that copies never read indeterminate values.
        shared.lobes[k] = pg_shared::pgMakeVmfLobe(
            glm::vec3(mixture.meanX[k], mixture.meanY[k], mixture.meanZ[k]), mixture.kappa[k],
            mixture.weight[k], mixture.distance[k]);
    }
    return shared;
}

VMFMixture fromSharedMixture(const pg_shared::PgVmfMixture& mixture) {
    VMFMixture result;
    result.lobeCount = static_cast<int32_t>(std::min<uint32_t>(mixture.lobeCount, kMaxLobes));
    for (int k = 0; k < result.lobeCount; ++k) {
        const pg_shared::PgVmfLobe& lobe = mixture.lobes[k];
        setLobe(result, k, VMFLobe{lobe.mean, lobe.kappa, lobe.weight}, lobe.distance);
    }
    return result;
}

pg_shared::PgBsdfApproximation toSharedBsdfApproximation(const BsdfApproximation& bsdf) {
    pg_shared::PgBsdfApproximation shared;
    shared.normal = bsdf.normal;
    shared.diffuseWeight = bsdf.diffuseWeight;
    shared.glossyMean = bsdf.glossy.mean;
    shared.glossyKappa = bsdf.glossy.kappa;
    shared.glossyWeight = bsdf.glossy.weight;
    return shared;
}

}  // namespace guiding
