// Structural check of an OpenEXR file against its size (see exr_layout_check.h). Layout:
//   magic (4 bytes) | version and flags (4) | header(s) | offset table(s) | chunks
// A header is a list of attributes (name\0 type\0 int32 size, value) ended by an empty name;
// a multi-part file has one header per part and an extra empty name after the last. An offset
// table holds one uint64 file offset per chunk. A chunk is [int32 part (multi-part only)]
// [int32 y | 4 x int32 tile x, y, level x, y] int32 dataSize, data. All little-endian.
#include "scenes/io/exr_layout_check.h"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "scenes/io/file_bytes.h"
#include "scenes/io/image_codecs.h"
#include "scenes/scene_error.h"

namespace pg::image_detail {
namespace {

constexpr uint32_t kVersionTiledFlag = 0x200;
constexpr uint32_t kVersionNonImageFlag = 0x800;
constexpr uint32_t kVersionMultiPartFlag = 0x1000;
constexpr size_t kMaxNameLength = 255;

const char* compressionName(int compression) {
    static const char* kNames[10] = {"no", "RLE", "ZIPS", "ZIP", "PIZ", "PXR24", "B44", "B44A",
                                     "DWAA", "DWAB"};
    return (compression >= 0 && compression < 10) ? kNames[compression] : "unknown";
}

// Scanlines per chunk of each compression method (OpenEXR's numLinesInBuffer).
int64_t linesPerChunk(int compression) {
    static const int64_t kLines[10] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
    return kLines[compression];
}

// Bounds-checked little-endian cursor over [begin, end) of the file; offsets in messages are
// file offsets.
class ExrCursor {
  public:
    ExrCursor(const std::string& path, const unsigned char* file, size_t begin, size_t end)
        : path_(path), file_(file), position_(begin), end_(end) {}

    size_t position() const { return position_; }
    size_t remaining() const { return end_ - position_; }
    bool atEnd() const { return position_ == end_; }

    void require(size_t count, const std::string& what) const {
        if (count > remaining())
            throw SceneError(path_ + ": OpenEXR file truncated in " + what + " at byte " +
                             std::to_string(position_) + " (needs " + std::to_string(count) +
                             " bytes, " + std::to_string(remaining()) + " left)");
    }
    template <typename T>
    T read(const std::string& what) {
        require(sizeof(T), what);
        const T value = io_detail::decodeScalar<T>(file_ + position_, false);
        position_ += sizeof(T);
        return value;
    }
    // A NUL-terminated name of at most kMaxNameLength characters ("" ends a header).
    std::string name(const std::string& what) {
        const size_t limit = std::min(remaining(), kMaxNameLength + 1);
        for (size_t i = 0; i < limit; ++i) {
            if (file_[position_ + i] == 0) {
                std::string text(reinterpret_cast<const char*>(file_ + position_), i);
                position_ += i + 1;
                return text;
            }
        }
        if (limit < kMaxNameLength + 1) require(limit + 1, what);
        throw SceneError(path_ + ": OpenEXR " + what + " at byte " + std::to_string(position_) +
                         " is not NUL-terminated within " + std::to_string(kMaxNameLength) +
                         " characters");
    }
    // Splits off the next `count` bytes as a cursor of their own.
    ExrCursor take(size_t count, const std::string& what) {
        require(count, what);
        ExrCursor part(path_, file_, position_, position_ + count);
        position_ += count;
        return part;
    }

