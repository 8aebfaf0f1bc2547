#include <utility>

#include "scenes/scene.h"

namespace pg {

std::vector<int32_t> materialTree(const Scene& scene, int32_t index) {
    std::vector<int32_t> nodes;
    std::vector<std::pair<int32_t, int>> pending{{index, 0}};
    while (!pending.empty()) {
        const auto [current, depth] = pending.back();
        pending.pop_back();
        nodes.push_back(current);
        const Material& material = scene.materials[size_t(current)];
        if (material.type != MaterialType::Blend || depth >= kMaxBlendDepth) continue;
        for (int side = 1; side >= 0; --side)
            pending.emplace_back(material.blendMaterials[side], depth + 1);
    }
    return nodes;
}

}  // namespace pg
