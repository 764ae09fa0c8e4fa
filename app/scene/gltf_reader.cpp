#include "scene/gltf_reader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/files.h"
#include "core/json_read.h"
#include "core/text.h"
#include "scene/gltf_schema.h"

namespace shadelab {
namespace fs = std::filesystem;
namespace {

// JSON nested deeper than this is refused before tinygltf sees it: tinygltf converts JSON
// values recursively and overflows the stack somewhere past 10,000 levels (less under ASan).
// glTF's own structures nest 7 deep; 256 leaves extras and extensions room.
constexpr std::size_t kMaxJsonDepth = 256;

std::string joinLines(const std::string& text) {
    std::string out;
    for (const std::string& line : nonEmptyLines(text))
        out += (out.empty() ? "" : "; ") + line;
    return out;
}

// Images are not decoded while tinygltf parses: its image callback only keeps the encoded
// bytes of images named by URI (a file or a data URI), and ignores the bytes it offers for an
// image in a buffer view, which it takes from the buffer before anyone has checked that the
// view lies inside it. The Loader decodes, after its own checks, only the images a drawn
// material uses.
struct ImageSink {
    std::vector<std::vector<std::uint8_t>> encoded; // by image index; empty: not (yet) read
    std::string file;
    std::string error;
};

bool keepImageCallback(tinygltf::Image* image, const int imageIndex, std::string* err,
                       std::string* /*warn*/, int, int, const unsigned char* bytes, int size,
                       void* user) {
    auto& sink = *static_cast<ImageSink*>(user);
    if (imageIndex < 0 || !image) {
        sink.error = fmt::format("{}: image index {} is invalid", sink.file, imageIndex);
        if (err) *err = sink.error;
        return false;
    }
    if (image->bufferView >= 0) return true; // read from the checked view later
    if (sink.encoded.size() <= static_cast<std::size_t>(imageIndex))
        sink.encoded.resize(static_cast<std::size_t>(imageIndex) + 1);
    if (bytes && size > 0)
        sink.encoded[static_cast<std::size_t>(imageIndex)].assign(bytes, bytes + size);
    return true;
}

// Where the text's large data URIs were taken out (liftLargeDataUris): `at` in the shortened
// text, `removed` bytes that stood there. A message's position is said in the file's own text.
struct Lift {
    std::size_t at = 0, removed = 0;
};

// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error
// while parsing value - invalid literal; last read: 'no'" as "line 1, column 2: invalid literal",
// the column counted in the file's text (lifted strings held no line break).
std::string jsonSyntaxProblem(const nlohmann::json::parse_error& e, std::string_view text,
                              const std::vector<Lift>& lifts) {
    const std::string what = e.what();
    std::size_t shift = 0, line = 1, column = 0;
    const std::size_t error = std::min<std::size_t>(e.byte, text.size());
    const std::size_t lineStart = text.substr(0, error).rfind('\n');
    for (const Lift& lift : lifts)
        if (lift.at < error) shift += lift.removed;
    std::string where = fmt::format("byte {}", e.byte + shift);
    if (const int matched =
            std::sscanf(what.c_str() + std::min(what.find(" at line "), what.size()),
                        " at line %zu, column %zu", &line, &column);
        matched == 2) {
        std::size_t sameLine = 0;
        for (const Lift& lift : lifts)
            if (lift.at < error && (lineStart == std::string_view::npos || lift.at > lineStart))
                sameLine += lift.removed;
        where = fmt::format("line {}, column {}", line, column + sameLine);
    }
    std::string reason;
    if (const auto dash = what.find(" - "); dash != std::string::npos) {
        reason = what.substr(dash + 3);
        reason = reason.substr(0, reason.find(';'));
    }
    return reason.empty() ? where : where + ": " + reason;
}

// Parses the JSON once, for the schema and the data URIs, refusing nesting deeper than
// kMaxJsonDepth (nlohmann's parser keeps its own stack, but tinygltf's conversion recurses) and
// text that is not JSON, in one line each. The depth is counted in one pass over the text
// before it is parsed (core/json_read.h): a parse callback would see every value, and
// nlohmann's callback parser looks through an object's members each time one ends, which cost
// the square of a list's length (a million samplers took minutes).
nlohmann::json parseJson(std::string_view text, const std::string& file,
                         const std::vector<Lift>& lifts) {
    if (jsonNestingDepth(text) > kMaxJsonDepth)
        throw Error(
            "{}: not a valid glTF file: its JSON nests deeper than shadelab's limit of {} levels",
            file, kMaxJsonDepth);
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
        throw Error("{}: not a valid glTF file: it is not JSON: {}", file,
                    jsonSyntaxProblem(e, text, lifts));
    } catch (const nlohmann::json::exception& e) {
        // out_of_range: a number too large for a double ("number overflow parsing '1e999'").
        std::string why = e.what();
        if (const auto end = why.find("] ");
            why.starts_with("[json.exception") && end != std::string::npos)
            why = why.substr(end + 2);
        throw Error("{}: not a valid glTF file: it is not JSON: {}", file, why);
    }
}

std::uint32_t readU32(std::span<const std::uint8_t> bytes, std::size_t at) {
    return static_cast<std::uint32_t>(bytes[at]) | static_cast<std::uint32_t>(bytes[at + 1]) << 8 |
           static_cast<std::uint32_t>(bytes[at + 2]) << 16 |
           static_cast<std::uint32_t>(bytes[at + 3]) << 24;
}

// The GLB container (glTF 2.0, 4.4): a 12-byte header, a JSON chunk, an optional BIN chunk,
// each chunk with an 8-byte header of its own. Checked in full before tinygltf reads it
// (tinygltf 2.7 lets a BIN chunk end up to 8 bytes past the file). Returns the JSON text.
std::string_view checkGlbContainer(std::span<const std::uint8_t> bytes, const std::string& file) {
    const auto broken = [&file](const std::string& why) {
        return Error("{}: not a valid glTF binary file: {}", file, why);
    };
    if (bytes.size() < 20)
        throw broken(fmt::format("{} bytes is shorter than a GLB header", bytes.size()));
    const std::uint32_t version = readU32(bytes, 4), length = readU32(bytes, 8);
    if (version != 2) throw broken(fmt::format("GLB version {}; shadelab reads glTF 2.0", version));
    if (length != bytes.size())
        throw broken(
            fmt::format("its header says {} bytes, the file has {}", length, bytes.size()));
    const std::uint64_t jsonLength = readU32(bytes, 12);
    if (readU32(bytes, 16) != 0x4E4F534Au) throw broken("the first chunk is not JSON");
    if (20 + jsonLength > length)
        throw broken(
            fmt::format("the JSON chunk of {} bytes runs past the end of the file", jsonLength));
    const std::uint64_t binAt = 20 + jsonLength;
    if (binAt < length) {
        if (binAt + 8 > length) throw broken("the file ends inside a chunk header");
        const std::uint64_t binLength = readU32(bytes, binAt);
        if (binAt + 8 + binLength > length)
            throw broken(
                fmt::format("the chunk at byte {} declares {} bytes, {} more than the file holds",
                            binAt, binLength, binAt + 8 + binLength - length));
    }
    return {reinterpret_cast<const char*>(bytes.data()) + 20, static_cast<std::size_t>(jsonLength)};
}

// Files a glTF names (buffers and images by URI) are read through these callbacks, which keep
// every read inside the model's own folder: a URI such as "../../etc/shadow" is refused, and
// so is a symbolic link that leads out. A read that would take the total past kMaxReadBytes is
// refused before it is made.

// --- data URIs, decoded once ----------------------------------------------------------------
// tinygltf decodes a data URI through three copies of it (a substring, a decoded string, the
// buffer), beside the file and its parsed JSON: a file of data URIs cost five times its size.
// shadelab decodes them itself, straight into the buffer or image bytes, replaces each URI by
// a name of its own (kInlinePrefix + index) and serves those bytes to tinygltf through the file
// callbacks, which move them into the buffer without a copy.
constexpr std::string_view kInlinePrefix = "shadelab-data-uri-";

std::optional<std::vector<std::uint8_t>> decodeBase64(std::string_view text) {
    static const auto table = [] {
        std::array<std::int8_t, 256> t{};
        t.fill(-1);
        const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < 64; ++i)
            t[static_cast<unsigned char>(alphabet[i])] = static_cast<std::int8_t>(i);
        return t;
    }();
    while (!text.empty() && text.back() == '=')
        text.remove_suffix(1);
    if (text.size() % 4 == 1) return std::nullopt;
    std::vector<std::uint8_t> out;
    out.reserve(text.size() / 4 * 3 + 2);
    std::uint32_t bits = 0;
    int count = 0;
    for (unsigned char c : text) {
        const int value = table[c];
        if (value < 0) return std::nullopt;
        bits = bits << 6 | static_cast<std::uint32_t>(value);
        if (++count == 4) {
            out.insert(out.end(),
                       {static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8),
                        static_cast<std::uint8_t>(bits)});
            bits = 0;
            count = 0;
        }
    }
    if (count == 2) out.push_back(static_cast<std::uint8_t>(bits >> 4));
    if (count == 3)
        out.insert(out.end(),
                   {static_cast<std::uint8_t>(bits >> 10), static_cast<std::uint8_t>(bits >> 2)});
    return out;
}