  private:
    const std::string& path_;
    const unsigned char* file_;
    size_t position_;
    size_t end_;
};

struct ExrChannel {
    std::string name;
    int64_t bytesPerSample = 0;
    int64_t xSampling = 1, ySampling = 1;
};

struct ExrPart {
    bool hasDataWindow = false, hasChannels = false, hasCompression = false, hasTiles = false;
    int64_t minX = 0, minY = 0, maxX = 0, maxY = 0;
    int compression = 0;
    std::vector<ExrChannel> channels;
    int64_t tileWidth = 0, tileHeight = 0;
    int levelMode = 0, roundingMode = 0;  // ONE_LEVEL/MIPMAP/RIPMAP, ROUND_DOWN/ROUND_UP
    int64_t chunkCountAttribute = -1;
    std::string type;  // "scanlineimage", "tiledimage", "deepscanline", "deeptile" or ""
    bool tiled = false;
    int64_t width() const { return maxX - minX + 1; }
    int64_t height() const { return maxY - minY + 1; }
};

// Value sizes of the attribute types OpenEXR reads without looking at the size field.
const std::map<std::string, size_t>& fixedAttributeSizes() {
    static const std::map<std::string, size_t> kSizes = {
        {"box2i", 16},   {"box2f", 16},    {"chromaticities", 32}, {"compression", 1},
        {"double", 8},   {"envmap", 1},    {"float", 4},           {"int", 4},
        {"keycode", 28}, {"lineOrder", 1}, {"m33d", 72},           {"m33f", 36},
        {"m44d", 128},   {"m44f", 64},     {"rational", 8},        {"tiledesc", 9},
        {"timecode", 8}, {"v2d", 16},      {"v2f", 8},             {"v2i", 8},
        {"v3d", 24},     {"v3f", 12},      {"v3i", 12},            {"deepImageState", 1}};
    return kSizes;
}

std::vector<ExrChannel> readChannelList(const std::string& path, ExrCursor value) {
    std::vector<ExrChannel> channels;
    while (true) {
        const std::string name = value.name("channel name");
        if (name.empty()) break;
        ExrChannel channel;
        channel.name = name;
        const int32_t pixelType = value.read<int32_t>("channel '" + name + "'");
        value.read<uint32_t>("channel '" + name + "'");  // pLinear + 3 reserved bytes
        channel.xSampling = value.read<int32_t>("channel '" + name + "'");
        channel.ySampling = value.read<int32_t>("channel '" + name + "'");
        if (pixelType < 0 || pixelType > 2)
            throw SceneError(path + ": OpenEXR channel '" + name + "' has pixel type " +
                             std::to_string(pixelType) + " (must be 0 uint, 1 half or 2 float)");
        channel.bytesPerSample = pixelType == 1 ? 2 : 4;
        if (channel.xSampling < 1 || channel.ySampling < 1)
            throw SceneError(path + ": OpenEXR channel '" + name + "' has sampling " +
                             std::to_string(channel.xSampling) + " x " +
                             std::to_string(channel.ySampling) + " (must be at least 1)");
        channels.push_back(channel);
    }
    if (!value.atEnd())
        throw SceneError(path + ": OpenEXR channel list ends " + std::to_string(value.remaining()) +
                         " bytes before its attribute does");
    return channels;
}

// Checks the inner counts of the variable-size types whose readers allocate from them.
void checkVariableAttribute(const std::string& path, const std::string& name,
                            const std::string& type, ExrCursor value) {
    const std::string what = "attribute '" + name + "'";
    if (type == "preview") {
        const uint64_t width = value.read<uint32_t>(what), height = value.read<uint32_t>(what);
        if (width * height * 4 != value.remaining())
            throw SceneError(path + ": OpenEXR preview image '" + name + "' claims " +
                             std::to_string(width) + " x " + std::to_string(height) +
                             " pixels but its attribute holds " +
                             std::to_string(value.remaining()) + " bytes of pixels");
    } else if (type == "stringvector") {
        while (!value.atEnd()) {
            const int32_t length = value.read<int32_t>(what);
            if (length < 0 || size_t(length) > value.remaining())
                throw SceneError(path + ": OpenEXR string vector '" + name +
                                 "' holds a string of " + std::to_string(length) + " bytes with " +
                                 std::to_string(value.remaining()) + " bytes left");
            value.take(size_t(length), what);
        }
    } else if (type == "floatvector") {
        if (value.remaining() % 4 != 0)
            throw SceneError(path + ": OpenEXR float vector '" + name + "' has " +
                             std::to_string(value.remaining()) + " bytes (not a multiple of 4)");
    }
}

// Reads one header (up to and including its terminating empty name) into `part`.
void readHeader(const std::string& path, ExrCursor& cursor, ExrPart& part) {
    while (true) {
        const std::string name = cursor.name("attribute name");
        if (name.empty()) return;
        const std::string type = cursor.name("type name of attribute '" + name + "'");
        const int32_t size = cursor.read<int32_t>("size of attribute '" + name + "'");
        if (size < 0 || size_t(size) > cursor.remaining())
            throw SceneError(path + ": OpenEXR attribute '" + name + "' (type " + type +
                             ") claims " + std::to_string(size) + " bytes but only " +
                             std::to_string(cursor.remaining()) + " bytes follow in the file");
        ExrCursor value = cursor.take(size_t(size), "attribute '" + name + "'");
        const auto fixed = fixedAttributeSizes().find(type);
        if (fixed != fixedAttributeSizes().end() && fixed->second != size_t(size))
            throw SceneError(path + ": OpenEXR attribute '" + name + "' of type " + type +
                             " has size " + std::to_string(size) + " (must be " +
                             std::to_string(fixed->second) + ")");
        checkVariableAttribute(path, name, type, value);
        const std::string what = "attribute '" + name + "'";
        if (name == "dataWindow" && type == "box2i") {
            part.minX = value.read<int32_t>(what);
            part.minY = value.read<int32_t>(what);
            part.maxX = value.read<int32_t>(what);
            part.maxY = value.read<int32_t>(what);
            part.hasDataWindow = true;
        } else if (name == "channels" && type == "chlist") {
            part.channels = readChannelList(path, value);
            part.hasChannels = true;
        } else if (name == "compression" && type == "compression") {
            part.compression = value.read<uint8_t>(what);
            part.hasCompression = true;
        } else if (name == "tiles" && type == "tiledesc") {
            part.tileWidth = value.read<uint32_t>(what);
            part.tileHeight = value.read<uint32_t>(what);
            const uint8_t mode = value.read<uint8_t>(what);
            part.levelMode = mode & 0x0F;
            part.roundingMode = mode >> 4;
            part.hasTiles = true;
        } else if (name == "chunkCount" && type == "int") {
            part.chunkCountAttribute = value.read<int32_t>(what);
        } else if (name == "type" && type == "string") {
            part.type.clear();
            while (!value.atEnd()) part.type.push_back(char(value.read<uint8_t>(what)));
        } else if (name == "dataWindow" || name == "channels" || name == "compression" ||
                   name == "tiles" || name == "chunkCount") {
            throw SceneError(path + ": OpenEXR attribute '" + name + "' has type " + type);
        }
    }
}

void checkPartHeader(const std::string& path, ExrPart& part, bool multiPart, bool tiledFlag) {
    if (!part.hasDataWindow || !part.hasChannels || !part.hasCompression)
        throw SceneError(path + ": OpenEXR header lacks one of the required attributes "
                         "dataWindow, channels, compression");
    if (part.type == "deepscanline" || part.type == "deeptile")
        throw SceneError(path + ": OpenEXR part of type '" + part.type +
                         "' holds deep data (unsupported)");
    if (multiPart && part.type != "scanlineimage" && part.type != "tiledimage")
        throw SceneError(path + ": OpenEXR multi-part file has a part of type '" + part.type +
                         "' (must be scanlineimage or tiledimage)");
    part.tiled = multiPart ? part.type == "tiledimage" : tiledFlag;
    const int64_t w = part.width(), h = part.height();
    if (w <= 0 || h <= 0 || uint64_t(w) * uint64_t(h) > kMaxImagePixels)
        throw SceneError(path + ": OpenEXR data window is " + std::to_string(w) + " x " +
                         std::to_string(h) + " pixels (must be non-empty and at most " +
                         std::to_string(kMaxImagePixels) + " pixels)");
    if (maxExrExpansion(part.compression) == 0)
        throw SceneError(path + ": OpenEXR compression method " +
                         std::to_string(part.compression) + " is unknown");
    if (!part.tiled) return;
    if (!part.hasTiles)
        throw SceneError(path + ": tiled OpenEXR file lacks the 'tiles' attribute");
    if (part.tileWidth < 1 || part.tileHeight < 1 || part.tileWidth > INT32_MAX ||
        part.tileHeight > INT32_MAX || part.levelMode > 2 || part.roundingMode > 1)
        throw SceneError(path + ": OpenEXR tile description " + std::to_string(part.tileWidth) +
                         " x " + std::to_string(part.tileHeight) + ", level mode " +
                         std::to_string(part.levelMode) + ", rounding mode " +
                         std::to_string(part.roundingMode) + " is invalid");
    for (const ExrChannel& channel : part.channels)
        if (channel.xSampling != 1 || channel.ySampling != 1)
            throw SceneError(path + ": tiled OpenEXR channel '" + channel.name +
                             "' is subsampled (not allowed in tiled files)");
}

int64_t floorDivide(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

// Samples of `channel` in scanline y (0 if the channel skips the line).
int64_t channelBytesInLine(const ExrPart& part, const ExrChannel& channel, int64_t y) {
    if (y - floorDivide(y, channel.ySampling) * channel.ySampling != 0) return 0;
    const int64_t firstX = -floorDivide(-part.minX, channel.xSampling);  // ceil(minX / s)
    const int64_t lastX = floorDivide(part.maxX, channel.xSampling);
    return std::max<int64_t>(0, lastX - firstX + 1) * channel.bytesPerSample;
}

int64_t bytesInLine(const ExrPart& part, int64_t y) {
    int64_t bytes = 0;
    for (const ExrChannel& channel : part.channels) bytes += channelBytesInLine(part, channel, y);
    return bytes;
}

int64_t bytesPerPixel(const ExrPart& part) {
    int64_t bytes = 0;
    for (const ExrChannel& channel : part.channels) bytes += channel.bytesPerSample;
    return bytes;
}

// OpenEXR's level arithmetic (ImfTiledMisc): floor/ceil log2 and the size of level l.
int64_t roundLog2(int64_t x, int roundingMode) {
    int64_t log = 0;
    while ((int64_t(1) << (log + 1)) <= x) ++log;
    if (roundingMode == 1 && (int64_t(1) << log) < x) ++log;
    return log;
}

int64_t levelSize(int64_t size, int64_t level, int roundingMode) {
    const int64_t divisor = int64_t(1) << level;
    int64_t result = size / divisor;
    if (roundingMode == 1 && result * divisor < size) ++result;
    return std::max<int64_t>(result, 1);
}

// Where one chunk should be and how large it decodes. The header must hold the first
// `coordinateCount` coordinates: y for scanlines (coordinates[1] is then the block's last
// line, for messages); tile x, y, level x, y for tiles.
struct ExpectedChunk {
    int32_t coordinates[4] = {0, 0, 0, 0};
    int coordinateCount = 1;
    uint64_t decodedBytes = 0;
};

std::string describeChunk(const ExpectedChunk& chunk) {
    const int32_t* c = chunk.coordinates;
    if (chunk.coordinateCount == 1)
        return "scanlines " + std::to_string(c[0]) + ".." + std::to_string(c[1]);
    return "tile (" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ") of level (" +
           std::to_string(c[2]) + ", " + std::to_string(c[3]) + ")";
}

// Every chunk of a part in offset-table order (scanline blocks top to bottom; tiles by level,
// then row, then column, levels ordered as OpenEXR's TileOffsets stores them).
// Throws if the chunk buffer exceeds kMaxExrChunkBufferBytes or the count mismatches.
std::vector<ExpectedChunk> expectedChunks(const std::string& path, const ExrPart& part,
                                          uint64_t maxChunks) {
    std::vector<ExpectedChunk> chunks;
    const std::string tooMany = path + ": OpenEXR image needs more chunks than the " +
                                std::to_string(maxChunks) + " offsets the file has room for";
    if (!part.tiled) {
        const int64_t lines = linesPerChunk(part.compression);
        const uint64_t count = uint64_t((part.height() + lines - 1) / lines);
        if (count > maxChunks) throw SceneError(tooMany);
        int64_t maxLineBytes = 0;
        for (uint64_t i = 0; i < count; ++i) {
            ExpectedChunk chunk;
            const int64_t y0 = part.minY + int64_t(i) * lines;
            const int64_t y1 = std::min(y0 + lines - 1, part.maxY);
            chunk.coordinates[0] = int32_t(y0);
            chunk.coordinates[1] = int32_t(y1);
            for (int64_t y = y0; y <= y1; ++y) {
                const int64_t lineBytes = bytesInLine(part, y);
                chunk.decodedBytes += uint64_t(lineBytes);
                maxLineBytes = std::max(maxLineBytes, lineBytes);
            }
            chunks.push_back(chunk);
        }
        if (uint64_t(maxLineBytes) * uint64_t(lines) > kMaxExrChunkBufferBytes)
            throw SceneError(path + ": OpenEXR scanline blocks of " + std::to_string(lines) +
                             " x " + std::to_string(maxLineBytes) + " bytes exceed the limit of " +
                             std::to_string(kMaxExrChunkBufferBytes) + " bytes per chunk");
        return chunks;
    }
    const uint64_t tilePixels = uint64_t(part.tileWidth) * uint64_t(part.tileHeight);
    if (tilePixels > kMaxExrChunkBufferBytes ||
        tilePixels * uint64_t(bytesPerPixel(part)) > kMaxExrChunkBufferBytes)
        throw SceneError(path + ": OpenEXR tiles of " + std::to_string(part.tileWidth) + " x " +
                         std::to_string(part.tileHeight) + " pixels exceed the limit of " +
                         std::to_string(kMaxExrChunkBufferBytes) + " bytes per chunk");
    const int64_t w = part.width(), h = part.height();
    std::vector<std::pair<int64_t, int64_t>> levels;  // (level x, level y)
    if (part.levelMode == 0) {
        levels.push_back({0, 0});
    } else if (part.levelMode == 1) {
        const int64_t count = roundLog2(std::max(w, h), part.roundingMode) + 1;
        for (int64_t l = 0; l < count; ++l) levels.push_back({l, l});
    } else {
        const int64_t countX = roundLog2(w, part.roundingMode) + 1;
        const int64_t countY = roundLog2(h, part.roundingMode) + 1;
        for (int64_t ly = 0; ly < countY; ++ly)
            for (int64_t lx = 0; lx < countX; ++lx) levels.push_back({lx, ly});
    }
    for (const auto& [lx, ly] : levels) {
        const int64_t levelWidth = levelSize(w, lx, part.roundingMode);
        const int64_t levelHeight = levelSize(h, ly, part.roundingMode);
        const int64_t tilesX = (levelWidth + part.tileWidth - 1) / part.tileWidth;
        const int64_t tilesY = (levelHeight + part.tileHeight - 1) / part.tileHeight;
        if (uint64_t(tilesX) * uint64_t(tilesY) > maxChunks - chunks.size())
            throw SceneError(tooMany);
        for (int64_t ty = 0; ty < tilesY; ++ty) {
            for (int64_t tx = 0; tx < tilesX; ++tx) {
                ExpectedChunk chunk;
                chunk.coordinateCount = 4;
                chunk.coordinates[0] = int32_t(tx);
                chunk.coordinates[1] = int32_t(ty);
                chunk.coordinates[2] = int32_t(lx);
                chunk.coordinates[3] = int32_t(ly);
                const int64_t tileW = std::min(part.tileWidth, levelWidth - tx * part.tileWidth);
                const int64_t tileH = std::min(part.tileHeight, levelHeight - ty * part.tileHeight);
                chunk.decodedBytes = uint64_t(tileW * tileH * bytesPerPixel(part));
                chunks.push_back(chunk);
            }
        }
    }
    return chunks;
}

struct StoredChunk {
    uint64_t begin = 0, end = 0;
};

// Reads the chunk header at `offset` and checks it against `expected`; returns its extent.
StoredChunk checkChunk(const std::string& path, const unsigned char* bytes, size_t size,
                       size_t tablesEnd, uint64_t offset, const ExpectedChunk& expected,
                       const ExrPart& part, int partIndex, bool multiPart) {
    const std::string where = "chunk for " + describeChunk(expected) +
                              (multiPart ? " of part " + std::to_string(partIndex) : "");
    if (offset < tablesEnd || offset >= size)
        throw SceneError(path + ": OpenEXR offset table points the " + where + " at byte " +
                         std::to_string(offset) + " (chunks lie between bytes " +
                         std::to_string(tablesEnd) + " and " + std::to_string(size) + ")");
    ExrCursor cursor(path, bytes, size_t(offset), size);
    if (multiPart) {
        const int32_t storedPart = cursor.read<int32_t>(where);
        if (storedPart != partIndex)
            throw SceneError(path + ": OpenEXR " + where + " at byte " + std::to_string(offset) +
                             " belongs to part " + std::to_string(storedPart));
    }
    for (int i = 0; i < expected.coordinateCount; ++i) {
        const int32_t stored = cursor.read<int32_t>(where);
        if (stored != expected.coordinates[i])
            throw SceneError(path + ": OpenEXR " + where + " at byte " + std::to_string(offset) +
                             " has coordinate " + std::to_string(stored) + " (expected " +
                             std::to_string(expected.coordinates[i]) + ")");
    }
    const int32_t dataSize = cursor.read<int32_t>(where);
    if (dataSize < 0 || size_t(dataSize) > cursor.remaining())
        throw SceneError(path + ": OpenEXR " + where + " at byte " + std::to_string(offset) +
                         " claims " + std::to_string(dataSize) + " bytes of data but only " +
                         std::to_string(cursor.remaining()) + " bytes follow in the file");
    const uint64_t expansion = maxExrExpansion(part.compression);
    if (expected.decodedBytes > uint64_t(dataSize) * expansion)
        throw SceneError(path + ": OpenEXR " + where + " decodes to " +
                         std::to_string(expected.decodedBytes) + " bytes, more than its " +
                         std::to_string(dataSize) + " stored bytes can hold with " +
                         compressionName(part.compression) + " compression (at most " +
                         std::to_string(expansion) + " x)");
    return StoredChunk{offset, cursor.position() + uint64_t(dataSize)};
}

}  // namespace

uint64_t maxExrExpansion(int compression) {
    switch (compression) {
        case 0: return 1;     // stored as is
        case 1: return 64;    // RLE: a 2-byte run gives at most 128 bytes
        case 2:               // ZIPS, ZIP: deflate expands at most 1032 : 1
        case 3: return 1032;
        case 4: return 512;   // PIZ: Huffman run code (>= 9 bits) repeats <= 255 16-bit values
        case 5: return 1376;  // PXR24: deflate, then 24-bit floats widen to 32 bits (4/3)
        case 6:               // B44, B44A: a flat 4x4 half block (32 bytes) is stored in 3
        case 7: return 11;
        case 8:               // DWAA, DWAB: run-length channels are RLE (64) then deflate (1032)
        case 9: return 64 * 1032;
        default: return 0;
    }
}

void checkExrLayout(const std::string& path, const unsigned char* bytes, size_t size) {
    ExrCursor cursor(path, bytes, 0, size);
    const uint32_t magic = cursor.read<uint32_t>("magic number");
    if (magic != 20000630)
        throw SceneError(path + ": not an OpenEXR file (magic number " + std::to_string(magic) +
                         ")");
    const uint32_t version = cursor.read<uint32_t>("version field");
    if ((version & 0xFF) != 2)
        throw SceneError(path + ": OpenEXR file format version " + std::to_string(version & 0xFF) +
                         " (only version 2 exists)");
    if (version & kVersionNonImageFlag)
        throw SceneError(path + ": OpenEXR file holds deep data (unsupported)");
    const bool multiPart = (version & kVersionMultiPartFlag) != 0;
    std::vector<ExrPart> parts;
    do {
        parts.emplace_back();
        readHeader(path, cursor, parts.back());
        checkPartHeader(path, parts.back(), multiPart, (version & kVersionTiledFlag) != 0);
        cursor.require(1, "header list");
    } while (multiPart && bytes[cursor.position()] != 0);
    if (multiPart) cursor.read<uint8_t>("header list");

    // Offset tables: one uint64 per chunk and part; all must fit before any is trusted.
    const uint64_t maxChunks = cursor.remaining() / 8;
    std::vector<std::vector<ExpectedChunk>> chunksOfParts;
    uint64_t totalChunks = 0;
    for (size_t p = 0; p < parts.size(); ++p) {
        chunksOfParts.push_back(expectedChunks(path, parts[p], maxChunks - totalChunks));
        const uint64_t count = chunksOfParts.back().size();
        if (parts[p].chunkCountAttribute >= 0 && uint64_t(parts[p].chunkCountAttribute) != count)
            throw SceneError(path + ": OpenEXR chunkCount attribute says " +
                             std::to_string(parts[p].chunkCountAttribute) + " but the image has " +
                             std::to_string(count) + " chunks");
        totalChunks += count;
    }
    const size_t tablesBegin = cursor.position();
    const size_t tablesEnd = tablesBegin + size_t(totalChunks) * 8;
    std::vector<StoredChunk> stored;
    stored.reserve(size_t(totalChunks));
    for (size_t p = 0; p < parts.size(); ++p) {
        for (const ExpectedChunk& expected : chunksOfParts[p]) {
            const uint64_t offset = cursor.read<uint64_t>("offset table");
            stored.push_back(checkChunk(path, bytes, size, tablesEnd, offset, expected, parts[p],
                                        int(p), multiPart));
        }
    }
    // Chunks must not share bytes: the decoded total is then bounded by the file size.
    std::sort(stored.begin(), stored.end(),
              [](const StoredChunk& a, const StoredChunk& b) { return a.begin < b.begin; });
    for (size_t i = 1; i < stored.size(); ++i)
        if (stored[i].begin < stored[i - 1].end)
            throw SceneError(path + ": OpenEXR chunks at bytes " +
                             std::to_string(stored[i - 1].begin) + " and " +
                             std::to_string(stored[i].begin) + " overlap");
}

}  // namespace pg::image_detail
