// Mitsuba's `direct` integrator with its sample counts (PathTracer::directLighting, path_tracer.h):
// at the first surface vertex, N_e light samples and N_b BSDF samples. Each technique averages
// its samples, and a sample of technique a is weighted by the power heuristic of count-weighted
// densities, (n_a p_a)^2 / ((n_e p_e)^2 + (n_b p_b)^2) (Veach 1997, Sec. 9.2: multi-sample
// MIS; Mitsuba 3's direct.cpp scales by the fractions n / (n_e + n_b), the same ratio). A delta
// light or a delta BSDF component has one technique only: weight 1, averaged over its count.
// The dimensions of sample k of each technique are vertex k's (PathDimensions), so one sample of
// each draws the numbers the path tracer draws at its first vertex.
#include <cmath>

#include "host/cpu/guided_direction_sampler.h"
#include "host/cpu/path_tracer.h"
#include "host/cpu/path_tracer_detail.h"
#include "host/sampling.h"

namespace pg {
using namespace path_detail;
namespace {

// The first sample dimension of sample k of either technique: vertex k's block.
uint32_t sampleDimension(int k) {
    return PathDimensions::kFirstVertex + uint32_t(k) * PathDimensions::kPerVertex;
}

}  // namespace

Rgb PathTracer::directLighting(const SurfaceInteraction& si, const Mesh& mesh,
                               const BsdfParams& params, const ShadingFrame& frame,
                               const glm::vec3& wo, int32_t medium, const SampleRng& rng,
                               PathCounters* counters, RayRecorder* recorder) const {
    const int emitterSamples = settings_.directEmitterSamples;
    const int bsdfSamples = settings_.directBsdfSamples;
    const float emitterFraction = float(emitterSamples) / float(emitterSamples + bsdfSamples);
    const float bsdfFraction = float(bsdfSamples) / float(emitterSamples + bsdfSamples);
    const glm::vec3 woLocal = frame.toLocal(wo);
    Rgb radiance(0.0f);

    // Light samples, where the BSDF has a smooth component for them to meet.
    if ((bsdfFlags(params) & (BsdfFlags::Diffuse | BsdfFlags::Glossy)) != 0) {
        for (int k = 0; k < emitterSamples; ++k) {
            const uint32_t dimension = sampleDimension(k);
            LightSample light;
            if (!lights_.sample(si.position.point,
                                rng.get1D(dimension + PathDimensions::kLightSelect),
                                rng.get1D(dimension + PathDimensions::kLightTriangle),
                                rng.get2D(dimension + PathDimensions::kLightPoint), &light))
                continue;
            SurfaceLightSample shadow;
            if (!traceSurfaceLightSample(si, mesh, frame, wo, woLocal, params, light, medium, 0,
                                         counters, recorder, &shadow))
                continue;
            const float weight =
                light.isDelta ? 1.0f
                              : powerHeuristic(light.pdf * emitterFraction,
                                               shadow.bsdfDensity * bsdfFraction);
            radiance += shadow.f * light.value *
                        (weight / (light.pdf * float(emitterSamples))) * shadow.transmittance;
        }
    }

    // BSDF samples, whose rays find emission.
    const VertexDirectionSampler sampler(params, frame, woLocal);
    for (int k = 0; k < bsdfSamples; ++k) {
        const uint32_t dimension = sampleDimension(k);
        VertexDirectionRandom random;
        random.component = rng.get1D(dimension + PathDimensions::kBsdfComponent);
        random.bsdf = rng.get2D(dimension + PathDimensions::kBsdfDirection);
        VertexDirectionSample next;
        if (!sampler.sample(random, &next) || !(next.pdf > 0.0f)) continue;
        const bool delta = (next.flags & BsdfFlags::Specular) != 0;
        glm::vec3 wi;
        if (!continuationDirection(wo, next.wi, si.geometricNormal, woLocal.z, next.wiLocal.z,
                                   delta, &wi))
            continue;
        const Rgb weight = next.f * (std::abs(next.wiLocal.z) / (next.pdf * float(bsdfSamples)));
        if (isBlack(weight) || !isFinite(weight)) continue;
        const Rgb emitted = directEmissionAlong(si, wi, next.pdf, delta, bsdfFraction,
                                                emitterFraction, counters, recorder);
        radiance += weight * emitted;
    }
    return radiance;
}

Rgb PathTracer::directEmissionAlong(const SurfaceInteraction& si, const glm::vec3& wi,
                                    float bsdfPdf, bool delta, float bsdfFraction,
                                    float emitterFraction, PathCounters* counters,
                                    RayRecorder* recorder) const {
    auto weightOf = [&](float lightPdf) {
        return delta ? 1.0f : powerHeuristic(bsdfPdf * bsdfFraction, lightPdf * emitterFraction);
    };
    glm::vec3 origin = offsetRayOrigin(si.position, si.geometricNormal, wi);
    Rgb transmittance(1.0f);
    for (int crossings = 0; crossings <= kMaxNullCrossings; ++crossings) {
        const RayHit hit = embree_.intersect(origin, wi, 0.0f, kInfinity);
        ++counters->rays;
        record(recorder, origin, wi, 0.0f, kInfinity, false);
        if (!hit.hit) {
            Rgb emitted(0.0f);
            for (int lightIndex : lights_.environmentLights()) {
                const Rgb value = lights_.environmentRadiance(lightIndex, wi);
                if (isBlack(value)) continue;
                emitted += value * weightOf(lights_.environmentPdf(lightIndex, wi));
            }
            return transmittance * emitted;
        }
        const Mesh& mesh = scene_.meshes[hit.meshIndex];
        const SurfaceInteraction at = surfaceAtBarycentrics(
            scene_, hit.meshIndex, hit.triangleIndex, hit.u, hit.v, hit.instanceIndex);
        const Material* material =
            mesh.material != kNone ? &scene_.materials[size_t(mesh.material)] : nullptr;
        if (material == nullptr || material->opacity != kNone) {  // passed, as shadow rays pass
            if (material != nullptr)
                transmittance *= 1.0f - materialOpacity(scene_, *material, at.textureLookup());
            if (isBlack(transmittance)) return Rgb(0.0f);
            origin = offsetRayOrigin(at.position, at.geometricNormal, wi);
            continue;
        }
        const int light = lights_.lightOfMesh(hit.meshIndex);
        if (light < 0) return Rgb(0.0f);
        const Rgb emitted = lights_.areaRadiance(light, at, -wi);
        if (isBlack(emitted)) return Rgb(0.0f);
        return transmittance * emitted * weightOf(lights_.areaPdf(light, si.position.point, at));
    }
    return Rgb(0.0f);
}

}  // namespace pg
