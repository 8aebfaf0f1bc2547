// The flattened LightSet (host/lights/light_set.h) in a compute shader: light selection by power,
// sampling every light type and the densities and radiance MIS needs, line for line as the CPU
// computes them, on the tables device_scene.cpp copied from it. Included by
// shaders/include/scene_access.glsl (which declares the buffers); not on its own.
#ifndef PG_SHADERS_INCLUDE_SCENE_LIGHTS_GLSL
#define PG_SHADERS_INCLUDE_SCENE_LIGHTS_GLSL

// A direction towards a light chosen by pgSampleLight and what arrives along it (LightSample).
struct PgLightSample {
    int lightIndex;  // into pgSceneLights; -1 when nothing was sampled
    // Radiance arriving along wi for area/environment lights; intensity / d^2 for point and
    // spot; irradiance for directional. Contribution = f * value * |cos| / pdf.
    vec3 value;
    vec3 wi;    // unit, from the reference point towards the light
    // Solid-angle density including the selection probability; for delta lights the selection
    // probability alone.
    float pdf;
    bool isDelta;
    bool isInfinite;
    // The point on the light for finite lights (area: with error bound and geometric normal).
    PointWithError pointOnLight;
    vec3 lightNormal;
    bool lightHasSurface;
    int triangle;  // area lights: the sampled triangle of the light's mesh (mesh-local), else -1
};

uint pgLightCount() { return pgScene.lightCount; }
// Probability that pgSampleLight picks light `lightIndex`.
float pgLightSelectionProbability(uint lightIndex) {
    return pgSceneLights[lightIndex].selectionProbability;
}
// The area light attached to scene mesh `meshIndex`, or -1.
int pgLightOfMesh(uint meshIndex) {
    const uint light = pgSceneMeshes[meshIndex].light;
    return light == PG_SCENE_NONE ? -1 : int(light);
}
// Lights a ray leaving the scene sees (Constant, Envmap): count and the i-th light index.
uint pgEnvironmentLightCount() { return pgScene.environmentLightCount; }
uint pgEnvironmentLightIndex(uint i) { return pgSceneEnvironmentLights[i]; }

// ---- Environment maps (EnvironmentMap) ----------------------------------------------------

// Density of the map's PiecewiseConstant2D at p in [0, 1)^2.
float pgEnvironmentMapUvPdf(SceneEnvironmentMap map, vec2 p) {
    if (!(p.y >= 0.0f && p.y < 1.0f)) return 0.0f;
    const SceneDistribution marginal = pgSceneDistributions[map.marginal];
    const int row = min(int(p.y * float(marginal.count)), int(marginal.count) - 1);
    return pgDistributionPdf(marginal, p.y) *
           pgDistributionPdf(pgSceneDistributions[map.firstConditional + uint(row)], p.x);
}

// A point of the map's PiecewiseConstant2D and its density.
vec2 pgEnvironmentMapSampleUv(SceneEnvironmentMap map, vec2 u, out float density) {
    float marginalDensity, conditionalDensity;
    int row, column;
    const float y = pgDistributionSampleContinuous(pgSceneDistributions[map.marginal], u.y,
                                                   marginalDensity, row);
    const float x = pgDistributionSampleContinuous(
        pgSceneDistributions[map.firstConditional + uint(row)], u.x, conditionalDensity, column);
    density = marginalDensity * conditionalDensity;
    return vec2(x, y);
}

vec3 pgEnvironmentMapLookup(SceneEnvironmentMap map, vec2 uv) {
    const SceneImage image = pgSceneImages[map.image];
    return pgEnvironmentImageLookup(image.firstFloat, int(image.width), int(image.height),
                                    map.scale, uv);
}

vec3 pgEnvironmentMapToLocal(SceneEnvironmentMap map, vec3 direction) {
    return pgRotateDirection(map.worldToLocal0, map.worldToLocal1, map.worldToLocal2, direction);
}

