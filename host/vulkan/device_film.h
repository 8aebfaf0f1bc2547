// The film of the Vulkan path: the exact per-pixel sums of host/film_sums.h on the device (the
// color samples, their squares when the variance is kept, the first-hit albedo and normal when
// kept; shaders/shared/exact_sum_shared.h), added to by the megakernel pass after pass
// (shaders/shared/path_tracer_layout.h) and read back once at the end as a FilmSums, the same
// state the CPU path's FilmAccumulator keeps. Each layer is one buffer of three planes (R, G,
// B), each plane bound on its own, so that one binding holds 28 bytes per pixel.
#pragma once

#include <cstdint>
#include <vector>

#include "host/film_sums.h"
#include "host/vulkan/vulkan_buffer.h"
#include "shaders/shared/path_tracer_layout.h"

namespace pg::vk {

class DescriptorSet;
class VulkanContext;

static_assert(sizeof(ExactSum) == 28, "PgExactSum is 7 words in the shader's scalar layout");

class DeviceFilm {
public:
    // Buffers for width x height pixels, zeroed (all-zero memory is the zero sum); the layers
    // that are not kept get a minimal buffer so the descriptor set is complete. Throws
    // VulkanDeviceTooSmall when a plane exceeds the device's maxStorageBufferRange (naming the
    // film size, the limit and what fits).
    DeviceFilm(VulkanContext& context, int width, int height, bool keepVariance, bool keepAlbedo,
               bool keepNormal);

    // Binds the twelve planes (PG_BINDING_FILM_*).
    void bind(DescriptorSet& set) const;
    int passes() const { return passes_; }
    // Called after a frame of `count` passes completed on the device.
    void addPasses(int count) { passes_ += count; }
    // Downloads the sums.
    FilmSums read() const;
    size_t deviceBytes() const;

private:
    int width_, height_;
    bool keepVariance_, keepAlbedo_, keepNormal_;
    int passes_ = 0;
    VkDeviceSize planeStride_ = 0;  // bytes from one plane to the next (offset alignment)
    VulkanBuffer color_;
    VulkanBuffer squares_;
    VulkanBuffer albedo_;
    VulkanBuffer normal_;
};

}  // namespace pg::vk
