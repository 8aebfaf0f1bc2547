// Export of a guiding field to flat parameter buffers (shaders/shared/guiding_layout.h), the only
// form in which the field crosses to the shaders: kd-tree nodes, one record per region
// (reference point, lobe range, flags) and all lobes packed region after region.
#pragma once

#include <vector>

#include "guiding/field.h"
#include "shaders/shared/guiding_layout.h"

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

// Evaluates the exported mixture at (position, direction) exactly as a shader would: tree walk,
// warp (Eq. 32), mixture pdf (Eq. 6-7), in plain float. Returns 0 for an invalid region.
// For the consistency tests between the export and the Field.
float exportedMixturePdf(const FieldExport& exported, const glm::vec3& position,
                         const glm::vec3& direction);

}  // namespace guiding