// Radiance arriving from world direction `direction` (unit).
vec3 pgEnvironmentMapRadiance(SceneEnvironmentMap map, vec3 direction) {
    return pgEnvironmentMapLookup(map, pgEnvmapDirectionToUv(pgEnvironmentMapToLocal(map, direction)));
}

// Solid-angle density of `direction` (unit, world) under pgEnvironmentMapSample.
float pgEnvironmentMapPdf(SceneEnvironmentMap map, vec3 direction) {
    const vec3 local = pgEnvironmentMapToLocal(map, direction);
    return pgEnvmapSolidAnglePdf(pgEnvironmentMapUvPdf(map, pgEnvmapDirectionToUv(local)), local.y);
}

// A world direction with density `pdf` (0 on a pole), and its radiance. The density is the one
// pgEnvironmentMapPdf computes for the direction, as on the CPU (MIS sees one density).
vec3 pgEnvironmentMapSample(SceneEnvironmentMap map, vec2 u, out vec3 direction, out float pdf) {
    float uvDensity;
    const vec2 uv = pgEnvironmentMapSampleUv(map, u, uvDensity);
    const vec3 local = pgEnvmapUvToDirection(uv);
    const float sinTheta = sin(kPgPi * uv.y);
    direction = pgRotateDirection(map.localToWorld0, map.localToWorld1, map.localToWorld2, local);
    if (sinTheta <= 0.0f || uvDensity <= 0.0f) {
        pdf = 0.0f;
        return vec3(0.0f);
    }
    pdf = pgEnvironmentMapPdf(map, direction);
    return pgEnvironmentMapLookup(map, uv);
}

// ---- The LightSet ---------------------------------------------------------------------------

// Radiance area light `lightIndex` emits from surface point `hit` towards `wo` (unit, away).
vec3 pgAreaRadiance(uint lightIndex, SurfaceInteraction hit, vec3 wo) {
    const SceneLight light = pgSceneLights[lightIndex];
    if ((light.flags & PG_LIGHT_TWO_SIDED) == 0u && !(dot(hit.shadingNormal, wo) > 0.0f))
        return vec3(0.0f);
    if (light.texture == PG_SCENE_NONE) return light.emission;
    return light.emission * pgEvalTexture(light.texture, pgTextureLookup(hit));
}

// Solid-angle density with which pgSampleLight from `reference` produces the point `hit` on
// area light `lightIndex` (selection probability included).
float pgAreaPdf(uint lightIndex, vec3 reference, SurfaceInteraction hit) {
    const SceneLight light = pgSceneLights[lightIndex];
    // The light-type hooks guard in branches and stores of their own, never as one operand of
    // && with a run-time value (shaders/shared/bsdf/dispatch.h says why).
    bool sphereCone = false;
    if (kSceneHasSphereLights) {
        sphereCone = (light.flags & PG_LIGHT_SPHERE) != 0u &&
                     pgSphereConeApplies(reference, light.position, light.sphereRadius);
    }
    if (sphereCone) {
        return light.selectionProbability *
               pgSphereConePdf(reference, light.position, light.sphereRadius);
    }
    const vec3 toLight = hit.position.point - reference;
    const float distanceSquared = dot(toLight, toLight);
    if (!(distanceSquared > 0.0f)) return 0.0f;
    const float cosLight = abs(dot(hit.geometricNormal, toLight)) / sqrt(distanceSquared);
    return pgAreaSolidAnglePdf(light.selectionProbability, distanceSquared, cosLight, light.area);
}

// Radiance environment light `lightIndex` sends along -direction (seen looking along it).
vec3 pgEnvironmentRadiance(uint lightIndex, vec3 direction) {
    const SceneLight light = pgSceneLights[lightIndex];
    if (kSceneHasConstantLights) {
        if (light.type == PG_LIGHT_CONSTANT) return light.emission;
    }
    if (kSceneHasEnvmap) {
        if (light.type == PG_LIGHT_ENVMAP)
            return pgEnvironmentMapRadiance(pgSceneEnvironmentMaps[light.environmentMap], direction);
    }
    return vec3(0.0f);
}