// Data URIs of at least this many bytes are decoded from the file's text before it is parsed:
// nlohmann's lexer grows a string by doubling its buffer and then copies it into the document
// (and keeps every byte of whitespace it skips in a buffer of its own), so a large URI was held
// three times beside the file (a 134 MB file peaked at 4x its size).
constexpr std::size_t kLiftBytes = 64u << 10;

// Decodes every data URI of at least kLiftBytes in the JSON text `json` into `inlined` and
// puts its kInlinePrefix name in its place, shortening the text in one pass (returns the new
// length; `lifts` says where, for messages). Only strings a scan can take whole are lifted (no
// escape inside, a base64 data URI that decodes); any other is left for takeDataUris, which
// names the buffer or image of a broken one. A lifted string anywhere but a buffer's or an
// image's uri becomes a name nothing reads.
std::size_t liftLargeDataUris(std::span<char> json, std::vector<std::vector<std::uint8_t>>& inlined,
                              std::vector<Lift>& lifts) {
    std::size_t read = 0, write = 0;
    const auto copy = [&](std::size_t until) {
        if (write != read) std::memmove(json.data() + write, json.data() + read, until - read);
        write += until - read;
        read = until;
    };
    while (read < json.size()) {
        const char* quote =
            static_cast<const char*>(std::memchr(json.data() + read, '"', json.size() - read));
        if (!quote) break;
        const std::size_t begin = static_cast<std::size_t>(quote - json.data()) + 1;
        bool escaped = false;
        std::size_t end = begin;
        while (end < json.size() && json[end] != '"') {
            if (json[end] == '\\') escaped = true, ++end;
            ++end;
        }
        if (end >= json.size()) break; // an unterminated string: the parse will say so
        const std::string_view text(json.data() + begin, end - begin);
        std::optional<std::vector<std::uint8_t>> bytes;
        if (!escaped && text.size() >= kLiftBytes && text.starts_with("data:"))
            if (const std::size_t comma = text.find(',');
                comma != std::string_view::npos && text.substr(0, comma).ends_with(";base64"))
                bytes = decodeBase64(text.substr(comma + 1));
        if (!bytes) {
            copy(end + 1);
            continue;
        }
        copy(begin); // up to and with the opening quote
        const std::string name = fmt::format("{}{}", kInlinePrefix, inlined.size());
        std::memcpy(json.data() + write, name.data(),
                    name.size()); // behind `read`: the URI is decoded
        write += name.size();
        lifts.push_back({write, text.size() - name.size()});
        read = end; // the closing quote comes with the next copy
        inlined.push_back(std::move(*bytes));
    }
    copy(json.size());
    return write;
}

