#include "host/vulkan/guiding_field_buffers.h"

#include <algorithm>
#include <span>
#include <stdexcept>

#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_buffer.h"
#include "host/vulkan/vulkan_buffer_view.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {

namespace {

using guiding_layout::GuidingKdNode;
using guiding_layout::GuidingLobe;
using guiding_layout::GuidingRegion;

constexpr VkBufferUsageFlags kArrayUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

std::string countMismatch(const char* what, uint32_t headerCount, size_t arraySize) {
    return "FieldExport: header." + std::string(what) + " is " + std::to_string(headerCount) +
           " but the array holds " + std::to_string(arraySize);
}

// The empty field: one leaf referring to region 0, which has no fit.
guiding::FieldExport emptyFieldExport() {
    guiding::FieldExport exported;
    exported.header.layoutVersion = GUIDING_LAYOUT_VERSION;
    exported.nodes.push_back({GUIDING_NODE_LEAF, 0.0f, 0u, 0u});
    exported.header.nodeCount = 1;
    guiding::appendExportedRegion(exported, guiding::VMFMixture(), glm::vec3(0.0f), false, false);
    return exported;
}

}  // namespace

std::string validateFieldExport(const guiding::FieldExport& exported) {
    const guiding_layout::GuidingFieldHeader& header = exported.header;
    if (header.layoutVersion != GUIDING_LAYOUT_VERSION)
        return "FieldExport: layout version " + std::to_string(header.layoutVersion) +
               ", the shaders read version " + std::to_string(GUIDING_LAYOUT_VERSION);
    if (header.nodeCount != exported.nodes.size())
        return countMismatch("nodeCount", header.nodeCount, exported.nodes.size());
    if (header.regionCount != exported.regions.size())
        return countMismatch("regionCount", header.regionCount, exported.regions.size());
    if (header.lobeCount != exported.lobes.size())
        return countMismatch("lobeCount", header.lobeCount, exported.lobes.size());
    if (exported.nodes.empty() || exported.regions.empty())
        return "FieldExport: needs at least one node and one region (has " +
               std::to_string(exported.nodes.size()) + " and " +
               std::to_string(exported.regions.size()) + ")";
    for (size_t i = 0; i < exported.nodes.size(); ++i) {
        const GuidingKdNode& node = exported.nodes[i];
        const std::string name = "FieldExport: node " + std::to_string(i);
        if (node.axis == GUIDING_NODE_LEAF) {
            if (node.payload >= exported.regions.size())
                return name + " (leaf) refers to region " + std::to_string(node.payload) +
                       " of " + std::to_string(exported.regions.size());
        } else if (node.axis > 2u) {
            return name + " has axis " + std::to_string(node.axis) + " (0, 1, 2 or leaf " +
                   std::to_string(GUIDING_NODE_LEAF) + ")";
        } else if (node.payload <= i || uint64_t(node.payload) + 1 >= exported.nodes.size()) {
            return name + " (inner) has children " + std::to_string(node.payload) + ", " +
                   std::to_string(uint64_t(node.payload) + 1) + ": they must follow it and lie within the " +
                   std::to_string(exported.nodes.size()) + " nodes";
        }
    }
    for (size_t r = 0; r < exported.regions.size(); ++r) {
        const GuidingRegion& region = exported.regions[r];
        if (region.lobeCount > GUIDING_MAX_LOBES)
            return "FieldExport: region " + std::to_string(r) + " has " +
                   std::to_string(region.lobeCount) + " lobes (at most " +
                   std::to_string(GUIDING_MAX_LOBES) + ")";
        if (uint64_t(region.firstLobe) + region.lobeCount > exported.lobes.size())
            return "FieldExport: region " + std::to_string(r) + " has lobes [" +
                   std::to_string(region.firstLobe) + ", " +
                   std::to_string(uint64_t(region.firstLobe) + region.lobeCount) +
                   ") outside the " + std::to_string(exported.lobes.size()) + " lobes";
    }
    return {};
}

// One struct array on the device with its texel view.
struct GuidingFieldBuffers::TexelArray {
    VkFormat format;
    size_t elementBytes;
    std::unique_ptr<VulkanBuffer> buffer;
    std::unique_ptr<VulkanBufferView> view;
};

GuidingFieldBuffers::GuidingFieldBuffers(VulkanContext& context) : context_(context) {
    headerBuffer_ = std::make_unique<VulkanBuffer>(context_, sizeof(guiding_layout::GuidingFieldHeader),
                                                   VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                                   VulkanMemoryKind::DeviceLocal);
    nodes_ = std::make_unique<TexelArray>(TexelArray{VK_FORMAT_R32G32B32A32_UINT, sizeof(GuidingKdNode), {}, {}});
    regions_ = std::make_unique<TexelArray>(TexelArray{VK_FORMAT_R32G32B32A32_UINT, sizeof(GuidingRegion), {}, {}});
    lobes_ = std::make_unique<TexelArray>(TexelArray{VK_FORMAT_R32G32B32A32_SFLOAT, sizeof(GuidingLobe), {}, {}});
    upload(emptyFieldExport());
}

