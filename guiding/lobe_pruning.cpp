#include "guiding/lobe_pruning.h"

#include <cmath>

#include "guiding/lobe_merging.h"

namespace guiding {

int pruneLobesWithoutData(VMFMixture& mixture, SufficientStatistics& statistics, float share) {
    const double total = totalWeight(statistics);
    if (!(share > 0.0f) || !(total > 0.0) || !std::isfinite(total)) return 0;
    const double limit = static_cast<double>(share) * total;
    int heaviest = 0;
    for (int k = 1; k < statistics.lobeCount; ++k)
        if (statistics.weightSum[k] > statistics.weightSum[heaviest]) heaviest = k;
    int removed = 0;
    // From the last lobe down: the lobe moved into a removed slot has been looked at already.
    for (int k = statistics.lobeCount - 1; k >= 0 && mixture.lobeCount > 1; --k) {
        if (k == heaviest || !(statistics.weightSum[k] < limit)) continue;
        if (heaviest == mixture.lobeCount - 1) heaviest = k;  // it moves into slot k
        removeMixtureLobe(mixture, k);
        removeLobeStatistics(statistics, k);
        ++removed;
    }
    return removed;
}

}  // namespace guiding