// Solid-angle density with which pgSampleLight produces `direction` from environment light
// `lightIndex` (selection probability included).
float pgEnvironmentPdf(uint lightIndex, vec3 direction) {
    const SceneLight light = pgSceneLights[lightIndex];
    if (kSceneHasConstantLights) {
        if (light.type == PG_LIGHT_CONSTANT) return light.selectionProbability * kPgInv4Pi;
    }
    if (kSceneHasEnvmap) {
        if (light.type == PG_LIGHT_ENVMAP) {
            return light.selectionProbability *
                   pgEnvironmentMapPdf(pgSceneEnvironmentMaps[light.environmentMap], direction);
        }
    }
    return 0.0f;
}

// Picks a light by power (uSelect) and a point / direction on it (uTriangle, uPoint) as seen
// from `reference`, as LightSet::sample. Returns false when nothing could be sampled (no
// lights, zero value or a sample on the light's back side); `s` is then unspecified.
bool pgSampleLight(vec3 reference, float uSelect, float uTriangle, vec2 uPoint,
                   out PgLightSample s) {
    s.lightIndex = -1;
    s.value = vec3(0.0f);
    s.wi = vec3(0.0f, 0.0f, 1.0f);
    s.pdf = 0.0f;
    s.isDelta = false;
    s.isInfinite = false;
    s.pointOnLight.point = vec3(0.0f);
    s.pointOnLight.error = vec3(0.0f);
    s.lightNormal = vec3(0.0f);
    s.lightHasSurface = false;
    s.triangle = -1;
    if (pgScene.lightCount == 0u) return false;
    float selectionPdf, remapped;
    const int lightIndex = pgDistributionSampleDiscrete(pgSceneDistributions[pgScene.lightSelection],
                                                        uSelect, selectionPdf, remapped);
    if (!(selectionPdf > 0.0f)) return false;
    const SceneLight light = pgSceneLights[lightIndex];
    s.lightIndex = lightIndex;
    s.isDelta = pgIsDeltaLight(light.type);
    s.isInfinite = pgIsInfiniteLight(light.type);
    // Which branch below applies, each hook in a store of its own (see pgAreaPdf).
    bool sphereCone = false;
    if (kSceneHasAreaLights && kSceneHasSphereLights) {
        sphereCone = light.type == PG_LIGHT_AREA && (light.flags & PG_LIGHT_SPHERE) != 0u &&
                     pgSphereConeApplies(reference, light.position, light.sphereRadius);
    }
    bool area = false;
    if (kSceneHasAreaLights) area = light.type == PG_LIGHT_AREA;
    bool pointOrSpot = false;
    if (kSceneHasPointLights) pointOrSpot = light.type == PG_LIGHT_POINT;
    if (kSceneHasSpotLights) pointOrSpot = pointOrSpot || light.type == PG_LIGHT_SPOT;
    bool projector = false;
    if (kSceneHasProjectorLights) projector = light.type == PG_LIGHT_PROJECTOR;
    bool constant = false;
    if (kSceneHasConstantLights) constant = light.type == PG_LIGHT_CONSTANT;
    bool envmap = false;
    if (kSceneHasEnvmap) envmap = light.type == PG_LIGHT_ENVMAP;
    bool directional = false;
    if (kSceneHasDirectionalLights) directional = light.type == PG_LIGHT_DIRECTIONAL;
    if (sphereCone) {
        const SphereConeSample cone =
            pgSampleSphereCone(reference, light.position, light.sphereRadius, uPoint);
        s.wi = cone.direction;
        s.value = light.emission;  // outward normals: the visible cap emits
        s.pdf = selectionPdf * cone.pdf;
        s.pointOnLight = cone.point;
        s.lightNormal = cone.normal;
        s.lightHasSurface = true;
    } else if (area) {
        float triangleProbability, triangleRemapped;
        const int triangle = pgDistributionSampleDiscrete(pgSceneDistributions[light.distribution],
                                                          uTriangle, triangleProbability,
                                                          triangleRemapped);
        const vec2 b = pgSampleUniformTriangle(uPoint);
        const SurfaceInteraction onLight = pgSurfaceAtBarycentrics(
            pgSceneMeshes[light.mesh].firstTriangle + uint(triangle), b.x, b.y);
        const vec3 toLight = onLight.position.point - reference;
        const float distanceSquared = dot(toLight, toLight);
        if (!(distanceSquared > 0.0f)) return false;
        s.wi = toLight / sqrt(distanceSquared);
        const float cosLight = abs(dot(onLight.geometricNormal, s.wi));
        if (!(cosLight > 0.0f)) return false;
        s.value = pgAreaRadiance(uint(lightIndex), onLight, -s.wi);
        s.pdf = pgAreaSolidAnglePdf(selectionPdf, distanceSquared, cosLight, light.area);
        s.pointOnLight = onLight.position;
        s.lightNormal = onLight.geometricNormal;
        s.lightHasSurface = true;
        s.triangle = triangle;
    } else if (pointOrSpot) {
        const vec3 toLight = light.position - reference;
        const float distanceSquared = dot(toLight, toLight);
        if (!(distanceSquared > 0.0f)) return false;
        s.wi = toLight / sqrt(distanceSquared);
        float falloff = 1.0f;
        vec3 projected = vec3(1.0f);  // a spot's texture
        bool spot = false;
        if (kSceneHasSpotLights) spot = light.type == PG_LIGHT_SPOT;
        if (spot) {
            falloff = pgSpotFalloff(dot(-s.wi, light.direction), light.cosCutoff,
                                    light.cosBeamWidth, light.cutoffRadians,
                                    light.beamWidthRadians);
            if (light.texture != PG_SCENE_NONE && falloff > 0.0f) {
                const vec3 local = vec3(dot(light.worldToLocal0, -s.wi), dot(light.worldToLocal1, -s.wi),
                                        dot(light.worldToLocal2, -s.wi));
                projected = pgEvalTexture(
                    light.texture, pgTextureLookupAtUv(pgSpotTextureUv(local, light.tanCutoff)));
            }
        }
        s.value = light.emission * projected * (falloff / distanceSquared);
        s.pdf = selectionPdf;
        s.pointOnLight.point = light.position;
    } else if (projector) {
        const vec3 toLight = light.position - reference;
        const float distanceSquared = dot(toLight, toLight);
        if (!(distanceSquared > 0.0f)) return false;
        s.wi = toLight / sqrt(distanceSquared);
        const vec3 offset = -toLight;  // the reference point relative to the projector
        const vec3 local = vec3(dot(light.worldToLocal0, offset), dot(light.worldToLocal1, offset),
                                dot(light.worldToLocal2, offset));
        const vec2 uv = pgProjectorUv(local, light.projectorCot, light.projectorAspect);
        if (!pgProjectorSees(local, uv)) return false;
        s.value = light.emission * pgEvalTexture(light.texture, pgTextureLookupAtUv(uv)) *
                  pgProjectorFactor(local.z, light.direction, s.wi);
        s.pdf = selectionPdf;
        s.pointOnLight.point = light.position;
    } else if (constant) {
        s.wi = pgSampleUniformSphere(uPoint);
        s.value = light.emission;
        s.pdf = selectionPdf * kPgInv4Pi;
    } else if (envmap) {
        float directionPdf;
        s.value = pgEnvironmentMapSample(pgSceneEnvironmentMaps[light.environmentMap], uPoint,
                                         s.wi, directionPdf);
        s.pdf = selectionPdf * directionPdf;
    } else if (directional) {
        s.wi = -light.direction;
        s.value = light.emission;
        s.pdf = selectionPdf;
    }
    // As the CPU tests it (a NaN value passes there too).
    return !(!(s.pdf > 0.0f) || pgMaxComponent(s.value) <= 0.0f);
}

#endif  // PG_SHADERS_INCLUDE_SCENE_LIGHTS_GLSL
