// The device copy of an exported guiding field (guiding/field_export.h): the four buffers that
// shaders/include/guiding_field.glsl reads at set 0, bindings 25-28
// (shaders/shared/guiding_layout.h), their texel views, uploads between frames, and binding
// them into a DescriptorSet.
//
//   GuidingFieldBuffers field(context);             // the empty field: nothing is guided
//   description.bindings += GuidingFieldBuffers::pipelineBindings();
//   field.upload(guiding::exportField(f));          // after every Field::update
//   field.bind(set);                                // again whenever upload() returned true
//
// Each of nodes, regions and lobes is one VkBuffer (storage + uniform texel usage) holding the
// struct array as exportField lays it out, viewed as RGBA32UI (nodes, regions) or RGBA32F
// (lobes); the header is a uniform buffer. Buffers grow (by at least half) and never shrink.
// For the overlapped frame loop (the device renders with one field while the CPU fits the next)
// use two instances.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "guiding/field_export.h"
#include "host/vulkan/compute_pipeline.h"
#include "shaders/shared/guiding_layout.h"

namespace pg::vk {

class DescriptorSet;
class VulkanBuffer;
class VulkanBufferView;
class VulkanContext;

// How a shader declares the field's arrays (guiding_field.glsl: uniform texel buffers, or
// storage buffers with GUIDING_FIELD_STORAGE_BUFFERS).
enum class GuidingFieldAccess { TexelBuffers, StorageBuffers };

// Checks what the shaders rely on: the layout version, counts equal to the array sizes, at
// least one node and one region, node axes in {0, 1, 2, GUIDING_NODE_LEAF}, children after
// their parent and inside the array, leaf payloads below the region count, lobe ranges inside
// the lobe array with at most GUIDING_MAX_LOBES lobes. Returns "" when valid, else the first
// problem, naming the node, region or count.
std::string validateFieldExport(const guiding::FieldExport& exported);

class GuidingFieldBuffers {
public:
    // Creates the buffers holding the empty field (one leaf, one region without a fit): with it
    // pgFindGuidingDistribution returns false everywhere.
    explicit GuidingFieldBuffers(VulkanContext& context);
    ~GuidingFieldBuffers();
    GuidingFieldBuffers(const GuidingFieldBuffers&) = delete;
    GuidingFieldBuffers& operator=(const GuidingFieldBuffers&) = delete;

    // Copies `exported` to the device. Throws std::invalid_argument with validateFieldExport's
    // message for an invalid export, std::runtime_error naming the array, its texel count and
    // maxTexelBufferElements when a texel view would exceed the device limit. Must not run
    // while a submitted command stream reads the buffers (between submitAndWait() calls).
    //   returns true when a buffer or view was recreated (the field grew beyond the capacity):
    //   descriptor sets bound before must be bound again with bind().
    bool upload(const guiding::FieldExport& exported);

    // Points bindings 25-28 of `set` at the buffers: texel views or whole buffers according to
    // the kinds its pipeline declares for them (pipelineBindings). Throws std::runtime_error
    // (DescriptorSet's) when a binding is missing or of another kind.
    void bind(DescriptorSet& set) const;

    // The four bindings to add to a ComputePipelineDescription.
    static std::vector<PipelineBinding> pipelineBindings(
        GuidingFieldAccess access = GuidingFieldAccess::TexelBuffers);

    // The header of the field last uploaded (counts and bounds).
    const guiding_layout::GuidingFieldHeader& header() const { return header_; }
    // Bytes of device memory the four buffers hold (their capacity).
    size_t capacityBytes() const;

private:
    struct TexelArray;
    bool uploadArray(TexelArray& array, const void* data, size_t bytes, const char* name);

    VulkanContext& context_;
    guiding_layout::GuidingFieldHeader header_{};
    std::unique_ptr<VulkanBuffer> headerBuffer_;
    std::unique_ptr<TexelArray> nodes_, regions_, lobes_;
};

}  // namespace pg::vk
