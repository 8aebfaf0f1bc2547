// Counts of training samples (or file records) refused, per reason of SampleRejection.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "guiding/training_sample.h"

namespace guiding {

constexpr int kSampleRejectionReasonCount = 6;  // SampleRejection::None .. NonPositiveDistance

// Human-readable name of a rejection reason (for reports and error messages).
inline const char* sampleRejectionName(SampleRejection reason) {
    switch (reason) {
        case SampleRejection::None: return "accepted";
        case SampleRejection::NonFiniteValue: return "non-finite value";
        case SampleRejection::NegativeRadiance: return "negative radiance";
        case SampleRejection::NonPositivePdf: return "non-positive pdf";
        case SampleRejection::NonUnitDirection: return "non-unit direction";
        case SampleRejection::NonPositiveDistance: return "non-positive distance";
    }
    return "unknown reason";
}

struct SampleRejectionCounts {
    // byReason[r]: number of samples refused for reason r (index 0, None, stays 0).
    std::array<uint64_t, kSampleRejectionReasonCount> byReason{};

    void add(SampleRejection reason, uint64_t count = 1) {
        const auto index = static_cast<uint32_t>(reason);
        if (reason != SampleRejection::None && index < byReason.size()) byReason[index] += count;
    }
    void add(const SampleRejectionCounts& other) {
        for (size_t i = 0; i < byReason.size(); ++i) byReason[i] += other.byReason[i];
    }
    uint64_t total() const {
        uint64_t sum = 0;
        for (uint64_t count : byReason) sum += count;
        return sum;
    }
    // "3 non-finite value, 1 non-unit direction" (only non-zero reasons); "none" when empty.
    std::string describe() const {
        std::string text;
        for (size_t i = 1; i < byReason.size(); ++i) {
            if (byReason[i] == 0) continue;
            if (!text.empty()) text += ", ";
            text += std::to_string(byReason[i]) + " " +
                    sampleRejectionName(static_cast<SampleRejection>(i));
        }
        return text.empty() ? std::string("none") : text;
    }
};

}  // namespace guiding
