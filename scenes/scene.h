// The one in-memory scene model (ARCHITECTURE.md). Loaders (Mitsuba XML, the built-in Cornell
// box) produce it; the CPU renderer (Embree) and the Vulkan path consume it. It knows nothing of
// Embree or Vulkan. Everything is in linear RGB and in world space, transforms already applied
// by the loader, except the meshes of instance groups, which are in their group's space and
// placed by Scene::instances (scenes/instances.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace pg {

using Rgb = glm::vec3;  // linear RGB (Rec. 709 primaries), the renderer's only "spectrum"

// Index into Scene::textures / Scene::images / ...; -1 means "none".
using TextureId = int32_t;
constexpr int32_t kNone = -1;

// Where a scene object came from, for error messages and warnings ("cbox.xml:42").
struct SourceLocation {
    std::string file;
    int line = 0;
    std::string str() const { return file + ":" + std::to_string(line); }
};

// A decoded image, linear RGB float, rows top to bottom, row-major.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;  // 3 * width * height
    std::string path;        // file it was read from (for messages)
    Rgb at(int x, int y) const {
        const float* p = &rgb[3 * (size_t(y) * size_t(width) + size_t(x))];
        return Rgb(p[0], p[1], p[2]);
    }
};

// RGB textures. Constants are textures too, so every texturable material parameter is one id.
// MeshAttribute: Mitsuba 3's `mesh_attribute`, the named attribute of the mesh a lookup is on
// (Mesh::attributes), interpolated over the triangle (vertex_*) or constant on it (face_*).
enum class TextureType : uint32_t { Constant = 0, Bitmap = 1, Checkerboard = 2, MeshAttribute = 3 };

enum class TextureFilter : uint32_t { Nearest = 0, Bilinear = 1 };
enum class TextureWrap : uint32_t { Repeat = 0, Mirror = 1, Clamp = 2 };

struct Texture {
    TextureType type = TextureType::Constant;
    Rgb value{0.5f};  // Constant
    int32_t image = kNone;  // Bitmap: index into Scene::images
    TextureFilter filter = TextureFilter::Bilinear;
    TextureWrap wrap = TextureWrap::Repeat;
    Rgb color0{0.4f}, color1{0.2f};  // Checkerboard (Mitsuba's defaults)
    // uv' = uvTransform * (u, v, 1): Mitsuba's to_uv / uvscale / uoffset. Identity by default.
    glm::mat3 uvTransform{1.0f};
    // MeshAttribute: the attribute's name ("vertex_color", "face_weight"), Mitsuba's `scale`,
    // and its slot in Scene::meshAttributeNames (bindMeshAttributes sets it). A one-float
    // attribute reads as grey, a three-float one as RGB.
    std::string attributeName;
    float attributeScale = 1.0f;
    int32_t attributeSlot = kNone;
    SourceLocation source;
};

// Where a texture is looked up: the surface uv and, for mesh attributes, the point's mesh,
// triangle and barycentrics (b1, b2) (point = (1 - b1 - b2) p0 + b1 p1 + b2 p2). `mesh` is
// kNone for lookups that are not on a surface (a spot's or projector's image).
struct TextureLookup {
    glm::vec2 uv{0.0f};
    int32_t mesh = kNone;
    uint32_t triangle = 0;
    glm::vec2 barycentric{0.0f};
};

