#include "host/vulkan/training_records.h"

#include <algorithm>

namespace pg::vk {

uint64_t trainingRecordKey(const path_tracer_layout::TrainingSampleRecord& record) {
    const uint64_t pass = record.passAndVertex >> 8;
    const uint64_t vertex = record.passAndVertex & 0xFFu;
    return (pass << 40) | (uint64_t(record.pixelIndex) << 8) | vertex;
}

void appendOrderedTrainingSamples(std::span<const path_tracer_layout::TrainingSampleRecord> records,
                                  std::vector<guiding::TrainingSample>& out) {
    const size_t count = records.size();
    std::vector<uint64_t> keys(count);
    uint64_t largest = 0;
    for (size_t i = 0; i < count; ++i) {
        keys[i] = trainingRecordKey(records[i]);
        largest = std::max(largest, keys[i]);
    }
    // LSD radix sort of the record indices by key, 8 bits per pass, only over the bytes the
    // largest key uses.
    std::vector<uint32_t> order(count), scratch(count);
    for (size_t i = 0; i < count; ++i) order[i] = uint32_t(i);
    for (int shift = 0; shift < 64 && (largest >> shift) != 0; shift += 8) {
        size_t histogram[257] = {};
        for (uint32_t index : order) ++histogram[((keys[index] >> shift) & 0xFFu) + 1];
        for (int digit = 0; digit < 256; ++digit) histogram[digit + 1] += histogram[digit];
        for (uint32_t index : order) scratch[histogram[(keys[index] >> shift) & 0xFFu]++] = index;
        order.swap(scratch);
    }
    out.reserve(out.size() + count);
    for (uint32_t index : order) {
        const path_tracer_layout::TrainingSampleRecord& record = records[index];
        guiding::TrainingSample sample;
        sample.position = record.position;
        sample.direction = record.direction;
        sample.pdf = record.pdf;
        sample.radiance = record.radiance;
        sample.distance = record.distanceToNext;
        sample.flags = record.flags;
        out.push_back(sample);
    }
}

}  // namespace pg::vk
