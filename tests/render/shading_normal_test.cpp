// Interpolated shading normals must not leak light through a surface: a floor whose vertex
// normals are tilted far from its geometric normal, lit only from below, stays black from
// above (pbrt-v3's rule: reflection vs transmission is decided by the geometric normal too),
// and the same floor lit from above is lit.
#include <cmath>

#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace pg::test {
namespace {

Scene makeTiltedNormalFloor(float lightHeight, EmitterType lightType) {
    Scene scene;
    const int32_t material = addDiffuseMaterial(scene, Rgb(0.8f), true);
    const int32_t floor = addQuadFacing(scene, {-5, 0, -5}, {5, 0, -5}, {5, 0, 5}, {-5, 0, 5},
                                        {0, 1, 0}, material, "floor");
    // Shading normals tilted 70 degrees away from +y.
    const float tilt = glm::radians(70.0f);
    const glm::vec3 tilted(std::sin(tilt), std::cos(tilt), 0.0f);
    scene.meshes[size_t(floor)].normals.assign(4, tilted);
    if (lightType == EmitterType::Point) {
        Emitter point;
        point.type = EmitterType::Point;
        point.radiance = Rgb(10.0f);
        point.position = glm::vec3(1.5f, lightHeight, 0.0f);
        scene.addEmitter(point);
    } else {
        // A large area light parallel to the floor, facing it.
        const int32_t black = addDiffuseMaterial(scene, Rgb(0.0f));
        const glm::vec3 y(0.0f, lightHeight, 0.0f);
        const int32_t light = addQuadFacing(scene, glm::vec3(-3, 0, -3) + y, glm::vec3(3, 0, -3) + y,
                                            glm::vec3(3, 0, 3) + y, glm::vec3(-3, 0, 3) + y,
                                            {0, 0, 0}, black, "light");
        makeAreaLight(scene, light, Rgb(5.0f));
    }
    scene.camera = lookAtCamera({0, 0.5f, 0}, {0, 0, 0}, {0, 0, 1}, 40.0f);  // below any light
    scene.film.width = 16;
    scene.film.height = 16;
    scene.film.filter = FilterType::Box;
    scene.film.filterRadius = 0.5f;
    return scene;
}

TEST(ShadingNormals, LightBelowTheGeometricSurfaceDoesNotLeakThrough) {
    for (EmitterType type : {EmitterType::Point, EmitterType::Area}) {
        for (LightingStrategy strategy : {LightingStrategy::NeeMis, LightingStrategy::BsdfSamplingOnly}) {
            RenderOptions options;
            options.lightingStrategy = strategy;
            const RenderResult below = renderWith(makeTiltedNormalFloor(-1.0f, type), 8, 2, 1, options);
            EXPECT_EQ(imageMean(below.color.rgb), 0.0) << "light type " << int(type);
            const RenderResult above = renderWith(makeTiltedNormalFloor(1.0f, type), 8, 2, 1, options);
            if (type == EmitterType::Area || strategy == LightingStrategy::NeeMis) {
                EXPECT_GT(imageMean(above.color.rgb), 0.01) << "light type " << int(type);
            }
        }
    }
}

// The same floor as a mirror (Fresnel 1) facing the area light of radiance 5: the
// camera's reflections about the tilted normals all point below the floor. From below the light
// must not leak through; from above every pixel sees it (the delta direction is mirrored across
// the floor's plane onto the side of its reflection, path_tracer.cpp continuationDirection;
// ending those paths instead rendered the lit mirror black).
TEST(ShadingNormals, MirrorWithTiltedNormalsReflectsAndDoesNotLeak) {
    auto mirrorFloor = [](float lightHeight) {
        Scene scene = makeTiltedNormalFloor(lightHeight, EmitterType::Area);
        Material mirror;
        mirror.type = MaterialType::Conductor;  // eta 0, k 1: |r| = 1 at every angle
        scene.materials[0] = mirror;  // the floor's
        return scene;
    };
    const RenderResult below = renderWith(mirrorFloor(-1.0f), 8, 2, 1);
    EXPECT_EQ(imageMean(below.color.rgb), 0.0);
    const RenderResult above = renderWith(mirrorFloor(1.0f), 8, 2, 1);
    EXPECT_NEAR(imageMean(above.color.rgb), 5.0, 5e-5);
}

}  // namespace
}  // namespace pg::test