GuidingFieldBuffers::~GuidingFieldBuffers() = default;

bool GuidingFieldBuffers::uploadArray(TexelArray& array, const void* data, size_t bytes,
                                      const char* name) {
    bool recreated = false;
    // At least one element, so that an empty array still has a texel to view.
    const size_t needed = std::max(bytes, array.elementBytes);
    if (!array.buffer || array.buffer->size() < needed) {
        // The same lavapipe shader variant before and after every upload: llvmpipe keys a
        // compiled shader on static state of each bound texel buffer, namely whether the
        // buffer's byte size is a power of two (pot_width) and `level_zero_only`, which for a
        // buffer view reads bits 8-15 of the view's byte size through a union
        // (u.tex.last_level over u.buf.size; lp_sampler_static_texture_state). A view whose
        // size changes either property makes the next dispatch recompile the whole megakernel
        // (measured: 5-8 s for the guided variant, every time the field outgrew its buffers).
        // So every array is a power of two of at least 64 KiB: both properties stay constant.
        // Doubling also covers the growth by at least half.
        constexpr uint64_t kMinimumTexels = 65536 / 16;
        uint64_t texels = std::max<uint64_t>(kMinimumTexels, array.elementBytes / 16);
        while (texels * 16 < needed) texels *= 2;
        const size_t rounded = size_t(texels) * 16;
        if (texels > context_.limits().maxTexelBufferElements) {
            throw std::runtime_error(
                std::string("GuidingFieldBuffers: the ") + name + " array needs " +
                std::to_string(texels) + " texels, more than this device's maxTexelBufferElements " +
                std::to_string(context_.limits().maxTexelBufferElements));
        }
        array.view.reset();
        array.buffer = std::make_unique<VulkanBuffer>(context_, rounded, kArrayUsage,
                                                      VulkanMemoryKind::DeviceLocal);
        array.buffer->fillZero();
        array.view = std::make_unique<VulkanBufferView>(*array.buffer, array.format, 0, rounded);
        recreated = true;
    }
    if (bytes > 0) array.buffer->upload(std::span(static_cast<const std::byte*>(data), bytes));
    return recreated;
}

bool GuidingFieldBuffers::upload(const guiding::FieldExport& exported) {
    const std::string problem = validateFieldExport(exported);
    if (!problem.empty()) throw std::invalid_argument(problem);
    bool recreated = false;
    recreated |= uploadArray(*nodes_, exported.nodes.data(), exported.nodes.size() * sizeof(GuidingKdNode), "node");
    recreated |= uploadArray(*regions_, exported.regions.data(),
                             exported.regions.size() * sizeof(GuidingRegion), "region");
    recreated |= uploadArray(*lobes_, exported.lobes.data(), exported.lobes.size() * sizeof(GuidingLobe), "lobe");
    header_ = exported.header;
    headerBuffer_->uploadValues<guiding_layout::GuidingFieldHeader>(std::span(&header_, 1));
    return recreated;
}

void GuidingFieldBuffers::bind(DescriptorSet& set) const {
    set.bindBuffer(GUIDING_FIELD_HEADER_BINDING, *headerBuffer_);
    const std::pair<uint32_t, const TexelArray*> arrays[] = {
        {GUIDING_FIELD_NODES_BINDING, nodes_.get()},
        {GUIDING_FIELD_REGIONS_BINDING, regions_.get()},
        {GUIDING_FIELD_LOBES_BINDING, lobes_.get()}};
    for (const auto& [binding, array] : arrays) {
        if (set.pipeline().bindingKind(binding) == DescriptorKind::StorageBuffer) {
            set.bindBuffer(binding, *array->buffer);
        } else {
            set.bindTexelBuffer(binding, *array->view);
        }
    }
}

std::vector<PipelineBinding> GuidingFieldBuffers::pipelineBindings(GuidingFieldAccess access) {
    const DescriptorKind arrayKind = access == GuidingFieldAccess::TexelBuffers
                                         ? DescriptorKind::UniformTexelBuffer
                                         : DescriptorKind::StorageBuffer;
    return {{GUIDING_FIELD_HEADER_BINDING, DescriptorKind::UniformBuffer},
            {GUIDING_FIELD_NODES_BINDING, arrayKind},
            {GUIDING_FIELD_REGIONS_BINDING, arrayKind},
            {GUIDING_FIELD_LOBES_BINDING, arrayKind}};
}

size_t GuidingFieldBuffers::capacityBytes() const {
    return headerBuffer_->size() + nodes_->buffer->size() + regions_->buffer->size() +
           lobes_->buffer->size();
}

}  // namespace pg::vk