// Closed set of materials (STYLE.md 3): a type tag, the same integer goes to the GPU later.
enum class MaterialType : uint32_t {
    Diffuse = 0,          // Lambertian, `reflectance`
    Conductor = 1,        // smooth conductor, complex IOR eta + i k, `specularReflectance` scale
    RoughConductor = 2,   // microfacet conductor (visible-normal sampling), alphaU/alphaV
    Dielectric = 3,       // smooth dielectric interface, eta = intIor / extIor
    ThinDielectric = 4,   // thin slab: reflection + straight transmission, interreflections summed
    RoughDielectric = 5,  // microfacet dielectric
    Plastic = 6,          // smooth dielectric coating over a diffuse base (Mitsuba `plastic`)
    RoughPlastic = 7,     // microfacet coating over a diffuse base (Mitsuba `roughplastic`)
    DiffuseTransmitter = 8,  // Lambertian transmission only (Mitsuba 0.6 `difftrans`), both sides
    Phong = 9,  // modified Phong (Mitsuba 0.6 `phong`): diffuse + cos^exponent lobe
    Ward = 10,  // anisotropic Ward (Mitsuba 0.6 `ward`), alphaU/alphaV, wardVariant
    // Mitsuba's `blendbsdf`: (1 - w) f0 + w f1 of two other materials (blendMaterials), w the
    // blendWeight texture; a hit picks one of them with these probabilities (blend_shared.h).
    Blend = 11,
    // Mitsuba 3's `principled` (Burley's model as Mitsuba writes it): Material::principled,
    // base_color in `reflectance` (shaders/shared/bsdf/principled.h).
    Principled = 12,
    // Mitsuba 3's `principledthin`, a thin translucent sheet (shaders/shared/bsdf/
    // principled_thin.h): Material::principled's thin fields, base_color in `reflectance`.
    PrincipledThin = 13,
};
constexpr int kMaterialTypeCount = 14;
// Blends nested in blends, at most (validateScene checks it; the device walks this many).
constexpr int kMaxBlendDepth = 8;  // PG_MAX_BLEND_DEPTH (blend_shared.h)

// Mitsuba 0.6's Ward variants (shaders/shared/bsdf_params.h PG_WARD_*, same integers).
enum class WardVariant : uint32_t { Original = 0, Duer = 1, Balanced = 2 };

// The normal distribution of the rough materials (shaders/shared/bsdf_params.h PG_MICROFACET_*,
// same integers). Mitsuba's default is Beckmann; a Material built in code is GGX unless it says.
enum class MicrofacetDistribution : uint32_t { Ggx = 0, Beckmann = 1 };

// The materials with a microfacet distribution (Material::distribution applies to them).
inline bool isRoughMaterial(MaterialType type) {
    return type == MaterialType::RoughConductor || type == MaterialType::RoughDielectric ||
           type == MaterialType::RoughPlastic;
}

// A dielectric layer over a material (shaders/shared/bsdf/coating.h; PG_COATING_*, same
// integers): Mitsuba 0.6's `coating` (a smooth interface) and `roughcoating` (a rough one).
enum class CoatingType : uint32_t { None = 0, Smooth = 1, Rough = 2 };

struct Coating {
    CoatingType type = CoatingType::None;
    float intIor = 1.5046f;    // the layer's IOR (bk7)
    float extIor = 1.000277f;  // outside it (air)
    float thickness = 1.0f;    // in the inverse units of sigmaA
    TextureId sigmaA = kNone;  // absorption coefficient inside the layer; kNone: none
    TextureId specularReflectance = kNone;  // scale of the interface's reflection; kNone: 1
    float alpha = 0.1f;        // Rough: isotropic roughness of the interface
    MicrofacetDistribution distribution = MicrofacetDistribution::Beckmann;  // Rough

    // The thickness the renderer uses: finite and >= 0 (0 for anything else).
    float usableThickness() const {
        return std::isfinite(thickness) ? std::max(thickness, 0.0f) : 0.0f;
    }
};

