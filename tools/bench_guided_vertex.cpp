// bench_guided_vertex: what one guided path vertex costs, stage by stage (not a test). Loads a
// trained field (render --save-field), draws query vertices where the field saw its training
// samples (a fitted region chosen in proportion to its non-zero sample count, a point uniform in
// its cell, a uniform normal) and times, on one thread, the work a path tracer does at a guided
// vertex (host/cpu/guided_direction_sampler.cpp), each row adding one stage to the one above:
//
//   lookup         kd-tree walk to the region (KdTree::findRegion)
//   + warp         Field::findDistribution: the region's mixture warped to the point (Eq. 31-32)
//   + product      the cosine product (Eq. 4 right) or the BSDF product (Eq. 5, --product bsdf)
//   + sample       one direction drawn from the product
//   + 2 pdf        its density and that of a second direction (the light sample's MIS weight)
//
// Every row is the best of --repeats runs over the same queries (ns per vertex), so that the
// difference of two rows is the cost of a stage.
//
//   bench_guided_vertex FIELD.pgf [--queries N] [--repeats R] [--product cosine|bsdf]
//                                 [--seed S]
//
// Defaults: 200000 queries, 5 repeats, cosine product, seed 1.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "guiding/field.h"
#include "guiding/field_io.h"
#include "guiding/vmm_math.h"
#include "host/sampling.h"
#include "tools/tool_arguments.h"

namespace {

using namespace guiding;
using pg::tools::parsePositive;

struct Query {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec3 sampleRandom{0.0f};
    glm::vec3 secondDirection{0.0f, 0.0f, 1.0f};
};

glm::vec3 uniformDirection(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const float uz = u(rng);  // (drawn in this order: z, then phi)
    return pg::sampleUniformSphere(glm::vec2(uz, u(rng)));
}

std::vector<Query> makeQueries(const Field& field, size_t count, uint32_t seed) {
    std::vector<double> weights;
    std::vector<uint32_t> regionOf;
    for (uint32_t region = 0; region < field.regions().size(); ++region) {
        const FieldRegion& r = field.regions()[region];
        if (!r.fit.valid || r.nonZeroSampleCount == 0) continue;
        weights.push_back(double(r.nonZeroSampleCount));
        regionOf.push_back(region);
    }
    if (weights.empty()) throw std::runtime_error("the field has no fitted region to query");
    std::mt19937 rng(seed);
    std::discrete_distribution<size_t> pick(weights.begin(), weights.end());
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const PositionBounds& scene = field.sceneBounds();
    std::vector<Query> queries(count);
    for (Query& query : queries) {
        const PositionBounds& cell = field.regions()[regionOf[pick(rng)]].cell;
        const glm::vec3 lower = glm::max(cell.lower, scene.lower);
        const glm::vec3 upper = glm::min(cell.upper, scene.upper);
        query.position = lower + (upper - lower) * glm::vec3(u(rng), u(rng), u(rng));
        query.normal = uniformDirection(rng);
        query.sampleRandom = {u(rng), u(rng), u(rng)};
        query.secondDirection = uniformDirection(rng);
    }
    return queries;
}

enum class Stage { Lookup, Warp, Product, Sample, Pdf };

// The work of `stage` and all stages before it for every query; returns a checksum that keeps
// the compiler from dropping it.
double runStages(const Field& field, const std::vector<Query>& queries, Stage stage, bool bsdf) {
    double checksum = 0.0;
    GuidingDistribution distribution;
    for (const Query& query : queries) {
        if (stage == Stage::Lookup) {
            checksum += field.tree().findRegion(query.position);
            continue;
        }
        if (!field.findDistribution(query.position, distribution)) continue;
        if (stage == Stage::Warp) {
            checksum += distribution.mixture().meanZ[0];
            continue;
        }
        if (bsdf) {
            BsdfApproximation approximation;
            approximation.normal = query.normal;
            approximation.diffuseWeight = 0.6f;
            approximation.glossy = VMFLobe{query.normal, 40.0f, 0.4f};
            distribution.applyBsdfProduct(approximation);
        } else {
            distribution.applyCosineProduct(query.normal);
        }
        if (stage == Stage::Product) {
            checksum += distribution.mixture().weight[0];
            continue;
        }
        const glm::vec3 direction = distribution.sample(query.sampleRandom);
        if (stage == Stage::Sample) {
            checksum += direction.z;
            continue;
        }
        checksum += distribution.pdf(direction) + distribution.pdf(query.secondDirection);
    }
    return checksum;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        std::string path;
        size_t queryCount = 200000;
        int repeats = 5;
        bool bsdf = false;
        uint32_t seed = 1;
        for (int i = 1; i < argc; ++i) {
            const std::string option = argv[i];
            const bool hasValue = i + 1 < argc;
            if (option == "--queries" && hasValue) {
                queryCount = size_t(parsePositive("--queries", argv[++i]));
            } else if (option == "--repeats" && hasValue) {
                repeats = int(parsePositive("--repeats", argv[++i]));
            } else if (option == "--seed" && hasValue) {
                seed = uint32_t(parsePositive("--seed", argv[++i]));
            } else if (option == "--product" && hasValue) {
                const std::string product = argv[++i];
                if (product != "cosine" && product != "bsdf")
                    throw std::invalid_argument("--product: expected cosine or bsdf, got '" +
                                                product + "'");
                bsdf = product == "bsdf";
            } else if (option.rfind("--", 0) != 0 && path.empty()) {
                path = option;
            } else {
                throw std::invalid_argument("unknown or incomplete option '" + option +
                                            "' (usage: bench_guided_vertex FIELD.pgf [--queries N]"
                                            " [--repeats R] [--product cosine|bsdf] [--seed S])");
            }
        }
        if (path.empty()) throw std::invalid_argument("no field file given (FIELD.pgf)");
        const Field field = loadField(path, 1);
        const std::vector<Query> queries = makeQueries(field, queryCount, seed);
        size_t lobeSum = 0, fitted = 0;
        for (const FieldRegion& region : field.regions()) {
            if (!region.fit.valid) continue;
            lobeSum += size_t(region.fit.mixture.lobeCount);
            ++fitted;
        }
        std::printf("field %s: %zu regions (%zu fitted, %.1f lobes avg), %zu tree nodes\n",
                    path.c_str(), field.regions().size(), fitted,
                    fitted ? double(lobeSum) / double(fitted) : 0.0, field.tree().nodes().size());
        std::printf("%zu queries, best of %d, one thread, %s product\n\n", queries.size(), repeats,
                    bsdf ? "BSDF" : "cosine");
        std::printf("| stage | ns per vertex (cumulative) | ns for this stage |\n|---|---|---|\n");
        const char* names[] = {"lookup", "+ warp", "+ product", "+ sample", "+ 2 pdf"};
        double previous = 0.0, checksum = 0.0;
        for (int s = 0; s <= int(Stage::Pdf); ++s) {
            double best = 1e30;
            for (int r = 0; r < repeats; ++r) {
                const auto start = std::chrono::steady_clock::now();
                checksum += runStages(field, queries, Stage(s), bsdf);
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                best = std::min(best, seconds * 1e9 / double(queries.size()));
            }
            std::printf("| %s | %.1f | %.1f |\n", names[s], best, best - previous);
            previous = best;
        }
        std::fprintf(stderr, "checksum %g\n", checksum);
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_guided_vertex: %s\n", error.what());
        return 1;
    }
}
