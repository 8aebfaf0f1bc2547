// The film of the Vulkan path: the exact per-pixel sums of host/film_sums.h on the device (the
// color samples, their squares when the variance is kept, the first-hit albedo and normal when
// kept; shaders/shared/exact_sum_shared.h), added to by the megakernel pass after pass
// (shaders/shared/path_tracer_layout.h) and read back once at the end as a FilmSums, the same
// state the CPU path's FilmAccumulator keeps.
#pragma once

#include <cstdint>
#include <vector>

#include "host/film_sums.h"
#include "host/vulkan/vulkan_buffer.h"
#include "shaders/shared/path_tracer_layout.h"

namespace pg::vk {

class VulkanContext;

static_assert(sizeof(ExactSum) == 28, "PgExactSum is 7 words in the shader's scalar layout");

class DeviceFilm {
public:
    // Buffers for width x height pixels, zeroed (all-zero memory is the zero sum). The
    // optional buffers exist only when kept (otherwise a minimal buffer is bound so the
    // descriptor set is complete).
    DeviceFilm(VulkanContext& context, int width, int height, bool keepVariance, bool keepAlbedo,
               bool keepNormal);

    const VulkanBuffer& color() const { return color_; }
    const VulkanBuffer& squares() const { return squares_; }
    const VulkanBuffer& albedo() const { return albedo_; }
    const VulkanBuffer& normal() const { return normal_; }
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
    VulkanBuffer color_;
    VulkanBuffer squares_;
    VulkanBuffer albedo_;
    VulkanBuffer normal_;
};

}  // namespace pg::vk
