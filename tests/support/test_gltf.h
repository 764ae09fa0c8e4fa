#pragma once
// Builds small glTF files for tests: binary data is appended to one buffer, written as a
// base64 data URI (or as a .bin beside the file, or as a .glb), with accessors described by
// hand so a test states exactly what the file holds.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shadelab::test {

class TestGltf {
public:
    nlohmann::json json;

    TestGltf() {
        json["asset"] = {{"version", "2.0"}, {"generator", "shadelab tests"}};
        json["buffers"] = nlohmann::json::array();
        json["bufferViews"] = nlohmann::json::array();
        json["accessors"] = nlohmann::json::array();
    }

    // Appends raw bytes (4-byte aligned) as a new buffer view; returns its index.
    template <typename T> int addView(const std::vector<T>& values, int byteStride = 0) {
        while (bytes_.size() % 4)
            bytes_.push_back(0);
        const std::size_t offset = bytes_.size();
        bytes_.resize(offset + values.size() * sizeof(T));
        std::memcpy(bytes_.data() + offset, values.data(), values.size() * sizeof(T));
        nlohmann::json view = {
            {"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}};
        if (byteStride) view["byteStride"] = byteStride;
        json["bufferViews"].push_back(view);
        return static_cast<int>(json["bufferViews"].size()) - 1;
    }

    int addAccessor(int view, int componentType, std::size_t count, const std::string& type,
                    bool normalized = false, std::size_t byteOffset = 0) {
        nlohmann::json accessor = {
            {"componentType", componentType}, {"count", count}, {"type", type}};
        if (view >= 0) accessor["bufferView"] = view;
        if (normalized) accessor["normalized"] = true;
        if (byteOffset) accessor["byteOffset"] = byteOffset;
        json["accessors"].push_back(accessor);
        return static_cast<int>(json["accessors"].size()) - 1;
    }

    int addFloats(const std::vector<float>& values, const std::string& type, int components) {
        const int view = addView(values);
        const int accessor = addAccessor(view, 5126, values.size() / components, type);
        if (type == "VEC3") { // POSITION needs min and max
            float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
            for (std::size_t i = 0; i < values.size(); ++i) {
                lo[i % 3] = std::min(lo[i % 3], values[i]);
                hi[i % 3] = std::max(hi[i % 3], values[i]);
            }
            json["accessors"][accessor]["min"] = {lo[0], lo[1], lo[2]};
            json["accessors"][accessor]["max"] = {hi[0], hi[1], hi[2]};
        }
        return accessor;
    }

    // One triangle-list primitive in a new mesh; returns the mesh index.
    int addMesh(nlohmann::json attributes, int indices = -1, int mode = -1, int material = -1) {
        nlohmann::json primitive = {{"attributes", attributes}};
        if (indices >= 0) primitive["indices"] = indices;
        if (mode >= 0) primitive["mode"] = mode;
        if (material >= 0) primitive["material"] = material;
        json["meshes"].push_back({{"primitives", {primitive}}});
        return static_cast<int>(json["meshes"].size()) - 1;
    }

    int addNode(nlohmann::json node) {
        json["nodes"].push_back(node);
        return static_cast<int>(json["nodes"].size()) - 1;
    }

    void setScene(std::vector<int> roots) {
        json["scenes"] = {{{"nodes", roots}}};
        json["scene"] = 0;
    }

    // Writes FILE.gltf with the buffer as a data URI.
    void writeEmbedded(const std::filesystem::path& path) { std::ofstream(path) << embeddedText(); }

    // The .gltf text with the buffer as a data URI, in memory.
    std::string embeddedText() {
        finishBuffer("data:application/octet-stream;base64," + base64(bytes_));
        return json.dump(2);
    }

    // Writes FILE.gltf and FILE.bin beside it.
    void writeExternal(const std::filesystem::path& path) {
        std::filesystem::path bin = path;
        bin.replace_extension(".bin");
        finishBuffer(bin.filename().string());
        std::ofstream(path) << json.dump(2);
        std::ofstream(bin, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes_.data()),
                   static_cast<std::streamsize>(bytes_.size()));
    }

    // Writes a .glb: header, JSON chunk, BIN chunk.
    void writeBinary(const std::filesystem::path& path) {
        const std::vector<std::uint8_t> glb = binaryBytes();
        std::ofstream(path, std::ios::binary)
            .write(reinterpret_cast<const char*>(glb.data()),
                   static_cast<std::streamsize>(glb.size()));
    }

    // The .glb in memory.
    std::vector<std::uint8_t> binaryBytes() {
        json["buffers"] = {{{"byteLength", bytes_.size()}}};
        return glbFile(json.dump(), bytes_);
    }

    // A GLB container around `text` and `bin` (each padded to 4 bytes). The BIN chunk header
    // declares `binLength` bytes when given (a lie, for hostile tests), else the padded size;
    // an empty `bin` leaves the BIN chunk out.
    static std::vector<std::uint8_t> glbFile(std::string text, std::vector<std::uint8_t> bin,
                                             long long binLength = -1) {
        while (text.size() % 4)
            text += ' ';
        while (bin.size() % 4)
            bin.push_back(0);
        std::vector<std::uint8_t> out;
        const auto u32 = [&out](std::uint32_t v) {
            for (int i = 0; i < 4; ++i)
                out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
        };
        const auto bytes = [&out](const void* p, std::size_t n) {
            out.insert(out.end(), static_cast<const std::uint8_t*>(p),
                       static_cast<const std::uint8_t*>(p) + n);
        };
        bytes("glTF", 4);
        u32(2);
        u32(static_cast<std::uint32_t>(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size())));
        u32(static_cast<std::uint32_t>(text.size()));
        bytes("JSON", 4);
        bytes(text.data(), text.size());
        if (!bin.empty()) {
            u32(static_cast<std::uint32_t>(binLength >= 0 ? binLength
                                                          : static_cast<long long>(bin.size())));
            bytes("BIN\0", 4);
            bytes(bin.data(), bin.size());
        }
        return out;
    }

    static std::string base64(const std::vector<std::uint8_t>& data) {
        static const char* alphabet =
            "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        std::string out;
        std::size_t i = 0;
        for (; i + 2 < data.size(); i += 3) {
            const std::uint32_t v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
            out += {alphabet[(v >> 18) & 63], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63],
                    alphabet[v & 63]};
        }
        if (i + 1 == data.size()) {
            const std::uint32_t v = data[i] << 16;
            out += {alphabet[(v >> 18) & 63], alphabet[(v >> 12) & 63], '=', '='};
        } else if (i + 2 == data.size()) {
            const std::uint32_t v = (data[i] << 16) | (data[i + 1] << 8);
            out +=
                {alphabet[(v >> 18) & 63], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63], '='};
        }
        return out;
    }

    std::vector<std::uint8_t>& bytes() { return bytes_; }

private:
    void finishBuffer(const std::string& uri) {
        json["buffers"] = {{{"byteLength", bytes_.size()}, {"uri", uri}}};
    }
    std::vector<std::uint8_t> bytes_;
};

// A fresh, empty folder under the system's temporary folder, removed with the object.
class TempDir {
public:
    TempDir() {
        std::string pattern =
            (std::filesystem::temp_directory_path() / "shadelab-test-XXXXXX").string();
        path_ = mkdtemp(pattern.data());
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

} // namespace shadelab::test
