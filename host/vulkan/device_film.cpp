#include "host/vulkan/device_film.h"

#include "host/vulkan/vulkan_context.h"

namespace pg::vk {
namespace {

std::vector<float> flatten(const std::vector<glm::vec3>& values) {
    std::vector<float> flat(3 * values.size());
    for (size_t i = 0; i < values.size(); ++i) {
        flat[3 * i + 0] = values[i].x;
        flat[3 * i + 1] = values[i].y;
        flat[3 * i + 2] = values[i].z;
    }
    return flat;
}

}  // namespace

FilmImage filmImageFromPixels(int passes, const std::vector<path_tracer_layout::FilmColorPixel>& color,
                              bool keepVariance, const std::vector<glm::vec3>& albedo,
                              const std::vector<glm::vec3>& normal) {
    FilmImage image;
    image.passes = passes;
    image.color.resize(3 * color.size());
    if (keepVariance) image.variance.assign(3 * color.size(), 0.0f);
    const double n = double(passes);
    for (size_t i = 0; i < color.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            image.color[3 * i + size_t(c)] = color[i].mean[c];
            if (keepVariance && passes >= 2) {
                image.variance[3 * i + size_t(c)] =
                    float(double(color[i].m2[c]) / (n - 1.0) / n);
            }
        }
    }
    image.albedo = flatten(albedo);
    image.normal = flatten(normal);
    return image;
}

DeviceFilm::DeviceFilm(VulkanContext& context, int width, int height, bool keepVariance,
                       bool keepAlbedo, bool keepNormal)
    : width_(width),
      height_(height),
      keepVariance_(keepVariance),
      keepAlbedo_(keepAlbedo),
      keepNormal_(keepNormal) {
    const VkDeviceSize pixels = VkDeviceSize(width) * VkDeviceSize(height);
    color_ = VulkanBuffer(context, pixels * sizeof(path_tracer_layout::FilmColorPixel),
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    albedo_ = VulkanBuffer(context, keepAlbedo ? pixels * sizeof(glm::vec3) : 0,
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    normal_ = VulkanBuffer(context, keepNormal ? pixels * sizeof(glm::vec3) : 0,
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanMemoryKind::DeviceLocal);
    color_.fillZero();
    albedo_.fillZero();
    normal_.fillZero();
}

FilmImage DeviceFilm::read() const {
    const size_t pixels = size_t(width_) * size_t(height_);
    const auto color = color_.downloadValues<path_tracer_layout::FilmColorPixel>(pixels);
    const std::vector<glm::vec3> albedo =
        keepAlbedo_ ? albedo_.downloadValues<glm::vec3>(pixels) : std::vector<glm::vec3>{};
    const std::vector<glm::vec3> normal =
        keepNormal_ ? normal_.downloadValues<glm::vec3>(pixels) : std::vector<glm::vec3>{};
    return filmImageFromPixels(passes_, color, keepVariance_, albedo, normal);
}

size_t DeviceFilm::deviceBytes() const {
    return size_t(color_.size() + albedo_.size() + normal_.size());
}

}  // namespace pg::vk