// Replaces the data URIs of buffers and images in `document` by kInlinePrefix names; their
// bytes go to `inlined`, by that index. Returns the JSON text to parse, or nothing when it had
// none.
std::optional<std::string> takeDataUris(nlohmann::json& document,
                                        std::vector<std::vector<std::uint8_t>>& inlined,
                                        const std::string& file) {
    bool changed = false;
    for (const char* kind : {"buffers", "images"}) {
        auto list = document.find(kind);
        if (list == document.end() || !list->is_array()) continue;
        for (std::size_t i = 0; i < list->size(); ++i) {
            nlohmann::json& item = (*list)[i];
            if (!item.is_object()) continue;
            auto uri = item.find("uri");
            if (uri == item.end() || !uri->is_string()) continue;
            const std::string& text = uri->get_ref<const std::string&>();
            if (!text.starts_with("data:")) continue;
            const auto comma = text.find(',');
            if (comma == std::string::npos ||
                std::string_view(text).substr(0, comma).ends_with(";base64") == false)
                throw Error(
                    "{}: {}[{}].uri: a data URI that is not base64 (data:[TYPE];base64,DATA)", file,
                    kind, i);
            std::optional<std::vector<std::uint8_t>> bytes =
                decodeBase64(std::string_view(text).substr(comma + 1));
            if (!bytes) throw Error("{}: {}[{}].uri: its data is not valid base64", file, kind, i);
            *uri = fmt::format("{}{}", kInlinePrefix, inlined.size()); // frees the URI's text
            inlined.push_back(std::move(*bytes));
            changed = true;
        }
    }
    if (!changed) return std::nullopt;
    return document.dump();
}

