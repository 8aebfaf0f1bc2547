#include "host/vulkan/device_bvh.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shaders/shared/bvh_layout.h"

namespace pg {
namespace {

constexpr uint32_t kIndexLimit = 1u << PG_BVH_INDEX_BITS;

float scaleOfExponent(uint32_t biasedExponent) { return std::bit_cast<float>(biasedExponent << 23); }

// The plane q of a frame, exactly as the shader forms it: q * scale is exact (q < 2^8, scale a
// power of two >= 2^-100), so the sum is rounded once whether or not it is fused.
float plane(float origin, uint32_t q, float scale) { return origin + float(q) * scale; }

// The frame's origin on one axis: the node's lower bound, or a power of two below it when it is
// tiny (so that no plane is a denormal a device might flush).
float frameOrigin(float lower) {
    const float tiny = 0x1p-100f;
    if (std::abs(lower) >= tiny) return lower;
    return lower < 0.0f ? -tiny : 0.0f;
}

// The smallest biased exponent whose 255th plane reaches `upper`.
uint32_t frameExponent(float origin, float upper) {
    const double extent = double(upper) - double(origin);
    uint32_t exponent = PG_BVH_MIN_SCALE_EXPONENT;
    if (extent > 0.0) {
        const int estimate = int(std::floor(std::log2(extent / 255.0))) + 127 - 1;
        exponent = uint32_t(std::clamp(estimate, int(PG_BVH_MIN_SCALE_EXPONENT), 254));
    }
    while (exponent < 254 && !(plane(origin, 255, scaleOfExponent(exponent)) >= upper)) ++exponent;
    return exponent;
}

// The largest plane at or below `lower` / the smallest at or above `upper`.
uint32_t quantizeDown(float value, float origin, float scale) {
    double estimate = std::floor((double(value) - double(origin)) / double(scale));
    uint32_t q = uint32_t(std::clamp(estimate, 0.0, 255.0));
    while (q > 0 && plane(origin, q, scale) > value) --q;
    while (q < 255 && plane(origin, q + 1, scale) <= value) ++q;
    return q;
}
uint32_t quantizeUp(float value, float origin, float scale) {
    double estimate = std::ceil((double(value) - double(origin)) / double(scale));
    uint32_t q = uint32_t(std::clamp(estimate, 0.0, 255.0));
    while (q < 255 && plane(origin, q, scale) < value) ++q;
    while (q > 0 && plane(origin, q - 1, scale) >= value) --q;
    return q;
}

float maxAbs(const glm::vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

class Flattener {
public:
    Flattener(const BinaryBvh& bvh, const std::vector<BvhTriangle>& triangles, DeviceBvh& out)
        : bvh_(bvh), triangles_(triangles), out_(out) {}

    void run() {
        if (bvh_.nodes.empty()) {
            emit(nullptr, nullptr);
        } else if (bvh_.nodes[0].isLeaf()) {
            emit(&bvh_.nodes[0], nullptr);
        } else {
            emit(&bvh_.nodes[bvh_.nodes[0].children[0]], &bvh_.nodes[bvh_.nodes[0].children[1]]);
        }
    }

private:
    static uint32_t codeOf(const BinaryBvhNode* child) {
        if (child == nullptr) return PG_BVH_CODE_EMPTY;
        return child->isLeaf() ? child->referenceCount : PG_BVH_CODE_INNER;
    }

    // Appends the leaf's triangles; returns the first slot.
    uint32_t storeLeaf(const BinaryBvhNode& leaf) {
        if (leaf.referenceCount > PG_BVH_MAX_LEAF_SIZE) {
            throw std::runtime_error("device BVH: a leaf of " + std::to_string(leaf.referenceCount) +
                                     " triangles (at most " + std::to_string(PG_BVH_MAX_LEAF_SIZE) +
                                     ")");
        }
        const uint32_t slot = out_.storedTriangleCount();
        if (uint64_t(slot) + leaf.referenceCount >= kIndexLimit)
            throw std::runtime_error("device BVH: 2^29 stored triangles reached");
        for (uint32_t r = 0; r < leaf.referenceCount; ++r) {
            const uint32_t global = bvh_.references[leaf.firstReference + r];
            const BvhTriangle& t = triangles_.at(global);
            // The largest edge-vector component, for the traversal's error bounds.
            const float edgeExtent =
                std::max({maxAbs(t.p2 - t.p0), maxAbs(t.p0 - t.p1), maxAbs(t.p1 - t.p2)});
            out_.triangleTexels.push_back(glm::uvec4(std::bit_cast<glm::uvec3>(t.p0), global));
            out_.triangleTexels.push_back(
                glm::uvec4(std::bit_cast<glm::uvec3>(t.p1), std::bit_cast<uint32_t>(edgeExtent)));
            out_.triangleTexels.push_back(glm::uvec4(std::bit_cast<glm::uvec3>(t.p2), 0u));
        }
        return slot;
    }

    // Emits the node holding the pair (child0, child1) and, depth first, everything below it;
    // returns its index. child1 may be null (empty); child0 is null only for the empty scene.
    uint32_t emit(const BinaryBvhNode* child0, const BinaryBvhNode* child1) {
        const uint32_t index = out_.nodeCount();
        if (index + 1 >= kIndexLimit) throw std::runtime_error("device BVH: 2^29 nodes reached");
        out_.nodeTexels.resize(out_.nodeTexels.size() + PG_BVH_NODE_TEXELS);
        const uint32_t code0 = codeOf(child0), code1 = codeOf(child1);

        uint32_t link = 0;
        if (code0 != PG_BVH_CODE_INNER && code0 != PG_BVH_CODE_EMPTY) {
            link = storeLeaf(*child0);
            if (code1 != PG_BVH_CODE_INNER && code1 != PG_BVH_CODE_EMPTY) storeLeaf(*child1);
        } else if (code1 != PG_BVH_CODE_INNER && code1 != PG_BVH_CODE_EMPTY) {
            link = storeLeaf(*child1);
        }
        if (code0 == PG_BVH_CODE_INNER) {
            emit(&bvh_.nodes[child0->children[0]], &bvh_.nodes[child0->children[1]]);
        }
        if (code1 == PG_BVH_CODE_INNER) {
            const uint32_t node1 =
                emit(&bvh_.nodes[child1->children[0]], &bvh_.nodes[child1->children[1]]);
            if (code0 == PG_BVH_CODE_INNER) link = node1;
        }
        writeNode(index, child0, child1, code0, code1, link);
        return index;
    }

    void writeNode(uint32_t index, const BinaryBvhNode* child0, const BinaryBvhNode* child1,
                   uint32_t code0, uint32_t code1, uint32_t link) {
        BvhBounds frame;
        if (child0) frame.extend(child0->bounds);
        if (child1) frame.extend(child1->bounds);
        if (frame.empty()) frame.lower = frame.upper = glm::vec3(0.0f);
        glm::uvec4 texel0(0u), texel1(0u);
        texel1.x = link;
        uint32_t exponents = 0;
        for (int axis = 0; axis < 3; ++axis) {
            const float origin = frameOrigin(frame.lower[axis]);
            const uint32_t exponent = frameExponent(origin, frame.upper[axis]);
            const float scale = scaleOfExponent(exponent);
            texel0[axis] = std::bit_cast<uint32_t>(origin);
            exponents |= exponent << (8 * axis);
            uint32_t bytes = 0;
            const BinaryBvhNode* children[2] = {child0, child1};
            for (int c = 0; c < 2; ++c) {
                if (children[c] == nullptr) continue;
                const uint32_t lower = quantizeDown(children[c]->bounds.lower[axis], origin, scale);
                const uint32_t upper = quantizeUp(children[c]->bounds.upper[axis], origin, scale);
                bytes |= (lower << (16 * c)) | (upper << (16 * c + 8));
            }
            texel1[1 + axis] = bytes;
        }
        texel0.w = exponents | (code0 << PG_BVH_CODE_SHIFT0) | (code1 << PG_BVH_CODE_SHIFT1);
        out_.nodeTexels[size_t(index) * PG_BVH_NODE_TEXELS] = texel0;
        out_.nodeTexels[size_t(index) * PG_BVH_NODE_TEXELS + 1] = texel1;
    }

    const BinaryBvh& bvh_;
    const std::vector<BvhTriangle>& triangles_;
    DeviceBvh& out_;
};

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

DeviceBvh flattenBvh(const BinaryBvh& bvh, const std::vector<BvhTriangle>& triangles) {
    DeviceBvh out;
    out.sceneTriangleCount = uint32_t(triangles.size());
    out.nodeTexels.reserve(std::max<size_t>(1, bvh.nodes.size() / 2) * PG_BVH_NODE_TEXELS);
    out.triangleTexels.reserve(bvh.references.size() * PG_BVH_TRIANGLE_TEXELS);
    Flattener(bvh, triangles, out).run();
    return out;
}

DeviceBvh buildDeviceBvh(const std::vector<BvhTriangle>& triangles, const BvhBuildOptions& options) {
    auto start = std::chrono::steady_clock::now();
    const BinaryBvh bvh = buildBinaryBvh(triangles, options);
    const double buildSeconds = secondsSince(start);
    start = std::chrono::steady_clock::now();
    DeviceBvh out = flattenBvh(bvh, triangles);
    out.flattenSeconds = secondsSince(start);
    out.buildSeconds = buildSeconds;
    out.options = options;
    out.statistics = bvhStatistics(bvh, options);
    return out;
}

DeviceBvh buildDeviceBvh(const Scene& scene, const BvhBuildOptions& options) {
    return buildDeviceBvh(gatherSceneTriangles(scene).triangles, options);
}

DecodedBvhNode decodeBvhNode(const DeviceBvh& bvh, uint32_t node) {
    const glm::uvec4 texel0 = bvh.nodeTexels.at(size_t(node) * PG_BVH_NODE_TEXELS);
    const glm::uvec4 texel1 = bvh.nodeTexels.at(size_t(node) * PG_BVH_NODE_TEXELS + 1);
    DecodedBvhNode decoded;
    decoded.code[0] = (texel0.w >> PG_BVH_CODE_SHIFT0) & 7u;
    decoded.code[1] = (texel0.w >> PG_BVH_CODE_SHIFT1) & 7u;
    const uint32_t link = texel1.x;
    const bool inner0 = decoded.code[0] == PG_BVH_CODE_INNER;
    decoded.first[0] = inner0 ? node + 1 : link;
    if (decoded.code[1] == PG_BVH_CODE_INNER) {
        decoded.first[1] = inner0 ? link : node + 1;
    } else {
        decoded.first[1] = inner0 ? link : link + decoded.code[0];
    }
    for (int axis = 0; axis < 3; ++axis) {
        const float origin = std::bit_cast<float>(texel0[axis]);
        const float scale = scaleOfExponent((texel0.w >> (8 * axis)) & 0xFFu);
        for (int c = 0; c < 2; ++c) {
            decoded.bounds[c].lower[axis] = plane(origin, (texel1[1 + axis] >> (16 * c)) & 0xFFu, scale);
            decoded.bounds[c].upper[axis] =
                plane(origin, (texel1[1 + axis] >> (16 * c + 8)) & 0xFFu, scale);
        }
    }
    return decoded;
}

BvhTriangle storedTriangle(const DeviceBvh& bvh, uint32_t slot, uint32_t* globalIndex) {
    const size_t base = size_t(slot) * PG_BVH_TRIANGLE_TEXELS;
    const glm::uvec4 t0 = bvh.triangleTexels.at(base), t1 = bvh.triangleTexels.at(base + 1),
                     t2 = bvh.triangleTexels.at(base + 2);
    if (globalIndex) *globalIndex = t0.w;
    return {std::bit_cast<glm::vec3>(glm::uvec3(t0)), std::bit_cast<glm::vec3>(glm::uvec3(t1)),
            std::bit_cast<glm::vec3>(glm::uvec3(t2))};
}

}  // namespace pg
