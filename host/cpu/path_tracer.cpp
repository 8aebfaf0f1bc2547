#include "host/cpu/path_tracer.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "host/bsdf/bsdf.h"
#include "host/cpu/guided_direction_sampler.h"
#include "host/cpu/path_tracer_detail.h"
#include "host/media/homogeneous_medium.h"
#include "host/media/phase_function.h"
#include "host/ray_offset.h"
#include "host/sampling.h"
#include "host/surface_interaction.h"
#include "shaders/shared/opacity_mask_shared.h"

namespace pg {
using namespace path_detail;

PathTracer::PathTracer(const Scene& scene, const EmbreeScene& embree, const LightSet& lights,
                       const PathTracerSettings& settings)
    : scene_(scene), embree_(embree), lights_(lights), settings_(settings),
      passThrough_(scene.hasVolumetrics() || scene.hasOpacityMasks()) {
    for (const Mesh& mesh : scene.meshes) {
        if (mesh.triangles.empty() || mesh.material == kNone) continue;  // kNone: null interface
        if (mesh.material < 0 || size_t(mesh.material) >= scene.materials.size()) {
            throw std::runtime_error("mesh '" + mesh.name + "' (" + mesh.source.str() +
                                     ") has no valid material (index " +
                                     std::to_string(mesh.material) + ")");
        }
    }
}

Rgb PathTracer::shadowTransmittance(const glm::vec3& origin, const glm::vec3& direction,
                                    float tMax, int32_t medium, int nullBudget,
                                    PathCounters* counters, RayRecorder* recorder) const {
    if (!passThrough_) {
        ++counters->rays;
        record(recorder, origin, direction, 0.0f, tMax, true);
        return embree_.occluded(origin, direction, 0.0f, tMax) ? Rgb(0.0f) : Rgb(1.0f);
    }
    Rgb transmittance(1.0f);
    glm::vec3 from = origin;
    const float length = glm::length(direction);
    int nullsCrossed = 0;
    for (int crossing = 0; crossing <= kMaxNullCrossings; ++crossing) {
        const RayHit hit = embree_.intersect(from, direction, 0.0f, tMax);
        ++counters->rays;
        record(recorder, from, direction, 0.0f, tMax, false);
        const float reach = hit.hit ? hit.t : tMax;
        if (medium != kNone)
            transmittance *= mediumTransmittance(scene_.media[size_t(medium)].sigmaT(), reach * length);
        if (!hit.hit) return transmittance;
        const Mesh& mesh = scene_.meshes[hit.meshIndex];
        const Material* material =
            mesh.material != kNone ? &scene_.materials[size_t(mesh.material)] : nullptr;
        if (material != nullptr && material->opacity == kNone) return Rgb(0.0f);  // opaque
        if (material == nullptr && nullsCrossed++ == nullBudget) return Rgb(0.0f);
        const SurfaceInteraction si = surfaceAtBarycentrics(
            scene_, hit.meshIndex, hit.triangleIndex, hit.u, hit.v, hit.instanceIndex);
        if (material != nullptr) transmittance *= 1.0f - materialOpacity(scene_, *material, si.textureLookup());
        if (isBlack(transmittance)) return Rgb(0.0f);
        medium = mediumAfterSurface(mesh, si.geometricNormal, direction, medium);
        from = offsetRayOrigin(si.position, si.geometricNormal, direction);
        tMax -= hit.t;  // the end point stays where it was (+inf stays +inf)
    }
    return Rgb(0.0f);
}

bool PathTracer::survivesRussianRoulette(const SampleRng& rng, uint32_t dimension, int depth,
                                         float etaScale, Rgb* throughput) const {
    if (!settings_.russianRoulette || depth + 1 < settings_.russianRouletteDepth) return true;
    const float rrThroughput = maxComponent(*throughput * etaScale);
    if (rrThroughput >= 1.0f) return true;
    const float terminate = std::max(0.0f, 1.0f - rrThroughput);
    if (rng.get1D(dimension + PathDimensions::kRussianRoulette) < terminate) return false;
    *throughput /= 1.0f - terminate;
    return true;
}

int PathTracer::shadowNullBudget(int depth) const {
    if (!settings_.nullInterfacesCountDepth || settings_.maxDepth < 0) return -1;
    return std::max(settings_.maxDepth - depth - 2, 0);
}

bool PathTracer::traceSurfaceLightSample(const SurfaceInteraction& si, const Mesh& mesh,
                                         const ShadingFrame& frame, const glm::vec3& wo,
                                         const glm::vec3& woLocal, const BsdfParams& params,
                                         const LightSample& light, int32_t medium, int depth,
                                         PathCounters* counters, RayRecorder* recorder,
                                         SurfaceLightSample* out) const {
    const glm::vec3& ng = si.geometricNormal;
    const glm::vec3 wiLocal = frame.toLocal(light.wi);
    if (!sidesAgree(wo, light.wi, ng, woLocal.z, wiLocal.z)) return false;
    // For MIS: value and density in one call.
    out->f = bsdfEvalPdf(params, woLocal, wiLocal, &out->bsdfDensity) * std::abs(wiLocal.z);
    if (isBlack(out->f)) return false;
    glm::vec3 origin, direction;
    float tMax;
    if (light.isInfinite) {
        origin = offsetRayOrigin(si.position, ng, light.wi);
        direction = light.wi;
        tMax = kInfinity;
    } else {
        const ShadowSegment segment =
            light.lightHasSurface
                ? spawnShadowSegment(si.position, ng, light.pointOnLight, light.lightNormal)
                : spawnShadowSegmentToPoint(si.position, ng, light.pointOnLight.point);
        origin = segment.origin;
        direction = segment.direction;
        tMax = segment.tMax;
    }
    out->transmittance =
        shadowTransmittance(origin, direction, tMax, mediumAfterSurface(mesh, ng, light.wi, medium),
                            shadowNullBudget(depth), counters, recorder);
    return !isBlack(out->transmittance);
}

PathResult PathTracer::trace(const Ray& cameraRay, const SampleRng& rng, PathCounters* counters,
                             RayRecorder* recorder, const PathGuiding* guiding) const {
    PathResult result;
    if (settings_.maxDepth == 0) return result;  // Mitsuba: max depth 0 renders nothing
    const guiding::Field* field = guiding != nullptr ? guiding->field : nullptr;
    TrainingPathRecorder* training =
        guiding != nullptr && guiding->trainingSamples != nullptr ? guiding->recorder : nullptr;
    if (training != nullptr) training->beginPath();
    // Training weight of direct light minus its render weight (training_path.h).
    auto trainingWeightExcess = [&](float renderWeight) {
        return guiding->misWeightedDirectLight ? 0.0f : 1.0f - renderWeight;
    };
    const LightingStrategy strategy = settings_.strategy;
    Rgb radiance(0.0f);
    Rgb throughput(1.0f);
    float etaScale = 1.0f;          // product of (eta_o / eta_i)^2 over refractions (pbrt-v4)
    bool previousWasDelta = true;   // the camera counts as a delta "bounce": no MIS at depth 0
    float previousBsdfPdf = 0.0f;   // solid-angle pdf of the direction that led here
    glm::vec3 previousPoint(0.0f);  // reference point of that direction (for light pdfs)
    Ray ray = cameraRay;
    int32_t medium = scene_.camera.medium;  // the medium the current ray travels in
    uint32_t vertexIndex = 0;   // vertices so far, the block of sample dimensions (== depth
                                // unless null interfaces were crossed)
    uint32_t segmentIndex = 0;  // ray segments through media (free-flight sample dimensions)
    float travelled = 0.0f;     // distance along the ray before the last null interface
    int nullCrossings = 0;      // null interfaces (and masks) passed in a row
    uint32_t maskHits = 0;      // hits on masked surfaces (alpha-test sample dimensions)
    bool firstVertex = true;    // no surface or medium vertex yet (albedo and normal layers)

    // Rebuilt at every guided vertex (one object per path: its mixture is 1 KiB).
    guiding::GuidingDistribution distribution;
    for (int depth = 0;; ++depth, ++vertexIndex) {
        // Emission is weighted by MIS against NEE only when NEE could have produced it.
        auto emissionWeight = [&](float lightPdf) {
            if (previousWasDelta || strategy == LightingStrategy::BsdfSamplingOnly) return 1.0f;
            if (strategy == LightingStrategy::LightSamplingOnly) return 0.0f;
            return powerHeuristic(previousBsdfPdf, lightPdf);
        };

        const RayHit hit = embree_.intersect(ray.origin, ray.direction, ray.tMin, ray.tMax);
        ++counters->rays;
        record(recorder, ray.origin, ray.direction, ray.tMin, ray.tMax, false);
        const uint32_t dimension =
            PathDimensions::kFirstVertex + vertexIndex * PathDimensions::kPerVertex;

        // Free flight through the medium the ray travels in: a scattering event before the
        // surface, or the weight of passing to it.
        if (medium != kNone) {
            const Medium& currentMedium = scene_.media[size_t(medium)];
            const glm::vec2 u = rng.get2D(PathDimensions::kMediumFirstSegment + segmentIndex++);
            const MediumDistanceSample flight =
                sampleMediumDistance(currentMedium, hit.hit ? hit.t : kInfinity, u.x, u.y);
            throughput *= flight.weight;
            if (flight.scattered) {
                if (training != nullptr)
                    training->setNextVertex(travelled + flight.distance, Rgb(0.0f), false);
                travelled = 0.0f;
                nullCrossings = 0;
                ++counters->vertices;
                const glm::vec3 point = ray.origin + flight.distance * ray.direction;
                if (firstVertex) {  // the albedo layer: the single-scattering albedo
                    firstVertex = false;
                    const Rgb sigmaT = currentMedium.sigmaT();
                    for (int c = 0; c < 3; ++c)
                        result.albedo[c] = sigmaT[c] > 0.0f ? currentMedium.sigmaS[c] / sigmaT[c] : 0.0f;
                }
                if (settings_.maxDepth >= 0 && depth + 1 >= settings_.maxDepth) break;
                if (isBlack(throughput) || !isFinite(throughput)) break;
                const PhaseFunction phase = PhaseFunction::of(currentMedium);

                // Next-event estimation weighted by the phase function.
                LightSample light;
                const bool sampled = lights_.sample(
                    point, rng.get1D(dimension + PathDimensions::kLightSelect),
                    rng.get1D(dimension + PathDimensions::kLightTriangle),
                    rng.get2D(dimension + PathDimensions::kLightPoint), &light);
                if (sampled && (light.isDelta || strategy != LightingStrategy::BsdfSamplingOnly)) {
                    const float phaseDensity = phaseValue(phase, glm::dot(ray.direction, light.wi));
                    PointWithError exact;
                    exact.point = point;
                    glm::vec3 origin = point, direction = light.wi;
                    float tMax = kInfinity;
                    if (!light.isInfinite) {
                        const ShadowSegment segment =
                            light.lightHasSurface
                                ? spawnShadowSegment(exact, light.wi, light.pointOnLight,
                                                     light.lightNormal)
                                : spawnShadowSegmentToPoint(exact, light.wi,
                                                            light.pointOnLight.point);
                        origin = segment.origin;
                        direction = segment.direction;
                        tMax = segment.tMax;
                    }
                    const Rgb transmittance =
                        phaseDensity > 0.0f
                            ? shadowTransmittance(origin, direction, tMax, medium,
                                                  shadowNullBudget(depth), counters, recorder)
                            : Rgb(0.0f);
                    if (!isBlack(transmittance)) {
                        float weight = 1.0f;
                        if (!light.isDelta && strategy == LightingStrategy::NeeMis)
                            weight = powerHeuristic(light.pdf, phaseDensity);
                        const Rgb gathered = throughput * transmittance * light.value *
                                             (phaseDensity * weight / light.pdf);
                        radiance += gathered;
                        if (training != nullptr) training->addRadiance(gathered);
                    }
                }

                // The next direction from the phase function (value / pdf = 1).
                float phasePdf = 0.0f;
                const glm::vec3 wi = samplePhase(
                    phase, ray.direction, rng.get2D(dimension + PathDimensions::kBsdfDirection),
                    &phasePdf);
                if (!(phasePdf > 0.0f)) break;
                previousWasDelta = false;
                previousBsdfPdf = phasePdf;
                previousPoint = point;
                ray.origin = point;
                ray.direction = wi;
                ray.tMin = 0.0f;
                ray.tMax = kInfinity;
                if (!survivesRussianRoulette(rng, dimension, depth, etaScale, &throughput)) break;
                continue;
            }
            if (isBlack(throughput)) {
                if (training != nullptr)
                    training->setNextVertex(travelled + (hit.hit ? hit.t : kInfinity), Rgb(0.0f), false);
                break;
            }
        }

        // Mitsuba's hide_emitters: the camera ray itself finds no emission.
        const bool emissionHidden = settings_.hideEmitters && depth == 0;
        if (!hit.hit) {
            Rgb correction(0.0f);
            bool direct = false;
            if (!emissionHidden) {
                for (int lightIndex : lights_.environmentLights()) {
                    const Rgb emitted = lights_.environmentRadiance(lightIndex, ray.direction);
                    if (isBlack(emitted)) continue;
                    const float weight = emissionWeight(
                        previousWasDelta ? 0.0f : lights_.environmentPdf(lightIndex, ray.direction));
                    const Rgb gathered = throughput * emitted * weight;
                    radiance += gathered;
                    if (training != nullptr) {
                        training->addRadiance(gathered);
                        correction += emitted * trainingWeightExcess(weight);
                        direct = true;
                    }
                }
            }
            if (training != nullptr) training->setNextVertex(kInfinity, correction, direct);
            break;
        }

        const float b1 = hit.u, b2 = hit.v;
        const SurfaceInteraction si = surfaceAtBarycentrics(
            scene_, hit.meshIndex, hit.triangleIndex, b1, b2, hit.instanceIndex);
        const glm::vec3 wo = -ray.direction;
        const glm::vec3& ng = si.geometricNormal;
        const Mesh& mesh = scene_.meshes[hit.meshIndex];
        const Material* material =
            mesh.material != kNone ? &scene_.materials[size_t(mesh.material)] : nullptr;
        // An opacity mask lets the ray through with probability 1 - opacity.
        const bool masked = material != nullptr && material->opacity != kNone &&
                            pg_shared::pgMaskLetsThrough(
                                materialOpacity(scene_, *material, si.textureLookup()),
                                rng.get1D(PathDimensions::kMaskFirstHit + maskHits++));
        if (material == nullptr || masked) {
            // A null interface (or a masked surface passed): the ray goes on unchanged, in the
            // medium on the far side. It is no vertex (the loop's increments are undone), or,
            // for a null interface with Mitsuba 0.6's semantics, a vertex without NEE or
            // Russian roulette.
            if (++nullCrossings > kMaxNullCrossings) break;
            const bool countsDepth = settings_.nullInterfacesCountDepth && !masked;
            if (countsDepth && settings_.maxDepth >= 0 && depth + 1 >= settings_.maxDepth) break;
            medium = mediumAfterSurface(mesh, ng, ray.direction, medium);
            travelled += hit.t;
            ray.origin = offsetRayOrigin(si.position, ng, ray.direction);
            ray.tMin = 0.0f;
            ray.tMax -= hit.t;  // a camera ray's far clip stays where it was
            if (!countsDepth) {
                --depth;
                --vertexIndex;
            }
            continue;
        }
        nullCrossings = 0;
        ++counters->vertices;

        // Emission of an area light at this vertex.
        const int areaLight = emissionHidden ? -1 : lights_.lightOfMesh(hit.meshIndex);
        Rgb trainingCorrection(0.0f);
        bool directLight = false;
        if (areaLight >= 0) {
            const Rgb emitted = lights_.areaRadiance(areaLight, si, wo);
            if (!isBlack(emitted)) {
                const float weight = emissionWeight(
                    previousWasDelta ? 0.0f : lights_.areaPdf(areaLight, previousPoint, si));
                const Rgb gathered = throughput * emitted * weight;
                radiance += gathered;
                if (training != nullptr) {
                    training->addRadiance(gathered);
                    trainingCorrection = emitted * trainingWeightExcess(weight);
                    directLight = true;
                }
            }
        }
        if (training != nullptr)
            training->setNextVertex(travelled + hit.t, trainingCorrection, directLight);
        travelled = 0.0f;

        // A blended material picks the material this vertex shades with.
        if (material->type == MaterialType::Blend) {
            material = &blendedMaterial(scene_, *material, si.textureLookup(),
                                        rng.get1D(PathDimensions::kBlendFirstVertex + vertexIndex));
        }
        const BsdfParams params = resolveBsdfParams(scene_, *material, si.textureLookup());
        if (firstVertex) {
            firstVertex = false;
            result.albedo = bsdfAlbedo(params);
            result.normal = si.shadingNormal;
        }

        // Mitsuba's max depth: a vertex at index `depth` may only add paths of depth + 2
        // segments (NEE or a further bounce) while depth + 1 < maxDepth.
        if (settings_.maxDepth >= 0 && depth + 1 >= settings_.maxDepth) break;

        const ShadingFrame frame =
            materialShadingFrame(scene_, *material, si);
        if (settings_.usesDirectEstimator()) {  // Mitsuba's direct: all light from this vertex
            radiance += throughput * directLighting(si, mesh, params, frame, wo, medium, rng,
                                                    counters, recorder);
            break;
        }
        const glm::vec3 woLocal = frame.toLocal(wo);
        const uint32_t flags = bsdfFlags(params);
        const bool hasSmoothComponent =
            (flags & (BsdfFlags::Diffuse | BsdfFlags::Glossy)) != 0;
        // The direction sampler of this vertex: Eq. 3 where the field has a fitted region.
        VertexDirectionSampler sampler(params, frame, woLocal);
        if (field != nullptr && hasSmoothComponent &&
            buildVertexGuidingDistribution(*field, si.position.point, params, frame, woLocal,
                                           guiding->product, &distribution)) {
            sampler.enableGuiding(&distribution, guiding->bsdfSelectionProbability);
            if (sampler.guided()) ++counters->guidableVertices;
        }

        // Next-event estimation.
        if (hasSmoothComponent) {
            LightSample light;
            const bool sampled = lights_.sample(
                si.position.point, rng.get1D(dimension + PathDimensions::kLightSelect),
                rng.get1D(dimension + PathDimensions::kLightTriangle),
                rng.get2D(dimension + PathDimensions::kLightPoint), &light);
            SurfaceLightSample shadow;
            if (sampled && (light.isDelta || strategy != LightingStrategy::BsdfSamplingOnly) &&
                traceSurfaceLightSample(si, mesh, frame, wo, woLocal, params, light, medium, depth,
                                        counters, recorder, &shadow)) {
                float weight = 1.0f;
                if (!light.isDelta && strategy == LightingStrategy::NeeMis) {
                    weight = powerHeuristic(
                        light.pdf, sampler.pdfWithBsdfDensity(light.wi, shadow.bsdfDensity));
                }
                // (Transmittance last: the Vulkan path's order, the same bits.)
                const Rgb gathered = throughput * shadow.f * light.value * (weight / light.pdf) *
                                     shadow.transmittance;
                radiance += gathered;
                if (training != nullptr) training->addRadiance(gathered);
            }
        }

        // The next direction: BSDF sampling, or Eq. 3 when the sampler is guided.
        VertexDirectionRandom random;
        random.component = rng.get1D(dimension + PathDimensions::kBsdfComponent);
        random.bsdf = rng.get2D(dimension + PathDimensions::kBsdfDirection);
        if (sampler.guided()) {
            const uint32_t guideDimension = PathDimensions::kGuidingFirstVertex +
                                            vertexIndex * PathDimensions::kGuidingPerVertex;
            random.guideSelect = rng.get1D(guideDimension + PathDimensions::kGuideSelect);
            const glm::vec2 uv = rng.get2D(guideDimension + PathDimensions::kGuideDirection);
            random.guide = glm::vec3(uv, rng.get1D(guideDimension + PathDimensions::kGuideDirectionZ));
        }
        VertexDirectionSample next;
        if (!sampler.sample(random, &next)) break;
        if (!(next.pdf > 0.0f)) break;
        glm::vec3 wi;
        if (!continuationDirection(wo, next.wi, ng, woLocal.z, next.wiLocal.z,
                                   (next.flags & BsdfFlags::Specular) != 0, &wi))
            break;
        throughput *= next.f * (std::abs(next.wiLocal.z) / next.pdf);
        if (isBlack(throughput) || !isFinite(throughput)) break;
        if (next.fromGuide) ++counters->guidedVertices;
        previousWasDelta = (next.flags & BsdfFlags::Specular) != 0;
        previousBsdfPdf = next.pdf;
        previousPoint = si.position.point;
        etaScale *= next.etaScale;
        medium = mediumAfterSurface(mesh, ng, wi, medium);

        ray.origin = offsetRayOrigin(si.position, ng, wi);
        ray.direction = wi;
        ray.tMin = 0.0f;
        ray.tMax = kInfinity;

        if (!survivesRussianRoulette(rng, dimension, depth, etaScale, &throughput)) break;
        // The ray will be traced: a training sample for a non-delta direction (Eq. 9).
        if (training != nullptr) {
            if (previousWasDelta) {
                training->clearPending();
            } else {
                training->addVertex(si.position.point, wi, next.pdf, throughput);
            }
        }
    }

    if (training != nullptr) training->finishPath(*guiding->trainingSamples);

    if (!isFinite(radiance)) {
        ++counters->nonFiniteSamples;
        radiance = Rgb(0.0f);
    }
    result.radiance = radiance;
    return result;
}

}  // namespace pg
