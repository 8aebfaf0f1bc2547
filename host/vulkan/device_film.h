// The film of the Vulkan path: per-pixel running statistics on the device (mean and Welford M2
// of the color, means of the first-hit albedo and normal), written by the megakernel pass after
// pass (shaders/shared/path_tracer_layout.h), and read back once at the end as the CPU path's
// FilmImage (host/render_backend.h).
#pragma once

#include <cstdint>
#include <vector>

#include "host/render_backend.h"
#include "host/vulkan/vulkan_buffer.h"
#include "shaders/shared/path_tracer_layout.h"

namespace pg::vk {

class VulkanContext;

// Converts downloaded film pixels to a FilmImage after `passes` passes: color mean, variance of
// the mean M2 / (n - 1) / n per channel (0 while n < 2, as FilmAccumulator::varianceOfMean),
// and the albedo / normal means (empty vectors stay empty). Pure.
FilmImage filmImageFromPixels(int passes, const std::vector<path_tracer_layout::FilmColorPixel>& color,
                              bool keepVariance, const std::vector<glm::vec3>& albedo,
                              const std::vector<glm::vec3>& normal);

class DeviceFilm {
public:
    // Buffers for width x height pixels, zeroed. The albedo / normal buffers exist only when
    // kept (otherwise a minimal buffer is bound so the descriptor set is complete).
    DeviceFilm(VulkanContext& context, int width, int height, bool keepVariance, bool keepAlbedo,
               bool keepNormal);

    const VulkanBuffer& color() const { return color_; }
    const VulkanBuffer& albedo() const { return albedo_; }
    const VulkanBuffer& normal() const { return normal_; }
    int passes() const { return passes_; }
    // Called after a frame of `count` passes completed on the device.
    void addPasses(int count) { passes_ += count; }
    // Downloads the statistics.
    FilmImage read() const;
    size_t deviceBytes() const;

private:
    int width_, height_;
    bool keepVariance_, keepAlbedo_, keepNormal_;
    int passes_ = 0;
    VulkanBuffer color_;
    VulkanBuffer albedo_;
    VulkanBuffer normal_;
};

}  // namespace pg::vk
