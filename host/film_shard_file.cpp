#include "host/film_shard_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <cstdio>
#include <stdexcept>

namespace pg {
namespace {

constexpr const char* kSumsFormat = "1";
constexpr int kWordsPerSum = 7;  // base + 6 counter words

struct SumLayer {
    const char* name;       // pgsum.<name>
    const char* imageName;  // the float layer of its means ("" for color: R, G, B)
    std::vector<ExactSum> FilmSums::*member;
};
const SumLayer kSumLayers[] = {
    {"color", "", &FilmSums::color},
    {"squares", "variance", &FilmSums::colorSquares},
    {"albedo", "albedo", &FilmSums::albedo},
    {"normal", "normal", &FilmSums::normal},
};
const char* const kChannelNames[3] = {"R", "G", "B"};

std::string sumChannel(const char* layer, int channel, int word) {
    return std::string("pgsum.") + layer + "." + kChannelNames[channel] + "." +
           std::to_string(word);
}

// A slice over the words of an ExactSum array (3 per pixel): word w of channel c.
// (OpenEXR's slices take non-const pointers even for writing; a written slice is only read.)
Imf::Slice wordSlice(const std::vector<ExactSum>& sums, int width, int channel, int word) {
    char* base = const_cast<char*>(reinterpret_cast<const char*>(sums.data())) +
                 size_t(channel) * sizeof(ExactSum) + size_t(word) * sizeof(uint32_t);
    const size_t xStride = 3 * sizeof(ExactSum);
    return Imf::Slice(Imf::UINT, base, xStride, xStride * size_t(width));
}

static_assert(sizeof(ExactSum) == kWordsPerSum * sizeof(uint32_t));

// As readImage's limit (scenes/io/image_io.h): no header makes the reader allocate beyond it.
constexpr int64_t kMaxShardPixels = int64_t(1) << 27;
// The highest window base of each grid: values reach digit 8 (2^-149 .. 2^128 plus 32 bits of
// headroom), squares digit 17.
constexpr uint32_t kMaxValueBase = 6;
constexpr uint32_t kMaxSquareBase = 15;

}  // namespace

std::string filmSumLayers(const FilmSums& sums) {
    std::string layers = "color";
    if (!sums.colorSquares.empty()) layers += ",squares";
    if (!sums.albedo.empty()) layers += ",albedo";
    if (!sums.normal.empty()) layers += ",normal";
    return layers;
}

void writeFilmShard(const std::string& path, const FilmShard& shard) {
    const FilmSums& sums = shard.sums;
    if (sums.passes != uint32_t(shard.sampleRangeEnd - shard.sampleRangeBegin)) {
        throw std::runtime_error(path + ": shard of range " +
                                 std::to_string(shard.sampleRangeBegin) + ":" +
                                 std::to_string(shard.sampleRangeEnd) + " holds " +
                                 std::to_string(sums.passes) + " passes");
    }
    FilmImage image = filmImageFromSums(sums);
    try {
        Imf::Header header(sums.width, sums.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        header.insert("pg.sample_range",
                      Imf::StringAttribute(std::to_string(shard.sampleRangeBegin) + ":" +
                                           std::to_string(shard.sampleRangeEnd)));
        header.insert("pg.spp", Imf::StringAttribute(std::to_string(sums.passes)));
        header.insert("pg.sums_format", Imf::StringAttribute(kSumsFormat));
        for (const auto& [key, value] : shard.identity)
            header.insert("pg." + key, Imf::StringAttribute(value));
        Imf::FrameBuffer frameBuffer;
        const size_t floatXStride = 3 * sizeof(float);
        auto addFloats = [&](std::vector<float>& values, const std::string& prefix) {
            for (int c = 0; c < 3; ++c) {
                const std::string name = prefix + kChannelNames[c];
                header.channels().insert(name, Imf::Channel(Imf::FLOAT));
                frameBuffer.insert(name, Imf::Slice(Imf::FLOAT,
                                                    reinterpret_cast<char*>(values.data() + c),
                                                    floatXStride,
                                                    floatXStride * size_t(sums.width)));
            }
        };
        addFloats(image.color, "");
        if (!image.variance.empty()) addFloats(image.variance, "variance.");
        if (!image.albedo.empty()) addFloats(image.albedo, "albedo.");
        if (!image.normal.empty()) addFloats(image.normal, "normal.");
        for (const SumLayer& layer : kSumLayers) {
            const std::vector<ExactSum>& values = sums.*layer.member;
            if (values.empty()) continue;
            for (int c = 0; c < 3; ++c) {
                for (int w = 0; w < kWordsPerSum; ++w) {
                    const std::string name = sumChannel(layer.name, c, w);
                    header.channels().insert(name, Imf::Channel(Imf::UINT));
                    frameBuffer.insert(name, wordSlice(values, sums.width, c, w));
                }
            }
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(frameBuffer);
        file.writePixels(sums.height);
    } catch (const std::exception& error) {
        throw std::runtime_error(path + ": cannot write the shard EXR (" + error.what() + ")");
    }
}

FilmShard readFilmShard(const std::string& path, bool withSums) {
    FilmShard shard;
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        auto attribute = [&](const std::string& name) -> std::string {
            const auto* value = header.findTypedAttribute<Imf::StringAttribute>(name);
            if (!value) {
                throw std::runtime_error("no '" + name +
                                         "' attribute: not a shard written by render "
                                         "--sample-range or merge");
            }
            return value->value();
        };
        const std::string format = attribute("pg.sums_format");
        if (format != kSumsFormat)
            throw std::runtime_error("sums format '" + format + "' (this build reads " +
                                     kSumsFormat + ")");
        const std::string range = attribute("pg.sample_range");
        int begin = -1, end = -1;
        char trailing = 0;
        if (std::sscanf(range.c_str(), "%d:%d%c", &begin, &end, &trailing) != 2 || begin < 0 ||
            end <= begin) {
            throw std::runtime_error("malformed pg.sample_range '" + range + "'");
        }
        shard.sampleRangeBegin = begin;
        shard.sampleRangeEnd = end;
        const std::string spp = attribute("pg.spp");
        if (spp != std::to_string(end - begin))
            throw std::runtime_error("pg.spp '" + spp + "' does not match pg.sample_range '" +
                                     range + "'");
        for (auto it = header.begin(); it != header.end(); ++it) {
            const std::string name = it.name();
            if (name.rfind("pg.", 0) != 0 || name == "pg.sample_range" || name == "pg.spp" ||
                name == "pg.sums_format")
                continue;
            const auto* value = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
            if (value) shard.identity[name.substr(3)] = value->value();
        }
        const Imath::Box2i window = header.dataWindow();
        if (window.min.x != 0 || window.min.y != 0)
            throw std::runtime_error("the data window does not start at (0, 0)");
        const int64_t width = int64_t(window.max.x) + 1, height = int64_t(window.max.y) + 1;
        if (width < 1 || height < 1 || width * height > kMaxShardPixels) {
            throw std::runtime_error("a film of " + std::to_string(width) + "x" +
                                     std::to_string(height) + " (at most 2^27 pixels)");
        }
        const Imf::ChannelList& channels = header.channels();
        auto has = [&](const SumLayer& layer) {
            return channels.findChannel(sumChannel(layer.name, 0, 0)) != nullptr;
        };
        if (!has(kSumLayers[0])) throw std::runtime_error("no pgsum.color channels");
        shard.layers = "color";
        for (int l = 1; l < 4; ++l)
            if (has(kSumLayers[l])) shard.layers += std::string(",") + kSumLayers[l].name;
        if (!withSums) {
            shard.sums.width = int(width);
            shard.sums.height = int(height);
            shard.sums.passes = uint32_t(end - begin);
            return shard;
        }
        shard.sums = FilmSums::zero(int(width), int(height), has(kSumLayers[1]),
                                    has(kSumLayers[2]), has(kSumLayers[3]));
        shard.sums.passes = uint32_t(end - begin);
        Imf::FrameBuffer frameBuffer;
        for (const SumLayer& layer : kSumLayers) {
            std::vector<ExactSum>& values = shard.sums.*layer.member;
            if (values.empty()) continue;
            for (int c = 0; c < 3; ++c) {
                for (int w = 0; w < kWordsPerSum; ++w) {
                    const std::string name = sumChannel(layer.name, c, w);
                    const Imf::Channel* channel = channels.findChannel(name);
                    if (!channel || channel->type != Imf::UINT)
                        throw std::runtime_error("channel " + name + " is missing or not UINT");
                    frameBuffer.insert(name, wordSlice(values, int(width), c, w));
                }
            }
        }
        file.setFrameBuffer(frameBuffer);
        file.readPixels(0, int(height) - 1);
        for (const SumLayer& layer : kSumLayers) {
            const std::vector<ExactSum>& values = shard.sums.*layer.member;
            const uint32_t maxBase =
                layer.member == &FilmSums::colorSquares ? kMaxSquareBase : kMaxValueBase;
            for (size_t i = 0; i < values.size(); ++i) {
                if (values[i].base > maxBase) {
                    throw std::runtime_error(
                        "pgsum." + std::string(layer.name) + " of pixel " +
                        std::to_string(i / 3) + " has window base " +
                        std::to_string(values[i].base) + ", beyond its grid (at most " +
                        std::to_string(maxBase) + "): the file is corrupt");
                }
            }
        }
    } catch (const std::exception& error) {
        throw std::runtime_error(path + ": " + error.what());
    }
    return shard;
}

}  // namespace pg
