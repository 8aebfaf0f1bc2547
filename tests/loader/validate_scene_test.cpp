// validateScene: each invariant of the scene model, broken on purpose, is reported with the
// object's name and source; a consistent scene passes.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenes/builtin_shapes.h"
#include "scenes/scene.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using ::testing::HasSubstr;

// A rectangle with a diffuse material and an area emitter, everything linked.
Scene makeValidScene() {
    Scene scene;
    scene.sourcePath = "valid.xml";
    Material material;
    material.name = "grey";
    material.reflectance = scene.addConstantTexture(Rgb(0.5f));
    material.source = {"valid.xml", 3};
    Mesh mesh = makeRectangleMesh();
    mesh.name = "panel";
    mesh.source = {"valid.xml", 7};
    mesh.material = scene.addMaterial(material);
    int32_t meshIndex = scene.addMesh(mesh);
    Emitter emitter;
    emitter.type = EmitterType::Area;
    emitter.mesh = meshIndex;
    emitter.radiance = Rgb(1.0f);
    emitter.source = {"valid.xml", 8};
    scene.meshes[0].emitter = scene.addEmitter(emitter);
    return scene;
}

std::string validationError(const Scene& scene) {
    try {
        validateScene(scene);
    } catch (const SceneError& error) {
        return error.what();
    }
    return "";
}

TEST(ValidateScene, ConsistentScenePasses) { EXPECT_NO_THROW(validateScene(makeValidScene())); }

TEST(ValidateScene, MediumInvariants) {
    Scene scene = makeValidScene();
    Medium medium;
    medium.name = "fog";
    medium.sigmaA = Rgb(0.1f);
    medium.sigmaS = Rgb(0.5f);
    medium.source = {"valid.xml", 12};
    scene.addMedium(medium);
    scene.meshes[0].interiorMedium = 0;
    scene.camera.medium = 0;
    EXPECT_NO_THROW(validateScene(scene));
    Scene broken = scene;
    broken.media[0].sigmaS.y = -1.0f;
    EXPECT_THAT(validationError(broken), HasSubstr("valid.xml:12: medium 0 'fog'"));
    broken = scene;
    broken.media[0].sigmaA.z = NAN;
    EXPECT_THAT(validationError(broken), HasSubstr("channel 2"));
    broken = scene;
    broken.media[0].phase = PhaseFunctionType::HenyeyGreenstein;
    broken.media[0].g = 1.0f;
    EXPECT_THAT(validationError(broken), HasSubstr("must be in (-1, 1)"));
    broken = scene;
    broken.camera.medium = 3;
    EXPECT_THAT(validationError(broken), HasSubstr("camera: medium index 3"));
    // A null interface bounds media; it cannot emit.
    broken = scene;
    broken.meshes[0].material = kNone;
    EXPECT_THAT(validationError(broken), HasSubstr("cannot be an area emitter"));
    broken.meshes[0].emitter = kNone;
    broken.emitters.clear();
    EXPECT_NO_THROW(validateScene(broken));
}

TEST(ValidateScene, MeshInvariants) {
    Scene scene = makeValidScene();
    scene.meshes[0].positions[2].x = NAN;
    EXPECT_THAT(validationError(scene), HasSubstr("valid.xml:7"));
    scene = makeValidScene();
    scene.meshes[0].triangles[1].z = 17;
    EXPECT_THAT(validationError(scene), HasSubstr("vertex 17"));
    scene = makeValidScene();
    scene.meshes[0].normals.pop_back();
    EXPECT_THAT(validationError(scene), HasSubstr("normals"));
    scene = makeValidScene();
    scene.meshes[0].uvs[0].y = INFINITY;
    EXPECT_THAT(validationError(scene), HasSubstr("uv 0"));
    scene = makeValidScene();
    scene.meshes[0].material = 7;
    EXPECT_THAT(validationError(scene), HasSubstr("material index 7"));
    scene = makeValidScene();
    scene.meshes[0].interiorMedium = 0;  // the scene has no media
    EXPECT_THAT(validationError(scene), HasSubstr("medium index 0"));
    scene = makeValidScene();
    scene.meshes[0].triangles.clear();
    EXPECT_THAT(validationError(scene), HasSubstr("no triangles"));
}