// Mitsuba 3's `principled` parameters (defaults Mitsuba's). The scalar ones are textures read
// as Mitsuba's eval_1 reads them (a grey texture's value, else its luminance); kNone is the
// default value. `eta` is int / ext, from `eta` or from `specular` (2 / (1 - sqrt(0.08 s)) - 1),
// with Mitsuba's nudges when spec_trans is given (eta 1 -> 1.001, specular 0 -> 1e-3).
struct Principled {
    TextureId roughness = kNone;       // default 0.5
    TextureId anisotropic = kNone;     // default 0
    TextureId metallic = kNone;        // default 0
    TextureId specTrans = kNone;       // default 0
    TextureId specTint = kNone;        // default 0
    TextureId sheen = kNone;           // default 0
    TextureId sheenTint = kNone;       // default 0
    TextureId flatness = kNone;        // default 0
    TextureId clearcoat = kNone;       // default 0
    TextureId clearcoatGloss = kNone;  // default 0
    float eta = 1.5f;                  // specular 0.5
    float diffuseRate = 1.0f;          // diffuse_reflectance_sampling_rate
    float specularRate = 1.0f;         // main_specular_sampling_rate (thin: specular_reflectance_...)
    float clearcoatRate = 1.0f;        // clearcoat_sampling_rate (Mitsuba's code: 1)
    // principledthin (which has no metallic, clearcoat or clearcoat_gloss): diff_trans in
    // [0, 2] (default 0), its eta as a texture (default 1.5; `eta` above is unused) and the
    // sampling rates of its two transmission lobes.
    TextureId diffTrans = kNone;
    TextureId thinEta = kNone;
    float specularTransmittanceRate = 1.0f;  // specular_transmittance_sampling_rate
    float diffuseTransmittanceRate = 1.0f;   // diffuse_transmittance_sampling_rate
};

struct Material;
// Whether the material's BSDF depends on the azimuth around the normal (alphaU != alphaV on a
// rough material or Ward): its shading frame then follows dp/du (Mitsuba's tangent frame, so
// alpha_u is the roughness along u); other materials use a frame of the normal alone.
bool isAnisotropic(const Material& material);

struct Material {
    MaterialType type = MaterialType::Diffuse;
    std::string name;  // the XML id, or a generated name
    // Mitsuba's BSDFs are one-sided (black when seen from below the shading normal) except the
    // dielectrics; `twosided` wraps them so both sides use the same (mirrored) BSDF.
    bool twoSided = false;

    TextureId reflectance = kNone;            // Diffuse reflectance; Plastic diffuse_reflectance
    TextureId specularReflectance = kNone;    // scale of the specular lobe (conductor/dielectric/plastic)
    TextureId specularTransmittance = kNone;  // transmission scale (dielectrics, difftrans)
    Rgb eta{0.0f}, k{1.0f};                   // conductors: complex index of refraction per channel
    float intIor = 1.5046f;                   // dielectric/plastic interior IOR (bk7)
    float extIor = 1.000277f;                 // exterior IOR (air)
    float alphaU = 0.1f, alphaV = 0.1f;       // microfacet roughness (rough* types)
    MicrofacetDistribution distribution = MicrofacetDistribution::Ggx;  // rough* types
    float exponent = 30.0f;                              // Phong exponent
    WardVariant wardVariant = WardVariant::Balanced;     // Ward
    bool nonlinear = false;  // plastic: Mitsuba's `nonlinear` flag
    // Mitsuba's `normalmap` around this material: the texture encodes the shading normal in
    // the tangent frame (shaders/shared/normal_map_shared.h); kNone: none.
    TextureId normalMap = kNone;
    // Mitsuba's `bumpmap` around this material: the luminance of this texture is a height field
    // whose gradient (times bumpScale, Mitsuba 3's `scale`) displaces the surface; kNone: none.
    TextureId bumpMap = kNone;
    float bumpScale = 1.0f;
    // Mitsuba's `mask` around this material: the luminance of this texture, clamped to [0, 1],
    // is the surface's opacity; a ray passes the rest of the time (a stochastic alpha test, as
    // pbrt-v4 does), a shadow ray is attenuated by 1 - opacity. kNone: opaque.
    TextureId opacity = kNone;
    // Mitsuba's `coating` / `roughcoating` around this material: a dielectric layer on top.
    Coating coating;
    Principled principled;  // MaterialType::Principled and PrincipledThin
    // Blend: the weight w of the second material, this texture's luminance (or, blendWeightIsAverage,
    // its channel average: Mitsuba 0.6) clamped to [0, 1], and the two materials (indices into
    // Scene::materials below this one's; not masked). The blend itself has no normal map, bump
    // map or two-sidedness: wrappers around a blend apply to the materials it picks.
    TextureId blendWeight = kNone;
    int32_t blendMaterials[2] = {kNone, kNone};
    bool blendWeightIsAverage = false;
    SourceLocation source;
};

