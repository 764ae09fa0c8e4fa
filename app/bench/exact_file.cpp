#include "bench/exact_file.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/build_info.h"
#include "core/error.h"
#include "core/inside.h"

namespace shadelab::bench {
namespace {

using nlohmann::json;
constexpr std::string_view kMagic = "shadelab exact image 1\n";

json keyJson(const ExactKey& key) {
    return {{"scene", key.scene},   {"width", key.size.width}, {"height", key.size.height},
            {"lights", key.lights}, {"samples", key.samples},  {"shininess", key.shininess},
            {"build", key.build}};
}

void appendFloat(std::string& out, float value) {
    const auto bits = std::bit_cast<std::uint32_t>(value);
    for (int byte = 0; byte < 4; ++byte)
        out += static_cast<char>((bits >> (8 * byte)) & 0xffu);
}

float floatAt(const std::uint8_t* at) {
    std::uint32_t bits = 0;
    for (int byte = 0; byte < 4; ++byte)
        bits |= static_cast<std::uint32_t>(at[byte]) << (8 * byte);
    return std::bit_cast<float>(bits);
}

} // namespace

ExactKey exactKeyOf(const ExactImage& image, const BenchConfig& config) {
    return {image.scene,      image.size,
            image.lights,     config.exactSamples,
            config.shininess, fmt::format("{} {}", shadelabVersion(), shadelabCommit())};
}

std::string exactFileName(const ExactKey& key) {
    return exactImageStem(key.scene, key.size, key.lights) + ".exact";
}

std::string encodeExactFile(const ExactKey& key, const exact::ExactResult& result) {
    const std::size_t pixels = static_cast<std::size_t>(result.color.width()) *
                               static_cast<std::size_t>(result.color.height());
    std::string out(kMagic);
    out += keyJson(key).dump() + "\n";
    out.reserve(out.size() + pixels * 12);
    out.append(reinterpret_cast<const char*>(result.color.data()),
               result.color.byteCount()); // RGBA8, top row first
    for (const std::vector<float>* values : {&result.coverage, &result.specular})
        for (float v : *values)
            appendFloat(out, v);
    return out;
}

std::optional<exact::ExactResult> readExactFile(const std::filesystem::path& dir,
                                                const ExactKey& key) {
    const std::filesystem::path path = dir / exactFileName(key);
    const std::string what = fmt::format("--exact-dir: {}", path.string());
    const std::size_t pixels =
        static_cast<std::size_t>(key.size.width) * static_cast<std::size_t>(key.size.height);
    // The key's size bounds the file: nothing larger is read. The folder is shared by shards
    // that other jobs ran: no link inside it is followed.
    const std::optional<std::vector<std::uint8_t>> read =
        readFileInsideIfThere(dir, exactFileName(key), 4096 + pixels * 12, what);
    if (!read) return std::nullopt;
    const std::vector<std::uint8_t>& bytes = *read;
    const auto* begin = bytes.data();
    if (bytes.size() < kMagic.size() || std::memcmp(begin, kMagic.data(), kMagic.size()) != 0)
        throw Error("{}: not an exact image file (shadelab bench --exact-dir writes them)", what);
    const auto headerEnd =
        std::find(bytes.begin() + static_cast<std::ptrdiff_t>(kMagic.size()), bytes.end(), '\n');
    if (headerEnd == bytes.end()) throw Error("{}: the file is cut short in its header", what);
    const json header = json::parse(bytes.begin() + static_cast<std::ptrdiff_t>(kMagic.size()),
                                    headerEnd, nullptr, false);
    if (!header.is_object()) throw Error("{}: its header is not a JSON object", what);
    const json wanted = keyJson(key);
    for (const auto& [name, value] : wanted.items())
        if (!header.contains(name) || header[name] != value)
            throw Error("{}: computed for {} {}, this run needs {} (another matrix or build: use "
                        "another folder, or "
                        "remove the file)",
                        what, name, header.contains(name) ? header[name].dump() : "nothing",
                        value.dump());
    const std::size_t offset = static_cast<std::size_t>(headerEnd - bytes.begin()) + 1;
    if (bytes.size() - offset != pixels * 12)
        throw Error("{}: {} bytes of pixels where {}x{} needs {} (cut short or padded)", what,
                    bytes.size() - offset, key.size.width, key.size.height, pixels * 12);
    exact::ExactResult result;
    result.color = Image(key.size.width, key.size.height);
    const std::uint8_t* at = begin + offset;
    std::memcpy(result.color.data(), at, result.color.byteCount());
    at += result.color.byteCount();
    result.coverage.resize(pixels);
    result.specular.resize(pixels);
    for (std::size_t i = 0; i < pixels; ++i, at += 4) {
        result.coverage[i] = floatAt(at);
        if (!(result.coverage[i] >= 0.0f && result.coverage[i] <= 1.0f))
            throw Error("{}: pixel {} has coverage {}, outside 0..1", what, i, result.coverage[i]);
    }
    for (std::size_t i = 0; i < pixels; ++i, at += 4) {
        result.specular[i] = floatAt(at);
        if (!(std::isfinite(result.specular[i]) && result.specular[i] >= 0.0f))
            throw Error("{}: pixel {} has specular weighting {}, not a finite number >= 0", what, i,
                        result.specular[i]);
    }
    return result;
}

} // namespace shadelab::bench
