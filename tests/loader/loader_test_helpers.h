// Shared helpers of the loader tests: wrap XML bodies in a <scene>, capture error messages,
// look for warnings, and write small files into a temporary folder.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene.h"
#include "scenes/scene_error.h"

namespace pg::loader_test {

// `<scene version="3.0.0">` on line 1, `body` from line 2 on, `</scene>` after it.
inline std::string sceneXml(const std::string& body, const std::string& version = "3.0.0") {
    return "<scene version=\"" + version + "\">\n" + body + "\n</scene>\n";
}

inline Scene load(const std::string& body, const MitsubaLoadOptions& options = {},
                  const std::string& version = "3.0.0") {
    return loadMitsubaSceneFromString(sceneXml(body, version), "test.xml", options);
}

// The SceneError message of loading `body`, or "" when it loads (which the caller's
// expectation on the message then reports).
inline std::string loadError(const std::string& body, const MitsubaLoadOptions& options = {},
                             const std::string& version = "3.0.0") {
    try {
        load(body, options, version);
    } catch (const SceneError& error) {
        return error.what();
    }
    return "";
}

// The unit normal of a mesh triangle from its winding, cross(p1 - p0, p2 - p0).
inline glm::vec3 faceNormal(const Mesh& mesh, size_t triangle) {
    const glm::uvec3& t = mesh.triangles[triangle];
    return glm::normalize(glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                     mesh.positions[t.z] - mesh.positions[t.x]));
}

inline int countWarningsContaining(const Scene& scene, const std::string& text) {
    int count = 0;
    for (const std::string& warning : scene.warnings)
        if (warning.find(text) != std::string::npos) ++count;
    return count;
}

inline std::string allWarnings(const Scene& scene) {
    std::string text;
    for (const std::string& warning : scene.warnings) text += warning + "\n";
    return text;
}

// A fresh temporary folder, removed with everything in it at the end of the test.
class TemporaryFolder {
public:
    TemporaryFolder() {
        const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = std::filesystem::temp_directory_path() /
                ("pg_loader_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
                 std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TemporaryFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    // Writes `content` to `name` (sub-folders created) and returns the full path.
    std::string write(const std::string& name, const std::string& content) const {
        std::filesystem::path file = path_ / name;
        std::filesystem::create_directories(file.parent_path());
        std::ofstream(file, std::ios::binary) << content;
        return file.string();
    }
    std::string path(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

}  // namespace pg::loader_test