// A named per-vertex or per-face quantity of a mesh (Mitsuba 3's mesh attributes: PLY properties
// other than positions, normals and uvs), read by `mesh_attribute` textures. Not transformed by
// to_world (Mitsuba does not transform them either).
struct MeshAttribute {
    std::string name;          // with its prefix: "vertex_color", "face_weight"
    bool perFace = false;      // "face_*": one value per triangle; else one per vertex
    int dimension = 1;         // floats per vertex or triangle (1 to 4)
    std::vector<float> values;  // dimension * (vertex or triangle count), element-major
};

// A triangle mesh in world space (or, with `group`, in an instance group's space). Every shape of
// the scene file (obj, ply, serialized, rectangle, cube, sphere, disk, cylinder) ends up as one
// of these.
struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // per-vertex shading normals, or empty (use face normals)
    std::vector<glm::vec2> uvs;      // per-vertex uvs, or empty
    std::vector<glm::uvec3> triangles;
    // Index into Scene::materials; kNone: a null interface, a surface that does not scatter
    // (Mitsuba's `null` bsdf, or a shape without a bsdf that only bounds a medium): rays pass
    // straight through it, changing medium where it has one.
    int32_t material = kNone;
    int32_t emitter = kNone;   // index into Scene::emitters if this mesh is an area light
    // Participating media on either side (indices into Scene::media; kNone: a surface that does
    // not change the medium). Interior is the side opposite the geometric normal
    // (cross(p1 - p0, p2 - p0)), as in Mitsuba.
    int32_t interiorMedium = kNone;
    int32_t exteriorMedium = kNone;
    // A tessellated sphere with outward normals (Mitsuba `sphere` under a similarity transform):
    // its world-space centre and radius, for solid-angle sampling when it emits
    // (shaders/shared/sphere_light_shared.h). The triangles stay what rays hit.
    bool analyticSphere = false;
    glm::vec3 sphereCenter{0.0f};
    float sphereRadius = 0.0f;
    // The instance group this mesh belongs to (Scene::instanceGroups; Mitsuba's shapegroup):
    // then it is in the group's space and only the group's instances place it in the world
    // (scenes/instances.h). kNone: the mesh is in world space.
    int32_t group = kNone;
    // Whether there is anything to draw (triangles and positions): what a BVH holds.
    bool drawsTriangles() const { return !triangles.empty() && !positions.empty(); }
    // Mesh attributes; a face attribute has one entry per triangle of `triangles`, in order
    // (readers fan polygons and drop degenerate triangles with their entries).
    std::vector<MeshAttribute> attributes;
    // For each slot of Scene::meshAttributeNames: the index into `attributes` of the attribute
    // of that name, or kNone (bindMeshAttributes fills it).
    std::vector<int32_t> attributeOfSlot;
    SourceLocation source;
};

// Mitsuba's `shapegroup`: meshes (indices into Scene::meshes, each with Mesh::group naming this
// group) in the group's own space, drawn only where instances place the group. Kept once
// however many instances there are: the CPU path traces them through Embree instances, the
// Vulkan path flattens them (scenes/instances.h).
struct InstanceGroup {
    std::string name;
    std::vector<int32_t> meshes;
    SourceLocation source;
};

// Mitsuba's `instance`: group `group` under `toWorld`. The other fields follow from toWorld
// (makeInstance fills them, scenes/instances.h): normals go to world by the inverse transpose,
// and a mirroring transform (negative determinant) swaps the triangles' winding in the world,
// so that the geometric normal is the transformed one (Mitsuba transforms it as a normal).
struct Instance {
    int32_t group = kNone;
    glm::mat4 toWorld{1.0f};
    glm::mat3 normalToWorld{1.0f};
    bool mirrors = false;
    std::string name;
    SourceLocation source;
};

