// The `compare` tool end to end: output and exit codes for equal images, different images,
// mismatched sizes, unreadable files and wrong usage.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "io_test_files.h"
#include "scenes/io/image_io.h"

namespace pg {
namespace {

class CompareToolTest : public io_test::TempDirTest {
protected:
    void SetUp() override {
        TempDirTest::SetUp();
        tool_ = std::string(PG_BINARY_DIR) + "/compare";
        ASSERT_TRUE(std::filesystem::exists(tool_))
            << tool_ << " not found: build the `compare` target before running io_tests";
    }
    // Runs compare with `arguments`; returns the exit status, stdout+stderr in *output.
    int run(const std::string& arguments, std::string* output) {
        const std::string log = path("compare.log");
        const int status = std::system((tool_ + " " + arguments + " > " + log + " 2>&1").c_str());
        *output = readFile(log);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::string writeConstantExr(const std::string& name, int width, int height, float value) {
        Image image;
        image.width = width;
        image.height = height;
        image.rgb.assign(3 * size_t(width) * size_t(height), value);
        writeExr(path(name), image);
        return path(name);
    }
    std::string tool_;
};

TEST_F(CompareToolTest, IdenticalImagesGiveZeroAndExitZero) {
    const std::string a = writeConstantExr("a.exr", 8, 4, 0.5f);
    std::string output;
    EXPECT_EQ(run(a + " " + a, &output), 0) << output;
    EXPECT_NE(output.find("relMSE      0\n"), std::string::npos) << output;
    EXPECT_NE(output.find("MSE         0\n"), std::string::npos) << output;
    EXPECT_NE(output.find("mean test   0.5"), std::string::npos) << output;
}

TEST_F(CompareToolTest, ReportsRelMseOfDifferentImages) {
    // Reference 1, test 3: per channel (1 - 3)^2 / (1 (1 + 2e) + e^2) = 4 / 1.001^2, times 3.
    const std::string test = writeConstantExr("test.exr", 4, 4, 3.0f);
    const std::string reference = writeConstantExr("ref.exr", 4, 4, 1.0f);
    std::string output;
    EXPECT_EQ(run(test + " " + reference, &output), 0) << output;
    char expected[64];
    std::snprintf(expected, sizeof expected, "relMSE      %.6g\n", 12.0 / (1.001 * 1.001));
    EXPECT_NE(output.find(expected), std::string::npos) << output << " lacks " << expected;
    EXPECT_NE(output.find("MSE         4\n"), std::string::npos) << output;
    EXPECT_NE(output.find("mean ref    1"), std::string::npos) << output;
}

TEST_F(CompareToolTest, MismatchedSizesAreAnError) {
    const std::string a = writeConstantExr("a.exr", 8, 4, 0.5f);
    const std::string b = writeConstantExr("b.exr", 4, 8, 0.5f);
    std::string output;
    EXPECT_EQ(run(a + " " + b, &output), 1);
    EXPECT_NE(output.find("8 x 4"), std::string::npos) << output;
    EXPECT_NE(output.find("same size"), std::string::npos) << output;
}

TEST_F(CompareToolTest, UnreadableFilesAndUsageErrors) {
    const std::string a = writeConstantExr("a.exr", 2, 2, 0.5f);
    std::string output;
    EXPECT_EQ(run(a + " " + path("missing.exr"), &output), 1);
    EXPECT_NE(output.find("missing.exr: cannot open"), std::string::npos) << output;
    const std::string garbage = writeFile("garbage.exr", std::string("not an image at all"));
    EXPECT_EQ(run(garbage + " " + a, &output), 1);
    EXPECT_NE(output.find("garbage.exr"), std::string::npos) << output;
    EXPECT_EQ(run(a, &output), 2);
    EXPECT_NE(output.find("usage: compare"), std::string::npos) << output;
    EXPECT_EQ(run("--help", &output), 0);
}

TEST_F(CompareToolTest, ExactComparesEveryBitAndTheSetOfLayers) {
    Image image;
    image.width = 3;
    image.height = 2;
    image.rgb = {0.1f, 0.2f, 0.3f, 1.0f, 2.0f, 3.0f, 0.0f, 0.5f, 0.25f,
                 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f, 0.125f, 0.0625f, 1e-8f};
    const ExrLayer variance{"variance", 3, std::vector<float>(18, 0.5f)};
    writeExr(path("a.exr"), image, {variance});
    writeExr(path("b.exr"), image, {variance});
    std::string output;
    EXPECT_EQ(run("--exact " + path("a.exr") + " " + path("b.exr"), &output), 0) << output;
    EXPECT_NE(output.find("identical: RGB and 1 layers"), std::string::npos) << output;
    // One bit of one value.
    Image changed = image;
    changed.rgb[7] = std::nextafter(changed.rgb[7], 10.0f);
    writeExr(path("c.exr"), changed, {variance});
    EXPECT_EQ(run("--exact " + path("c.exr") + " " + path("a.exr"), &output), 3) << output;
    EXPECT_NE(output.find("RGB differs first at pixel (2, 0) channel 1"), std::string::npos)
        << output;
    // A layer only one of them has, either way round.
    writeExr(path("d.exr"), image);
    EXPECT_EQ(run("--exact " + path("d.exr") + " " + path("a.exr"), &output), 3) << output;
    EXPECT_NE(output.find("layer variance only in"), std::string::npos) << output;
    EXPECT_EQ(run("--exact " + path("a.exr") + " " + path("d.exr"), &output), 3) << output;
}

}  // namespace
}  // namespace pg