// The GLB `bytes` with its JSON chunk replaced by `json` (padded with spaces, as the spec says).
std::vector<std::uint8_t> withJsonChunk(std::span<const std::uint8_t> bytes, std::string json) {
    while (json.size() % 4)
        json += ' ';
    const std::size_t oldJson = readU32(bytes, 12);
    const std::span<const std::uint8_t> rest = bytes.subspan(20 + oldJson);
    std::vector<std::uint8_t> out(20 + json.size() + rest.size());
    const auto u32 = [&out](std::size_t at, std::size_t v) {
        for (int i = 0; i < 4; ++i)
            out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
    };
    std::memcpy(out.data(), bytes.data(), 8); // magic, version
    u32(8, out.size());
    u32(12, json.size());
    std::memcpy(out.data() + 16, "JSON", 4);
    std::memcpy(out.data() + 20, json.data(), json.size());
    if (!rest.empty()) std::memcpy(out.data() + 20 + json.size(), rest.data(), rest.size());
    return out;
}

struct FileAccess {
    fs::path folder;    // canonical
    std::string prefix; // the folder as tinygltf joins it in front of a URI
    std::string file;
    std::string error;                // a refusal: the load fails with it
    std::vector<std::string> missing; // URIs that name no file
    std::uint64_t bytesRead = 0;      // by every file read so far (the model's own bytes too)
    std::vector<std::vector<std::uint8_t>>
        inlined; // decoded data URIs, served as kInlinePrefix + i

    // The data URI a kInlinePrefix name stands for, or -1.
    int inlinedIndex(const std::string& path) const {
        const std::string uri = uriOf(path);
        if (!uri.starts_with(kInlinePrefix)) return -1;
        const std::string_view digits = std::string_view(uri).substr(kInlinePrefix.size());
        std::size_t index = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
        return ec == std::errc() && end == digits.data() + digits.size() && index < inlined.size()
                   ? static_cast<int>(index)
                   : -1;
    }

    std::string uriOf(const std::string& path) const {
        return path.rfind(prefix, 0) == 0 ? path.substr(prefix.size()) : path;
    }

    // tinygltf looks for a URI in the model's folder, then again relative to the working
    // directory: only the first is shadelab's to answer (the second would read outside).
    bool isFallback(const std::string& path) const {
        return !prefix.empty() && path.rfind(prefix, 0) != 0;
    }

    bool allowed(const std::string& path) {
        std::error_code ec;
        const fs::path resolved = fs::weakly_canonical(fs::path(path), ec);
        const auto [end, rest] =
            std::mismatch(folder.begin(), folder.end(), resolved.begin(), resolved.end());
        if (!ec && end == folder.end()) return true;
        if (error.empty())
            error = fmt::format("{}: refuses to read '{}': it is outside the model's folder", file,
                                uriOf(path));
        return false;
    }
};

bool fileExistsCallback(const std::string& path, void* user) {
    auto& access = *static_cast<FileAccess*>(user);
    if (access.isFallback(path)) return false;
    if (access.inlinedIndex(path) >= 0) return true;
    if (!access.allowed(path)) return false;
    // Never opened here: tinygltf's own FileExists opens the file, and a FIFO blocks in open.
    const std::string type = describeFileType(path);
    if (type == "a regular file") return true;
    if (type == "nothing") {
        if (std::find(access.missing.begin(), access.missing.end(), access.uriOf(path)) ==
            access.missing.end())
            access.missing.push_back(access.uriOf(path));
    } else if (access.error.empty()) {
        access.error = fmt::format("{}: refuses to read '{}': it is {}, not a regular file",
                                   access.file, access.uriOf(path), type);
    }
    return false;
}

