// Export of a guiding field to flat parameter buffers (shaders/shared/guiding_layout.h), the only
// form in which the field crosses to the shaders: kd-tree nodes, one record per region
// (reference point, lobe range, flags) and all lobes packed region after region.
//
// Also the C++ twins of what the shaders do with the export (shaders/include/guiding_field.glsl):
// tree walk, loading a region into the shared mixture (shaders/shared/vmm_shared.h) and warping
// it. Sampling and the products are the shared functions themselves (pg_shared::pgSampleMixture,
// pgMixturePdf, pgApplyCosineProduct, pgApplyBsdfProduct), called from C++ with the mixture
// exportedDistribution fills as first argument; the conversions below connect them to the
// library's VMFMixture and BsdfApproximation. tests/vulkan/guiding_consistency_test.cpp holds the shaders,
// these twins and the library's scalar references together.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/field.h"
#include "guiding/vmm.h"
#include "guiding/vmm_math.h"
#include "shaders/shared/guiding_layout.h"
#include "shaders/shared/vmm_product_shared.h"
#include "shaders/shared/vmm_shared.h"

namespace guiding {

struct FieldExport {
    guiding_layout::GuidingFieldHeader header{};
    std::vector<guiding_layout::GuidingKdNode> nodes;    // same order as Field::tree().nodes()
    std::vector<guiding_layout::GuidingRegion> regions;  // index = region index of the field
    std::vector<guiding_layout::GuidingLobe> lobes;      // region r: [firstLobe, +lobeCount)

    // Total bytes of the four buffers.
    size_t byteSize() const;
};

// Flattens `field`. Regions without a fitted mixture get lobeCount 0 and no VALID flag.
FieldExport exportField(const Field& field);

// Appends one region record and its lobes (mixture lanes [0, lobeCount), clamped to
// kMaxLobes) to `exported`: VALID if `valid` (an invalid region gets no lobes), PARALLAX if
// `parallax` and some lobe has a finite distance. Updates the header's region and lobe counts.
// exportField is built from this; tests use it to export mixtures of their own.
void appendExportedRegion(FieldExport& exported, const VMFMixture& mixture,
                          const glm::vec3& referencePoint, bool valid, bool parallax);

// Index of the leaf node containing `position` (the walk of pgGuidingFindLeafNode; the export
// must hold at least one node and a valid tree, as exportField produces).
uint32_t exportedLeafNode(const FieldExport& exported, const glm::vec3& position);

// The mixture of region `regionIndex` (< regions.size()) warped to `position` if the region has
// PARALLAX (pgLoadGuidingRegion). Returns false (out.lobeCount 0) if the region is not VALID.
bool exportedRegionDistribution(const FieldExport& exported, uint32_t regionIndex,
                                const glm::vec3& position, pg_shared::PgVmfMixture& out);

// The guiding distribution at `position` as the shaders form it (pgFindGuidingDistribution):
// tree walk, the region's lobes, warp (Eq. 31-32) if the region has PARALLAX. Returns false
// (out.lobeCount 0) for a region without a fitted mixture. regionIndex (optional): the region.
bool exportedDistribution(const FieldExport& exported, const glm::vec3& position,
                          pg_shared::PgVmfMixture& out, uint32_t* regionIndex = nullptr);

// pg_shared::pgMixturePdf of exportedDistribution at (position, direction); 0 for a region
// without a fitted mixture.
float exportedMixturePdf(const FieldExport& exported, const glm::vec3& position,
                         const glm::vec3& direction);

// ---- Conversions between the library and the shared structs ---------------------------------

// Lanes [0, lobeCount) (clamped to kMaxLobes) with their weight, kappa, mean and distance.
pg_shared::PgVmfMixture toSharedMixture(const VMFMixture& mixture);
// The inverse; lanes >= lobeCount become padding (weight 0, kappa 0, mean (0,0,1), +inf).
VMFMixture fromSharedMixture(const pg_shared::PgVmfMixture& mixture);
pg_shared::PgBsdfApproximation toSharedBsdfApproximation(const BsdfApproximation& bsdf);

}  // namespace guiding
