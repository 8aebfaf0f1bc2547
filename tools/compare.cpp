// compare TEST.exr REF.exr: prints relMSE the way the paper's authors compute it (see
// host/image_metrics.h), plus MSE, MAPE and each image's mean. Exit status: 0 on success,
// 1 when an image cannot be read or the sizes differ, 2 on a usage error.
#include <cstdio>
#include <exception>
#include <string>

#include "host/image_metrics.h"
#include "scenes/io/image_io.h"
#include "scenes/scene_error.h"

namespace {

void printUsage(std::FILE* stream) {
    std::fprintf(stream,
                 "usage: compare TEST.exr REF.exr\n"
                 "  Compares a test image against a reference (EXR, HDR, PNG or JPEG) and prints\n"
                 "  relMSE (per channel (ref-x)^2 / (ref*(ref+2e)+e^2), e = 1e-3, summed over\n"
                 "  R, G, B, lowest int(0.999 N) of the N per-pixel values kept), MSE, MAPE and the means.\n");
}

}  // namespace

int main(int argc, char** argv) {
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