std::string expandFilePathCallback(const std::string& path, void*) { return path; }

bool readWholeFileCallback(std::vector<unsigned char>* out, std::string* err,
                           const std::string& path, void* user) {
    auto& access = *static_cast<FileAccess*>(user);
    if (const int index = access.inlinedIndex(path); index >= 0) {
        *out = std::move(
            access.inlined[static_cast<std::size_t>(index)]); // no copy: tinygltf swaps it in
        return true;
    }
    if (!access.allowed(path)) {
        if (err) *err = access.error;
        return false;
    }
    try {
        // The limit is on everything a model makes shadelab read, not on each file.
        const std::uint64_t left =
            access.bytesRead < kMaxReadBytes ? kMaxReadBytes - access.bytesRead : 0;
        *out =
            readRegularFile(path, left, fmt::format("{}: '{}'", access.file, access.uriOf(path)));
        access.bytesRead += out->size();
        return true;
    } catch (const Error& e) {
        if (access.error.empty()) access.error = e.what();
        if (err) *err = e.what();
        return false;
    }
}

bool writeWholeFileCallback(std::string* err, const std::string&, const std::vector<unsigned char>&,
                            void*) {
    if (err) *err = "shadelab never writes through the glTF loader";
    return false;
}

// A GLB whose JSON chunk, at 20, shrank to `jsonLength` bytes ending before `oldEnd`: the chunk
// padded to 4 bytes, the rest of the file moved up behind it, the header's lengths written anew.
// Returns the padded length.
std::size_t closeGlbAfterJson(std::vector<std::uint8_t>& fileBytes, std::size_t oldEnd,
                              std::size_t jsonLength) {
    const std::size_t jsonAt = 20;
    while (jsonLength % 4)
        fileBytes[jsonAt + jsonLength++] = ' ';
    std::memmove(fileBytes.data() + jsonAt + jsonLength, fileBytes.data() + oldEnd,
                 fileBytes.size() - oldEnd);
    fileBytes.resize(fileBytes.size() - (oldEnd - jsonAt - jsonLength));
    const auto u32 = [&](std::size_t at, std::size_t v) {
        for (int i = 0; i < 4; ++i)
            fileBytes[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
    };
    u32(8, fileBytes.size());
    u32(12, jsonLength);
    return jsonLength;
}

// Large data URIs decoded straight from the file's text, which is shortened in place. Returns
// the JSON text as it is now.
std::string_view liftFromFile(std::vector<std::uint8_t>& fileBytes, bool binary,
                              std::string_view json,
                              std::vector<std::vector<std::uint8_t>>& inlined,
                              std::vector<Lift>& lifts) {
    const std::size_t jsonAt = binary ? 20 : 0;
    std::size_t jsonLength = liftLargeDataUris(
        {reinterpret_cast<char*>(fileBytes.data()) + jsonAt, json.size()}, inlined, lifts);
    if (lifts.empty()) return json;
    if (binary)
        jsonLength = closeGlbAfterJson(fileBytes, jsonAt + json.size(), jsonLength);
    else
        fileBytes.resize(jsonLength);
    return {reinterpret_cast<const char*>(fileBytes.data()) + jsonAt, jsonLength};
}

// The document against the specification, every property with its JSON pointer
// (scene/gltf_schema.h), before tinygltf reads what it would trust. Data URIs decoded here,
// once; returns the bytes for tinygltf to parse without them, in `rewritten` where they
// changed. The document goes with the return: tinygltf parses its own.
std::span<const std::uint8_t> checkedLeanBytes(std::span<const std::uint8_t> bytes, bool binary,
                                               std::string_view json, const std::string& file,
                                               const std::vector<Lift>& lifts, FileAccess& access,
                                               GltfDocument& result,
                                               std::vector<std::uint8_t>& rewritten) {
    nlohmann::json document = parseJson(json, file, lifts);
    checkGltfSchema(document, file, result.warnings);
    if (std::optional<std::string> lean = takeDataUris(document, access.inlined, file)) {
        rewritten = binary ? withJsonChunk(bytes, std::move(*lean))
                           : std::vector<std::uint8_t>(lean->begin(), lean->end());
        return rewritten;
    }
    return bytes;
}

// What the file callbacks need: the folder they may read in, and the bytes read so far.
// Returns the folder as tinygltf's base directory.
std::string openAccess(FileAccess& access, const fs::path& folder, const std::string& file,
                       std::size_t modelBytes) {
    std::error_code ec;
    access.folder = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
    const std::string baseDir = folder.string();
    access.prefix = baseDir.empty() ? "" : (baseDir.back() == '/' ? baseDir : baseDir + "/");
    access.file = file;
    access.bytesRead = modelBytes;
    for (const auto& data : access.inlined)
        access.bytesRead += data.size();
    return baseDir;
}

bool loadWithTinygltf(tinygltf::TinyGLTF& parser, tinygltf::Model& model, bool binary,
                      std::span<const std::uint8_t> bytes, const std::string& baseDir,
                      std::string& err, std::string& warn) {
    return binary ? parser.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                static_cast<unsigned int>(bytes.size()), baseDir)
                  : parser.LoadASCIIFromString(&model, &err, &warn,
                                               reinterpret_cast<const char*>(bytes.data()),
                                               static_cast<unsigned int>(bytes.size()), baseDir);
}

