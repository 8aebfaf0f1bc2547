// compare TEST.exr REF.exr: prints relMSE the way the paper's authors compute it (see
// host/image_metrics.h), plus MSE, MAPE and each image's mean. Exit status: 0 on success,
// 1 when an image cannot be read or the sizes differ, 2 on a usage error.
// compare --regions CxR TEST.exr REF.exr: the same per cell of a C x R grid, one line each
// (how renders with different pixel filters are compared: region means, not pixels).
// compare --exact TEST.exr REF.exr: bit-for-bit equality of R, G, B and of every float layer,
// and the same set of layers (e.g. a merged render against a single one); exit 0 when
// identical, 3 when not (the first difference is printed).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "host/image_metrics.h"
#include "scenes/io/image_io.h"
#include "scenes/scene_error.h"

namespace {

void printUsage(std::FILE* stream) {
    std::fprintf(stream,
                 "usage: compare TEST.exr REF.exr\n"
                 "  Compares a test image against a reference (EXR, HDR, PNG or JPEG) and prints\n"
                 "  relMSE (per channel (ref-x)^2 / (ref*(ref+2e)+e^2), e = 1e-3, summed over\n"
                 "  R, G, B, lowest int(0.999 N) of the N per-pixel values kept), MSE, MAPE and the means.\n"
                 "usage: compare --exact TEST.exr REF.exr\n"
        "usage: compare --regions CxR TEST.exr REF.exr\n"
        "  The same per cell of a C x R grid (row by row from the top left): the cell,\n"
        "  its mean test / reference ratio per channel and its relMSE.\n"
                 "  Exit 0 when both EXRs have the same float layers and R, G, B and every layer\n"
                 "  are bit-for-bit identical, 3 when they differ (the first difference, or the\n"
                 "  layers only one of them has, is printed).\n");
}

// Bit-for-bit comparison of two float arrays; prints the first difference.
bool identical(const char* what, const std::vector<float>& a, const std::vector<float>& b,
               int width, int channels) {
    if (a.size() != b.size()) {
        std::printf("%s: %zu values vs %zu\n", what, a.size(), b.size());
        return false;
    }
    for (size_t i = 0; i < a.size(); ++i) {
        if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) {
            const size_t pixel = i / size_t(channels);
            std::printf("%s differs first at pixel (%zu, %zu) channel %zu: %.9g vs %.9g\n", what,
                        pixel % size_t(width), pixel / size_t(width), i % size_t(channels),
                        double(a[i]), double(b[i]));
            return false;
        }
    }
    return true;
}

int compareExact(const char* testPath, const char* referencePath) {
    int width = 0, height = 0, referenceWidth = 0, referenceHeight = 0;
    const pg::Image test = pg::readImage(testPath);
    const pg::Image reference = pg::readImage(referencePath);
    const std::vector<pg::ExrLayer> testLayers = pg::readExrLayers(testPath, &width, &height);
    const std::vector<pg::ExrLayer> referenceLayers =
        pg::readExrLayers(referencePath, &referenceWidth, &referenceHeight);
    if (test.width != reference.width || test.height != reference.height) {
        std::printf("size %d x %d vs %d x %d\n", test.width, test.height, reference.width,
                    reference.height);
        return 3;
    }
    bool same = identical("RGB", test.rgb, reference.rgb, test.width, 3);
    size_t layersCompared = 0;
    auto find = [](const std::vector<pg::ExrLayer>& layers, const std::string& name) {
        return std::find_if(layers.begin(), layers.end(),
                            [&](const pg::ExrLayer& l) { return l.name == name; });
    };
    // A layer only one of the files has is a difference.
    for (const pg::ExrLayer& layer : referenceLayers) {
        if (find(testLayers, layer.name) == testLayers.end()) {
            std::printf("layer %s only in %s\n", layer.name.c_str(), referencePath);
            same = false;
        }
    }
    for (const pg::ExrLayer& layer : testLayers) {
        const auto match = find(referenceLayers, layer.name);
        if (match == referenceLayers.end()) {
            std::printf("layer %s only in %s\n", layer.name.c_str(), testPath);
            same = false;
            continue;
        }
        ++layersCompared;
        same = identical(layer.name.c_str(), layer.values, match->values, test.width,
                         layer.channels) && same;
    }
    std::printf("%s: RGB and %zu layers of %d x %d pixels\n", same ? "identical" : "different",
                layersCompared, test.width, test.height);
    return same ? 0 : 3;
}

