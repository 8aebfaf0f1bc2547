#include "guiding/vmm_simd_level.h"

#include <atomic>
#include <stdexcept>

#include "guiding/vmm_simd.h"

namespace guiding {

namespace {

std::atomic<int>& activeLevelStorage() {
    static std::atomic<int> level{static_cast<int>(bestSupportedSimdLevel())};
    return level;
}

bool isSimdLevel(SimdLevel level) {
    return level == SimdLevel::Scalar || level == SimdLevel::Sse4 || level == SimdLevel::Avx2;
}

}  // namespace

SimdLevel bestSupportedSimdLevel() {
    return cpuSupportsAvx2() ? SimdLevel::Avx2 : SimdLevel::Sse4;
}

bool simdLevelSupported(SimdLevel level) {
    if (level == SimdLevel::Avx2) return cpuSupportsAvx2();
    return isSimdLevel(level);
}

void setSimdLevel(SimdLevel level) {
    if (!isSimdLevel(level)) {
        throw std::invalid_argument("setSimdLevel: " + std::to_string(static_cast<int>(level)) +
                                    " is not a SimdLevel (scalar, sse4 or avx2)");
    }
    if (!simdLevelSupported(level)) {
        throw std::invalid_argument(std::string("setSimdLevel: SIMD level '") +
                                    simdLevelName(level) +
                                    "' needs AVX2 and FMA, which this CPU lacks (best level "
                                    "here: '" +
                                    simdLevelName(bestSupportedSimdLevel()) + "')");
    }
    activeLevelStorage().store(static_cast<int>(level), std::memory_order_relaxed);
}

SimdLevel activeSimdLevel() {
    return static_cast<SimdLevel>(activeLevelStorage().load(std::memory_order_relaxed));
}

const char* simdLevelName(SimdLevel level) {
    switch (level) {
        case SimdLevel::Scalar: return "scalar";
        case SimdLevel::Sse4: return "sse4";
        case SimdLevel::Avx2: return "avx2";
    }
    return "unknown";
}

bool parseSimdLevel(const std::string& text, SimdLevel* level) {
    for (SimdLevel candidate : {SimdLevel::Scalar, SimdLevel::Sse4, SimdLevel::Avx2}) {
        if (text == simdLevelName(candidate)) {
            *level = candidate;
            return true;
        }
    }
    return false;
}

}  // namespace guiding
