// What a saved guiding field (render --save-field) was trained for, so that a render that loads
// it (--load-field) or a merge of shards can refuse a field or shard of another scene or other
// settings with a message that says what differs. Stored as the field file's provenance text
// (guiding/field_io.h) and as shard EXR header attributes (host/film_shard_file.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "host/render_options.h"
#include "scenes/scene.h"

namespace pg {

// "key=value" lines, keys sorted.
using Provenance = std::map<std::string, std::string>;

// 16 hex digits: FNV-1a 64 over the scene file's bytes (none for the built-in box) and those
// of every other file its text came from (Scene::sourceFiles: <include>s, spectrum files), the
// -D parameters, and every mesh's positions, normals, uvs and triangles and every image's
// pixels (so a changed OBJ, PLY or texture file changes it too). Throws std::runtime_error when
// a scene file cannot be reread.
std::string sceneFingerprint(const Scene& scene,
                             const std::map<std::string, std::string>& parameters);

// The settings that shape the trained field and the image rendered with it: film size, seed,
// max depth, Russian roulette, lighting strategy and every guiding knob (training budget,
// product, alpha, NEE-aware training, the field's tree, fit and splatting configuration). Not
// the thread count, the backend or the output files, which change no result of the field
// (the backend does change the image's bits: shardIdentity adds it).
Provenance renderSettings(const Scene& scene, const RenderOptions& options);

// The provenance a field trained by this render carries: "scene" (sceneFingerprint),
// "scene_file" (informational), "training_passes", and renderSettings under "setting.<key>".
Provenance fieldProvenance(const Scene& scene, const std::string& sceneFingerprint,
                           const RenderOptions& options, int trainingPasses);

// The provenance of the field this render trained, from what its training did (`training`:
// the passes it ran, and its time budget if options gave one: guiding.trainingTimeSeconds or
// totalTimeSeconds). With a time budget the field is the
// one an spp budget of the passes it ran trains (the same whole iterations, bit for bit), so
// that is its setting.guide_train_spp, which a render loading it must match (with
// --guide-train-spp); the time budget and the iterations are recorded, not compared, as
// "training_time_budget" and "training_iterations". Without one this is
// fieldProvenance(scene, sceneFingerprint, options, training.trainingPasses).
Provenance trainedFieldProvenance(const Scene& scene, const std::string& sceneFingerprint,
                                  const RenderOptions& options, const GuidingStats& training);

// 16 hex digits: FNV-1a 64 of bytes (a field's serialisation, for the shard identity).
std::string bytesFingerprint(const std::vector<uint8_t>& bytes);

// What a shard of this render must share with every other shard it merges with
// (FilmShard::identity) for the merge to be one render's image bit for bit: the scene
// fingerprint, every renderSettings entry (as "setting.<key>", so a refusal names the value),
// the field (bytesFingerprint of its serialisation with the thread count cleared, "none"
// unguided), what computed the samples (`backend`: "cpu", or "vulkan: <device>"; `simd`: the
// CPU kernels' instruction set, which the guided CPU path's numbers depend on) and, not
// compared, the scene file's name as "info_scene_file".
Provenance shardIdentity(const Scene& scene, const std::string& sceneFingerprint,
                         const RenderOptions& options, const std::string& fieldFingerprint,
                         const std::string& backend, const std::string& simd);

std::string formatProvenance(const Provenance& provenance);
// Parses formatProvenance's text; throws std::runtime_error naming `source` and the line.
Provenance parseProvenance(const std::string& text, const std::string& source);

// Checks that a field saved with `saved` fits the render whose provenance is `current` (the
// same scene fingerprint and settings); returns "" when it does, otherwise the whole reason,
// naming `fieldPath` and every setting that differs with both values. A setting that later
// builds added (the split significance, the EM steps, the prune share) and that `saved` lacks
// counts as the value the older build trained with (0 for all three).
std::string provenanceMismatch(const Provenance& saved, const Provenance& current,
                               const std::string& fieldPath);

}  // namespace pg
