#include "host/vulkan/device_film.h"

#include "host/vulkan/descriptor_set.h"
#include "host/vulkan/vulkan_check.h"
#include "host/vulkan/vulkan_context.h"

namespace pg::vk {
namespace {

constexpr VkDeviceSize kMinimalBytes = sizeof(ExactSum);

}  // namespace

DeviceFilm::DeviceFilm(VulkanContext& context, int width, int height, bool keepVariance,
                       bool keepAlbedo, bool keepNormal)
    : width_(width),
      height_(height),
      keepVariance_(keepVariance),
      keepAlbedo_(keepAlbedo),
      keepNormal_(keepNormal) {
    const VkDeviceSize planeBytes = VkDeviceSize(width) * VkDeviceSize(height) * sizeof(ExactSum);
    const VkDeviceSize maxRange = context.limits().maxStorageBufferRange;
    if (planeBytes > maxRange) {
        throw VulkanDeviceTooSmall(
            "the film of " + std::to_string(width) + "x" + std::to_string(height) + " needs " +
            std::to_string(planeBytes) + " bytes per channel plane (28 per pixel), more than "
            "this device's maxStorageBufferRange of " + std::to_string(maxRange) +
            " bytes (at most " + std::to_string(maxRange / sizeof(ExactSum)) +
            " pixels): render at most that many pixels on this device, or on the CPU path "
            "(--backend cpu; --backend auto falls back to it)");
    }
    const VkDeviceSize alignment = std::max<VkDeviceSize>(
        context.limits().minStorageBufferOffsetAlignment, 4);
    planeStride_ = (planeBytes + alignment - 1) / alignment * alignment;
    auto layer = [&](bool kept) {
        VulkanBuffer buffer(context, kept ? 2 * planeStride_ + planeBytes : kMinimalBytes,
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
        buffer.fillZero();
        return buffer;
    };
    color_ = layer(true);
    squares_ = layer(keepVariance);
    albedo_ = layer(keepAlbedo);
    normal_ = layer(keepNormal);
}

void DeviceFilm::bind(DescriptorSet& set) const {
    const VkDeviceSize planeBytes =
        VkDeviceSize(width_) * VkDeviceSize(height_) * sizeof(ExactSum);
    auto bindLayer = [&](const VulkanBuffer& buffer, bool kept, uint32_t r, uint32_t g,
                         uint32_t b) {
        const uint32_t bindings[3] = {r, g, b};
        for (int c = 0; c < 3; ++c) {
            if (kept) {
                set.bindBuffer(bindings[c], buffer, VkDeviceSize(c) * planeStride_, planeBytes);
            } else {
                set.bindBuffer(bindings[c], buffer, 0, kMinimalBytes);
            }
        }
    };
    bindLayer(color_, true, PG_BINDING_FILM_COLOR, PG_BINDING_FILM_COLOR_G,
              PG_BINDING_FILM_COLOR_B);
    bindLayer(squares_, keepVariance_, PG_BINDING_FILM_SQUARES, PG_BINDING_FILM_SQUARES_G,
              PG_BINDING_FILM_SQUARES_B);
    bindLayer(albedo_, keepAlbedo_, PG_BINDING_FILM_ALBEDO, PG_BINDING_FILM_ALBEDO_G,
              PG_BINDING_FILM_ALBEDO_B);
    bindLayer(normal_, keepNormal_, PG_BINDING_FILM_NORMAL, PG_BINDING_FILM_NORMAL_G,
              PG_BINDING_FILM_NORMAL_B);
}

FilmSums DeviceFilm::read() const {
    FilmSums sums = FilmSums::zero(width_, height_, keepVariance_, keepAlbedo_, keepNormal_);
    sums.passes = uint32_t(passes_);
    const size_t pixels = sums.pixelCount();
    auto readLayer = [&](const VulkanBuffer& buffer, std::vector<ExactSum>& out) {
        if (out.empty()) return;
        for (int c = 0; c < 3; ++c) {
            const std::vector<ExactSum> plane =
                buffer.downloadValues<ExactSum>(pixels, VkDeviceSize(c) * planeStride_);
            for (size_t i = 0; i < pixels; ++i) out[3 * i + size_t(c)] = plane[i];
        }
    };
    readLayer(color_, sums.color);
    readLayer(squares_, sums.colorSquares);
    readLayer(albedo_, sums.albedo);
    readLayer(normal_, sums.normal);
    return sums;
}

size_t DeviceFilm::deviceBytes() const {
    return size_t(color_.size() + squares_.size() + albedo_.size() + normal_.size());
}

}  // namespace pg::vk
