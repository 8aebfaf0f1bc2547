// Helpers shared by the io tests: a per-test temporary directory and raw file writing.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace pg::io_test {

// A fresh directory for one test, removed again when the test ends.
class TempDirTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               ("pg_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" +
                info->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ignored;
        std::filesystem::remove_all(dir_, ignored);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    std::string writeFile(const std::string& name, const std::string& bytes) const {
        const std::string p = path(name);
        std::ofstream out(p, std::ios::binary);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        return p;
    }
    std::string writeFile(const std::string& name, const std::vector<unsigned char>& bytes) const {
        return writeFile(name, std::string(bytes.begin(), bytes.end()));
    }
    static std::string readFile(const std::string& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

private:
    std::filesystem::path dir_;
};

// Appends the bytes of a trivially copyable value, little or big endian.
template <typename T>
void appendBytes(std::string& out, T value, bool bigEndian = false) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (bigEndian)
        for (size_t i = sizeof(T); i-- > 0;) out.push_back(char(raw[i]));
    else
        for (size_t i = 0; i < sizeof(T); ++i) out.push_back(char(raw[i]));
}

// Runs `statement`, expects a SceneError whose message contains every one of `parts`.
#define EXPECT_SCENE_ERROR_CONTAINING(statement, ...)                                    \
    do {                                                                                 \
        bool pgThrown = false;                                                           \
        try {                                                                            \
            statement;                                                                   \
        } catch (const ::pg::SceneError& pgError) {                                      \
            pgThrown = true;                                                             \
            const std::string pgMessage = pgError.what();                                \
            for (const std::string& pgPart : std::vector<std::string>{__VA_ARGS__})     \
                EXPECT_NE(pgMessage.find(pgPart), std::string::npos)                     \
                    << "message '" << pgMessage << "' lacks '" << pgPart << "'";         \
        }                                                                                \
        EXPECT_TRUE(pgThrown) << "expected a SceneError from " #statement;               \
    } while (0)

}  // namespace pg::io_test