enum class EmitterType : uint32_t {
    Area = 0,         // attached to Scene::meshes[mesh]; emits `radiance` on the normal side
    Point = 1,        // `intensity` (W/sr) at `position`
    Spot = 2,         // `intensity` at `position` along `direction`, cutoff/beamwidth falloff
    Constant = 3,     // uniform environment `radiance`
    Envmap = 4,       // lat-long environment image * `scale`, importance sampled
    Directional = 5,  // `irradiance` arriving from -`direction` (direction of travel)
    Projector = 6,    // Mitsuba 3's projector: `texture` (irradiance) * `radiance` (its scale)
};
constexpr int kEmitterTypeCount = 7;

struct Emitter {
    EmitterType type = EmitterType::Area;
    Rgb radiance{0.0f};  // Area, Constant: radiance; Point, Spot: intensity; Directional: irradiance
    int32_t mesh = kNone;             // Area
    bool twoSided = false;            // Area: emit on both sides (Mitsuba area lights are one-sided)
    glm::vec3 position{0.0f};         // Point, Spot
    glm::vec3 direction{0, 0, 1};     // Spot: beam axis; Directional: direction light travels
    float cutoffAngleDegrees = 20.f;  // Spot (Mitsuba defaults)
    float beamWidthDegrees = 15.f;    // Spot
    // Spot: Mitsuba's projected `texture`, multiplying the intensity, looked up at
    // uv = 0.5 + 0.5 (x, y) / (z tan(cutoff)) of the emitted direction in the light's frame
    // (toWorld's: +z the beam axis). Area: the radiance as a texture (Mitsuba's `radiance`
    // given as one) at the surface's uv, times `radiance`. kNone: none.
    TextureId texture = kNone;
    int32_t image = kNone;            // Envmap: index into Scene::images (lat-long)
    float scale = 1.0f;               // Envmap radiance scale
    // Envmap: maps Mitsuba's environment-local directions to world; Spot: the light's frame. In local space +y is up and
    // the image's u = atan2(d.x, -d.z) / (2 pi) wrapped to [0, 1), v = acos(d.y) / pi (Mitsuba
    // 0.6 and 3 envmap.cpp: the left edge looks along -z, the centre column along +z).
    glm::mat4 toWorld{1.0f};
    // Projector: its frame is toWorld (the position its translation, +z the axis), `texture`
    // the irradiance on its image plane at depth 1 (required), looked up at
    // light_math_shared.h's pgProjectorUv with these (Mitsuba's field of view for the texture's
    // resolution): 1 / tan(fov_x / 2) and the texture's width / height.
    float projectorCot = 1.0f;
    float projectorAspect = 1.0f;
    SourceLocation source;
};

// Phase functions of the media (Mitsuba's `isotropic` and `hg`).
enum class PhaseFunctionType : uint32_t { Isotropic = 0, HenyeyGreenstein = 1 };

// A homogeneous participating medium (Mitsuba's `homogeneous`): absorption and scattering
// coefficients per unit of scene length (any `scale` already applied), and its phase function.
struct Medium {
    std::string name;
    Rgb sigmaA{0.0f};
    Rgb sigmaS{0.0f};
    PhaseFunctionType phase = PhaseFunctionType::Isotropic;
    float g = 0.0f;  // Henyey-Greenstein mean cosine, in (-1, 1); > 0 scatters forwards
    SourceLocation source;
    Rgb sigmaT() const { return sigmaA + sigmaS; }
};

enum class FovAxis : uint32_t { X = 0, Y = 1, Diagonal = 2, Smaller = 3, Larger = 4 };

// Perspective pinhole camera. Camera space: the camera looks along +z, +y is up, and +x points
// to the image's LEFT (Mitsuba's convention, which `lookat` produces: columns left, up, dir).
// Mitsuba's `perspective` (pinhole) and `orthographic` sensors (shaders/shared/scene_layout.h
// PG_CAMERA_*, same integers).
enum class CameraProjection : uint32_t { Perspective = 0, Orthographic = 1 };

