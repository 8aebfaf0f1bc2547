#include "host/vulkan/device_film.h"

#include "host/vulkan/vulkan_context.h"

namespace pg::vk {

DeviceFilm::DeviceFilm(VulkanContext& context, int width, int height, bool keepVariance,
                       bool keepAlbedo, bool keepNormal)
    : width_(width),
      height_(height),
      keepVariance_(keepVariance),
      keepAlbedo_(keepAlbedo),
      keepNormal_(keepNormal) {
    const VkDeviceSize layerBytes =
        3 * VkDeviceSize(width) * VkDeviceSize(height) * sizeof(ExactSum);
    auto layer = [&](bool kept) {
        VulkanBuffer buffer(context, kept ? layerBytes : 0, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                            VulkanMemoryKind::DeviceLocal);
        buffer.fillZero();
        return buffer;
    };
    color_ = layer(true);
    squares_ = layer(keepVariance);
    albedo_ = layer(keepAlbedo);
    normal_ = layer(keepNormal);
}

FilmSums DeviceFilm::read() const {
    FilmSums sums = FilmSums::zero(width_, height_, keepVariance_, keepAlbedo_, keepNormal_);
    sums.passes = uint32_t(passes_);
    const size_t values = sums.color.size();
    sums.color = color_.downloadValues<ExactSum>(values);
    if (keepVariance_) sums.colorSquares = squares_.downloadValues<ExactSum>(values);
    if (keepAlbedo_) sums.albedo = albedo_.downloadValues<ExactSum>(values);
    if (keepNormal_) sums.normal = normal_.downloadValues<ExactSum>(values);
    return sums;
}

size_t DeviceFilm::deviceBytes() const {
    return size_t(color_.size() + squares_.size() + albedo_.size() + normal_.size());
}

}  // namespace pg::vk