TEST(ValidateScene, EmitterLinkage) {
    Scene scene = makeValidScene();
    scene.emitters[0].mesh = kNone;
    EXPECT_THAT(validationError(scene), HasSubstr("panel"));
    scene = makeValidScene();
    scene.meshes[0].emitter = kNone;
    EXPECT_THAT(validationError(scene), HasSubstr("valid.xml:8"));
    scene = makeValidScene();
    Emitter point;
    point.type = EmitterType::Point;
    point.mesh = 0;
    scene.addEmitter(point);
    EXPECT_THAT(validationError(scene), HasSubstr("only area emitters"));
    scene = makeValidScene();
    scene.emitters[0].radiance.y = NAN;
    EXPECT_THAT(validationError(scene), HasSubstr("radiance"));
    scene = makeValidScene();
    Emitter envmap;
    envmap.type = EmitterType::Envmap;
    envmap.image = 3;
    scene.addEmitter(envmap);
    EXPECT_THAT(validationError(scene), HasSubstr("envmap image"));
}

TEST(ValidateScene, MaterialsTexturesAndCamera) {
    Scene scene = makeValidScene();
    scene.materials[0].reflectance = 42;
    EXPECT_THAT(validationError(scene), HasSubstr("valid.xml:3"));
    scene = makeValidScene();
    scene.materials[0].intIor = 0.0f;
    EXPECT_THAT(validationError(scene), HasSubstr("IOR"));
    scene = makeValidScene();
    scene.materials[0].alphaU = NAN;
    EXPECT_THAT(validationError(scene), HasSubstr("roughness"));
    scene = makeValidScene();
    Texture bitmap;
    bitmap.type = TextureType::Bitmap;
    bitmap.image = 0;
    scene.addTexture(bitmap);
    EXPECT_THAT(validationError(scene), HasSubstr("image index"));
    scene = makeValidScene();
    scene.camera.cameraToWorld[3].x = INFINITY;
    EXPECT_THAT(validationError(scene), HasSubstr("camera"));
    scene = makeValidScene();
    scene.film.width = 0;
    EXPECT_THAT(validationError(scene), HasSubstr("film"));
    scene = makeValidScene();
    scene.settings.samplesPerPixel = 0;
    EXPECT_THAT(validationError(scene), HasSubstr("samples"));
}

// A blend picks between materials listed before it, unmasked, at most kMaxBlendDepth deep.
TEST(ValidateScene, BlendInvariants) {
    auto withBlends = [](int depth) {
        Scene scene = makeValidScene();
        Material metal;
        metal.type = MaterialType::RoughConductor;
        metal.name = "metal";
        const int32_t first = scene.addMaterial(metal);
        int32_t top = 0;
        for (int level = 0; level < depth; ++level) {
            Material blend;
            blend.type = MaterialType::Blend;
            blend.name = "blend " + std::to_string(level);
            blend.source = {"valid.xml", 20 + level};
            blend.blendWeight = scene.addConstantTexture(Rgb(0.3f));
            blend.blendMaterials[0] = level == 0 ? 0 : top;
            blend.blendMaterials[1] = first;
            top = scene.addMaterial(blend);
        }
        scene.meshes[0].material = top;
        return scene;
    };
    EXPECT_NO_THROW(validateScene(withBlends(1)));
    EXPECT_NO_THROW(validateScene(withBlends(kMaxBlendDepth)));
    EXPECT_EQ(materialTree(withBlends(2), 3).size(), 5u);
    EXPECT_THAT(validationError(withBlends(kMaxBlendDepth + 1)),
                HasSubstr("blends are nested 9 deep (at most 8)"));
    Scene scene = withBlends(1);
    scene.materials[2].blendMaterials[1] = 2;  // itself: no cycles
    EXPECT_THAT(validationError(scene),
                HasSubstr("valid.xml:20: material 2 'blend 0': blended material index 2 is not a "
                          "material listed before the blend"));
    scene = withBlends(1);
    scene.materials[2].blendWeight = kNone;
    EXPECT_THAT(validationError(scene), HasSubstr("blend weight: texture index -1 out of range"));
    scene = withBlends(1);
    scene.materials[1].opacity = scene.addConstantTexture(Rgb(0.5f));
    EXPECT_THAT(validationError(scene), HasSubstr("blended material 'metal' has an opacity mask"));
    scene = withBlends(1);
    scene.materials[2].twoSided = true;
    EXPECT_THAT(validationError(scene), HasSubstr("a blend has no normal map, bump map or two-sidedness"));
}

}  // namespace
}  // namespace pg