struct Camera {
    glm::mat4 cameraToWorld{1.0f};
    int32_t medium = kNone;  // the medium the camera sits in (index into Scene::media)
    CameraProjection projection = CameraProjection::Perspective;  // orthographic: no fov
    float fovDegrees = 39.3077f;
    FovAxis fovAxis = FovAxis::X;
    float nearClip = 1e-2f;
    float farClip = 1e4f;  // Mitsuba's default far_clip; +inf: no far clip plane
    // Full field of view angle along x and y (radians) for a film of the given size.
    void fieldOfView(int width, int height, float* fovX, float* fovY) const;
};

enum class FilterType : uint32_t { Box = 0, Tent = 1, Gaussian = 2 };

struct Film {
    int width = 768;
    int height = 576;
    FilterType filter = FilterType::Gaussian;  // Mitsuba's default reconstruction filter
    float filterRadius = 2.0f;                 // pixels (gaussian: 4 stddev; tent: 1; box: 0.5)
    float gaussianStddev = 0.5f;
};

struct RenderSettings {
    int samplesPerPixel = 16;
    int maxDepth = -1;          // -1: unbounded (Mitsuba's convention); 1 = direct emission only
    int russianRouletteDepth = 5;  // start RR at this path depth (Mitsuba's rr_depth)
    bool russianRoulette = true;
    // Mitsuba 0.6's volpath counts a crossing of a null interface as a path vertex (towards
    // max depth and the null interfaces a shadow ray may cross); Mitsuba 3's does not.
    bool nullInterfacesCountDepth = false;
    uint64_t seed = 0;
    std::string integratorType = "path";  // what the scene asked for (for messages)
    // Mitsuba 3's `moment` integrator around the one rendered: the image is written with the
    // per-pixel second moment of the samples as an extra layer ("m2").
    bool secondMomentLayer = false;
    // Mitsuba's hide_emitters (3) / hideEmitters (0.6): emitters seen directly by the camera
    // (area lights and the environment) render black; seen through any bounce they still shine.
    bool hideEmitters = false;
    // Mitsuba's `direct` integrator (maxDepth 2): light samples and BSDF samples taken at the
    // first hit (emitter_samples, bsdf_samples; 0 to kMaxDirectSamples, not both 0). One of
    // each is a path of two segments, which the path tracer renders; other counts take the
    // direct estimator (host/cpu/path_tracer.h).
    int directEmitterSamples = 1;
    int directBsdfSamples = 1;
};
constexpr int kMaxDirectSamples = 64;
// Whether a render at `maxDepth` with these `direct` sample counts takes the direct estimator
// (anything but one light and one BSDF sample at max depth 2) rather than paths.
inline bool usesDirectEstimator(int maxDepth, int directEmitterSamples, int directBsdfSamples) {
    return maxDepth == 2 && (directEmitterSamples != 1 || directBsdfSamples != 1);
}

struct Scene {
    std::string sourcePath;  // the scene file ("<built-in>" for the default scene)
    // Other files the scene was read from: <include>d XML and spectrum files (meshes and
    // images are kept as data), so that a fingerprint of the scene (host/render_fingerprint.h)
    // can cover them.
    std::vector<std::string> sourceFiles;
    std::vector<Mesh> meshes;
    std::vector<InstanceGroup> instanceGroups;
    std::vector<Instance> instances;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    // The distinct attribute names the mesh_attribute textures read (Texture::attributeSlot,
    // Mesh::attributeOfSlot index it; bindMeshAttributes fills it).
    std::vector<std::string> meshAttributeNames;
    std::vector<Image> images;
    std::vector<Emitter> emitters;
    std::vector<Medium> media;
    Camera camera;
    Film film;
    RenderSettings settings;
    std::vector<std::string> warnings;  // everything the loader did differently from the file