// "CxR" -> columns, rows (positive integers); false when malformed.
bool parseGrid(const std::string& text, int* columns, int* rows) {
    const size_t x = text.find('x');
    if (x == std::string::npos || x == 0 || x + 1 == text.size()) return false;
    for (size_t i = 0; i < text.size(); ++i)
        if (i != x && !std::isdigit(static_cast<unsigned char>(text[i]))) return false;
    if (x > 6 || text.size() - x - 1 > 6) return false;
    *columns = std::stoi(text.substr(0, x));
    *rows = std::stoi(text.substr(x + 1));
    return *columns > 0 && *rows > 0;
}

double ratio(double test, double reference) {
    return reference != 0.0 ? test / reference : (test == 0.0 ? 1.0 : INFINITY);
}

int compareByRegion(const std::string& grid, const char* testPath, const char* referencePath) {
    int columns = 0, rows = 0;
    if (!parseGrid(grid, &columns, &rows)) {
        std::fprintf(stderr, "compare: error: --regions wants CxR (e.g. 4x3), got '%s'\n",
                     grid.c_str());
        return 2;
    }
    const pg::Image test = pg::readImage(testPath);
    const pg::Image reference = pg::readImage(referencePath);
    const std::vector<pg::RegionComparison> regions =
        pg::compareRegions(test, reference, columns, rows);
    auto printRow = [](const std::string& cell, const std::string& size, const std::string& at,
                       const pg::ImageComparison& c) {
        std::printf("%-9s %-9s %-11s %9.5f %9.5f %9.5f %9.5f %11.5g\n", cell.c_str(), size.c_str(),
                    at.c_str(), ratio(c.testMeanAll, c.referenceMeanAll),
                    ratio(c.testMean.r, c.referenceMean.r), ratio(c.testMean.g, c.referenceMean.g),
                    ratio(c.testMean.b, c.referenceMean.b), c.relMse);
    };
    std::printf("%-9s %-9s %-11s %9s %9s %9s %9s %11s\n", "region", "pixels", "at", "ratio", "R",
                "G", "B", "relMSE");
    for (size_t i = 0; i < regions.size(); ++i) {
        const pg::RegionComparison& r = regions[i];
        // (snprintf, not string concatenation: gcc 12 warns falsely (-Wrestrict) on "(" + s.)
        char cell[48], size[48], at[48];
        std::snprintf(cell, sizeof(cell), "%zu,%zu", i % size_t(columns), i / size_t(columns));
        std::snprintf(size, sizeof(size), "%dx%d", r.width, r.height);
        std::snprintf(at, sizeof(at), "(%d,%d)", r.x0, r.y0);
        printRow(cell, size, at, r.comparison);
    }
    printRow("all", std::to_string(test.width) + "x" + std::to_string(test.height), "",
             pg::compareImages(test, reference));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 4 && std::string(argv[1]) == "--exact") {
        try {
            return compareExact(argv[2], argv[3]);
        } catch (const std::exception& error) {
            std::fprintf(stderr, "compare: error: %s\n", error.what());
            return 1;
        }
    }
    if (argc == 5 && std::string(argv[1]) == "--regions") {
        try {
            return compareByRegion(argv[2], argv[3], argv[4]);
        } catch (const std::exception& error) {
            std::fprintf(stderr, "compare: error: %s\n", error.what());
            return 1;
        }
    }
    if (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
        printUsage(stdout);
        return 0;
    }
    if (argc != 3) {
        printUsage(stderr);
        return 2;
    }
    try {
        // Linear data only: 8-bit inputs are linearised like textures.
        const pg::Image test = pg::readImage(argv[1]);
        const pg::Image reference = pg::readImage(argv[2]);
        const pg::ImageComparison result = pg::compareImages(test, reference);
        std::printf("size        %d x %d (%zu pixels, %zu highest discarded for relMSE)\n",
                    test.width, test.height, result.pixelCount, result.discardedPixels);
        std::printf("relMSE      %.6g\n", result.relMse);
        std::printf("MSE         %.6g\n", result.mse);
        std::printf("MAPE        %.6g\n", result.mape);
        std::printf("mean test   %.6g  (R %.6g  G %.6g  B %.6g)\n", result.testMeanAll,
                    double(result.testMean.r), double(result.testMean.g),
                    double(result.testMean.b));
        std::printf("mean ref    %.6g  (R %.6g  G %.6g  B %.6g)\n", result.referenceMeanAll,
                    double(result.referenceMean.r), double(result.referenceMean.g),
                    double(result.referenceMean.b));
        return 0;
    } catch (const pg::SceneError& error) {
        std::fprintf(stderr, "compare: error: %s\n", error.what());
        return 1;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "compare: error: %s\n", error.what());
        return 1;
    }
}