// The load's refusals, in this order: a file the callbacks refused, an image, tinygltf's error.
void checkLoaded(bool ok, const FileAccess& access, const ImageSink& sink, const std::string& err,
                 const std::string& file, bool binary) {
    if (!access.error.empty()) throw Error(access.error);
    if (!sink.error.empty()) throw Error(sink.error);
    if (ok) return;
    // A buffer that names no file: say so (tinygltf's "File not found" after a second look
    // in the working directory says less). A missing buffer fails the load, a missing image
    // only warns, so the error text tells which of the missing URIs was a buffer.
    for (const std::string& uri : access.missing)
        if (err.find("File not found : " + uri) != std::string::npos)
            throw Error("{}: buffer '{}' does not exist (no such file in {})", file, uri,
                        access.folder.string());
    const std::string reason = joinLines(err);
    throw Error("{}: not a valid glTF {}file: {}", file, binary ? "binary " : "",
                reason.empty() ? "unknown parse error" : reason);
}

// tinygltf's warnings without its own lines about image files it could not find: the scene
// builder says it better, for the images a drawn material uses.
std::string keptWarnings(const std::string& warn) {
    std::string kept;
    for (const std::string& line : nonEmptyLines(warn))
        if (!line.starts_with("File not found") && !line.starts_with("Failed to load external"))
            kept += line + "\n";
    return joinLines(kept);
}

} // namespace

GltfDocument readGltfDocument(std::span<const std::uint8_t> bytes, const std::string& file,
                              const fs::path& folder) {
    return readGltfDocument(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), file, folder);
}

GltfDocument readGltfDocument(std::vector<std::uint8_t> fileBytes, const std::string& file,
                              const fs::path& folder) {
    const bool binary = fileBytes.size() >= 4 && std::memcmp(fileBytes.data(), "glTF", 4) == 0;
    // What tinygltf would trust, checked first: the GLB container, then the JSON's depth.
    std::string_view json =
        binary
            ? checkGlbContainer(fileBytes, file)
            : std::string_view(reinterpret_cast<const char*>(fileBytes.data()), fileBytes.size());
    GltfDocument result;
    FileAccess access;
    std::vector<Lift> lifts;
    json = liftFromFile(fileBytes, binary, json, access.inlined, lifts);
    std::vector<std::uint8_t> rewritten;
    const std::span<const std::uint8_t> bytes =
        checkedLeanBytes(fileBytes, binary, json, file, lifts, access, result, rewritten);
    ImageSink sink{{}, file, {}};
    tinygltf::TinyGLTF parser;
    parser.SetImageLoader(keepImageCallback, &sink);
    const std::string baseDir = openAccess(access, folder, file, bytes.size());
    parser.SetFsCallbacks({fileExistsCallback, expandFilePathCallback, readWholeFileCallback,
                           writeWholeFileCallback, &access});
    std::string err, warn;
    const bool ok = loadWithTinygltf(parser, result.model, binary, bytes, baseDir, err, warn);
    checkLoaded(ok, access, sink, err, file, binary);
    if (const std::string w = keptWarnings(warn); !w.empty())
        result.warnings.push_back(fmt::format("{}: {}", file, w));
    result.encodedImages = std::move(sink.encoded);
    result.bytesRead = access.bytesRead;
    return result;
}

} // namespace shadelab