    // Convenience for builders: append and return the index.
    int32_t addTexture(const Texture& t) { textures.push_back(t); return int32_t(textures.size() - 1); }
    int32_t addConstantTexture(Rgb value) {
        Texture t;
        t.type = TextureType::Constant;
        t.value = value;
        return addTexture(t);
    }
    int32_t addMaterial(const Material& m) { materials.push_back(m); return int32_t(materials.size() - 1); }
    int32_t addEmitter(const Emitter& e) { emitters.push_back(e); return int32_t(emitters.size() - 1); }
    int32_t addMesh(Mesh m) { meshes.push_back(std::move(m)); return int32_t(meshes.size() - 1); }
    int32_t addMedium(const Medium& m) { media.push_back(m); return int32_t(media.size() - 1); }

    // Whether a mesh's material has an opacity mask (Material::opacity). Safe on scenes that
    // validateScene would refuse (material indices out of range count as unmasked).
    bool hasOpacityMasks() const {
        for (const Mesh& mesh : meshes)
            if (mesh.material >= 0 && size_t(mesh.material) < materials.size() &&
                materials[size_t(mesh.material)].opacity != kNone)
                return true;
        return false;
    }
    // Whether light transport leaves the surfaces: a medium or a null interface exists.
    bool hasVolumetrics() const { return !describeVolumetrics().empty(); }
    // What makes the scene volumetric, for messages ("medium 'fog' (scene.xml:4)"), or "".
    std::string describeVolumetrics() const {
        if (!media.empty())
            return "participating medium '" + media[0].name + "' (" + media[0].source.str() + ")";
        for (const Mesh& mesh : meshes)
            if (mesh.material == kNone)
                return "null interface '" + mesh.name + "' (" + mesh.source.str() + ")";
        return "";
    }
};

// Material `index` and, for a blend, every material below it, blends and the leaves a hit may
// shade with (each once per path to it; for indices validateScene accepts).
std::vector<int32_t> materialTree(const Scene& scene, int32_t index);

inline bool isAnisotropic(const Material& material) {
    // principled: an anisotropic texture (the loader leaves a constant 0 out).
    if (material.type == MaterialType::Principled || material.type == MaterialType::PrincipledThin)
        return material.principled.anisotropic != kNone;
    return (isRoughMaterial(material.type) || material.type == MaterialType::Ward) &&
           material.alphaU != material.alphaV;
}

// Evaluates an RGB texture at a surface point (texture.cpp). Pure; the Vulkan path mirrors it. A
// mesh attribute is black where `at` is on no mesh or on one without the attribute (the loader
// refuses scenes where that would happen: bindMeshAttributes).
Rgb evalTexture(const Scene& scene, TextureId id, const TextureLookup& at);
// The same at a bare uv, for lookups that are not on a surface (spot and projector images).
inline Rgb evalTexture(const Scene& scene, TextureId id, glm::vec2 uv) {
    TextureLookup at;
    at.uv = uv;
    return evalTexture(scene, id, at);
}

// Fills Scene::meshAttributeNames, Texture::attributeSlot and Mesh::attributeOfSlot from the
// mesh_attribute textures (mesh_attributes.cpp). Throws SceneError, naming the texture and the
// mesh, when a mesh's material or area emitter reads an attribute the mesh does not have or
// that has neither 1 nor 3 floats (Mitsuba raises the same at its first lookup), and when a
// mesh attribute is used where there is no mesh to read it from (a bump map's height, a spot's
// or projector's image, an environment).
void bindMeshAttributes(Scene& scene);
// d/du and d/dv of the luminance of texture `id` at uv (bilinear bitmaps; 0 for constants,
// checkerboards and nearest filtering, which are piecewise constant).
glm::vec2 evalTextureLuminanceGradient(const Scene& scene, TextureId id, glm::vec2 uv);

// Throws SceneError naming the object if the scene violates the model's invariants (indices in
// range, finite data, every mesh has a material, area emitters point back at their mesh).
void validateScene(const Scene& scene);

// The built-in default scene: the classic Cornell box (diffuse walls, a small area light in the
// ceiling, two boxes), in the dimensions of the original Cornell data.
Scene makeCornellBoxScene();

}  // namespace pg
