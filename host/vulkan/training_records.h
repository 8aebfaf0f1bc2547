// Training samples as the device appends them (shaders/shared/path_tracer_layout.h
// TrainingSampleRecord, in whatever order the invocations' atomics produced) turned back into
// guiding::TrainingSample in the CPU path's order: pass after pass, each pass in pixel order,
// each path's vertices in order. So the field sees the same sequence whatever the device's
// scheduling (and the same one the CPU path would give for the same estimates).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "guiding/training_sample.h"
#include "shaders/shared/path_tracer_layout.h"

namespace pg::vk {

// The sort key of a record: pass (within the frame), pixel, vertex, most significant first.
uint64_t trainingRecordKey(const path_tracer_layout::TrainingSampleRecord& record);

// Sorts `records` by trainingRecordKey (stable LSD radix sort; keys are unique for a correct
// frame) and converts them. Appends to `out`.
void appendOrderedTrainingSamples(std::span<const path_tracer_layout::TrainingSampleRecord> records,
                                  std::vector<guiding::TrainingSample>& out);

}  // namespace pg::vk
