#include "scene/gltf_schema.h"

#include <cmath>
#include <initializer_list>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/json_read.h"

namespace shadelab {
namespace {

using nlohmann::json;

const std::set<std::string> kSupportedExtensions = {"KHR_mesh_quantization", "KHR_lights_punctual"};

// A JSON pointer (RFC 6901), as glTF-Validator names what it reports.
std::string escapeToken(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

class Schema {
public:
    Schema(const json& root, std::string file, std::vector<std::string>& warnings)
        : root_(root), file_(std::move(file)), warnings_(warnings) {}

    void check();

private:
    [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
        throw Error("{}: {}: {}", file_, path.empty() ? "/" : path, problem);
    }
    void warn(const std::string& path, const std::string& problem) {
        warnings_.push_back(fmt::format("{}: {}: {}", file_, path, problem));
    }
    static std::string at(const std::string& path, const std::string& key) {
        return path + "/" + escapeToken(key);
    }
    static std::string at(const std::string& path, std::size_t index) {
        return fmt::format("{}/{}", path, index);
    }

    const json* member(const json& object, const char* key) const {
        auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }
    std::size_t countOf(const char* collection) const {
        const json* list = member(root_, collection);
        return list && list->is_array() ? list->size() : 0;
    }

    // --- the kinds of value -------------------------------------------------------------------
    const json& object(const json& value, const std::string& path) const {
        if (!value.is_object())
            fail(path, fmt::format("must be an object, is {}", jsonTypeName(value)));
        return value;
    }
    static bool isInteger(const json& value) {
        if (value.is_number_integer()) return true;
        if (!value.is_number_float()) return false;
        const double d = value.get<double>();
        return std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9.007199254740992e15;
    }
    double number(const json& value, const std::string& path) const {
        if (!value.is_number())
            fail(path, fmt::format("must be a number, is {}", jsonTypeName(value)));
        return value.get<double>();
    }
    long long integer(const json& value, const std::string& path) const {
        if (!isInteger(value))
            fail(path, fmt::format("must be an integer, is {}",
                                   value.is_number() ? value.dump() : jsonTypeName(value)));
        return value.is_number_float() ? static_cast<long long>(value.get<double>())
               : value.is_number_unsigned() && value.get<std::uint64_t>() > 9007199254740992ull
                   ? 9007199254740992ll
                   : value.get<long long>();
    }

    // An optional member of `object`; `check` is called with it and its path when present.
    template <typename Check>
    void optional(const json& object, const char* key, const std::string& path, Check check) {
        if (const json* value = member(object, key)) check(*value, at(path, key));
    }
    template <typename Check>
    void required(const json& object, const char* key, const std::string& path, Check check) {
        const json* value = member(object, key);
        if (!value) fail(path, fmt::format("'{}' is required", key));
        check(*value, at(path, key));
    }
    // An array of objects, each checked by `check(object, path)`.
    template <typename Check> void objects(const json& list, const std::string& path, Check check) {
        if (!list.is_array())
            fail(path, fmt::format("must be an array, is {}", jsonTypeName(list)));
        for (std::size_t i = 0; i < list.size(); ++i)
            check(object(list[i], at(path, i)), at(path, i));
    }
    template <typename Check> void topLevel(const char* key, Check check) {
        if (const json* list = member(root_, key))
            objects(*list, fmt::format("/{}", key),
                    check); // not "/" + string: GCC 12's false -Wrestrict
    }

    auto integerIn(long long lo, long long hi) {
        return [this, lo, hi](const json& value, const std::string& path) {
            const long long v = integer(value, path);
            if (v < lo || v > hi) fail(path, fmt::format("{} is outside {}..{}", v, lo, hi));
        };
    }
    auto integerOneOf(std::initializer_list<long long> allowed) {
        const std::vector<long long> values(allowed);
        return [this, values](const json& value, const std::string& path) {
            const long long v = integer(value, path);
            for (long long a : values)
                if (v == a) return;
            fail(path, fmt::format("{} is not one of the values glTF allows", v));
        };
    }
    auto numberIn(double lo, double hi) {
        return [this, lo, hi](const json& value, const std::string& path) {
            const double v = number(value, path);
            if (!(v >= lo && v <= hi)) fail(path, fmt::format("{} is outside {}..{}", v, lo, hi));
        };
    }
    // An index into a top-level collection (or, with `list`, into that array).
    auto indexInto(const char* collection) {
        return [this, collection](const json& value, const std::string& path) {
            const long long v = integer(value, path);
            const std::size_t count = countOf(collection);
            if (v < 0 || static_cast<std::size_t>(v) >= count)
                fail(path, fmt::format("{} is not an index into {} ({} element{})", v, collection,
                                       count, count == 1 ? "" : "s"));
        };
    }
    auto numbers(std::size_t count) {
        return [this, count](const json& value, const std::string& path) {
            if (!value.is_array())
                fail(path, fmt::format("must be an array of {} numbers, is {}", count,
                                       jsonTypeName(value)));
            if (value.size() != count)
                fail(path, fmt::format("must hold {} numbers, holds {}", count, value.size()));
            for (std::size_t i = 0; i < value.size(); ++i)
                number(value[i], at(path, i));
        };
    }
    // An array whose every element passes `each(element, path)`.
    template <typename Each> auto arrayOf(Each each) {
        return [this, each](const json& list, const std::string& path) {
            if (!list.is_array())
                fail(path, fmt::format("must be an array, is {}", jsonTypeName(list)));
            for (std::size_t i = 0; i < list.size(); ++i)
                each(list[i], at(path, i));
        };
    }
    auto numberList() {
        return arrayOf([this](const json& value, const std::string& path) { number(value, path); });
    }
    auto indices(const char* collection) { return arrayOf(indexInto(collection)); }
    auto string() {
        return [this](const json& value, const std::string& path) {
            if (!value.is_string())
                fail(path, fmt::format("must be a string, is {}", jsonTypeName(value)));
        };
    }
    auto oneOf(std::initializer_list<const char*> allowed) {
        const std::vector<std::string> values(allowed.begin(), allowed.end());
        return [this, values](const json& value, const std::string& path) {
            string()(value, path);
            for (const std::string& a : values)
                if (value == a) return;
            fail(path, fmt::format("'{}' is not one of the values glTF allows",
                                   value.get<std::string>()));
        };
    }
    auto boolean() {
        return [this](const json& value, const std::string& path) {
            if (!value.is_boolean())
                fail(path, fmt::format("must be a boolean, is {}", jsonTypeName(value)));
        };
    }
    auto objectValue() {
        return [this](const json& value, const std::string& path) { object(value, path); };
    }
    // Cosmetic: a name of the wrong type is reported and ignored.
    void cosmetic(const json& owner, const std::string& path) {
        if (const json* value = member(owner, "name"); value && !value->is_string())
            warn(at(path, "name"),
                 fmt::format("must be a string, is {}; ignored", jsonTypeName(*value)));
    }
    void common(const json& owner, const std::string& path) {
        cosmetic(owner, path);
        optional(owner, "extensions", path, objectValue());
    }
    auto textureInfo() {
        return [this](const json& value, const std::string& path) {
            const json& info = object(value, path);
            required(info, "index", path, indexInto("textures"));
            optional(info, "texCoord", path, integerIn(0, 1 << 30));
            optional(info, "scale", path,
                     [this](const json& v, const std::string& p) { number(v, p); });
            optional(info, "strength", path, numberIn(0.0, 1.0));
            optional(info, "extensions", path, objectValue());
        };
    }

    void asset();
    void extensions();
    void elementCount();
    void scenesAndNodes();
    void meshes();
    void materials();
    void texturesImagesSamplers();
    void accessors();
    void buffersAndViews();
    void cameras();
    void lights();
    void skinsAndAnimations();

    const json& root_;
    std::string file_;
    std::vector<std::string>& warnings_;
};

void Schema::asset() {
    const json* asset = member(root_, "asset");
    if (!asset) {
        // glTF 1.0 has no required asset.version and names its shaders at the top level.
        if (member(root_, "techniques") || member(root_, "programs") || member(root_, "shaders"))
            fail("/asset", "missing, and the file looks like glTF 1.0: shadelab reads glTF 2.0");
        fail("",
             "'asset' is required (a glTF 2.0 file starts with \"asset\": {\"version\": \"2.0\"})");
    }
    object(*asset, "/asset");
    // Early glTF 1.0 exporters (collada2gltf, e.g. CesiumMilkTruck in Debian's assimp test
    // models) wrote the version as a number; a file from before 2.0 is named as such, not
    // reported as a type error.
    if (const json* version = member(*asset, "version");
        version && version->is_number() && *version < 2)
        fail("/asset/version",
             fmt::format("glTF {} (written as a number, as glTF 1.0 exporters did): shadelab "
                         "reads glTF 2.0",
                         version->dump()));
    required(*asset, "version", "/asset", string());
    const std::string version = (*asset)["version"].get<std::string>();
    if (!version.starts_with("2."))
        fail("/asset/version", fmt::format("glTF {}: shadelab reads glTF 2.0", version));
    optional(*asset, "minVersion", "/asset", string());
}

// Each element of glTF's arrays becomes an object of tinygltf's before shadelab builds anything
// (a material about 2.3 KB, a camera 1.6 KB, a node 0.5 KB, measured with 1,000,000 of each),
// so a file of a few bytes an element could ask for gigabytes: their number is checked first,
// and docs/hostile.md's memory bound has a term for it.
void Schema::elementCount() {
    std::size_t total = 0;
    for (const char* name :
         {"accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials",
          "meshes", "nodes", "samplers", "scenes", "skins", "textures"})
        total += countOf(name);
    if (const json* extensions = member(root_, "extensions"); extensions && extensions->is_object())
        if (const json* lights = member(*extensions, "KHR_lights_punctual");
            lights && lights->is_object())
            if (const json* list = member(*lights, "lights"); list && list->is_array())
                total += list->size();
    if (total > kMaxGltfElements)
        fail("", fmt::format("its arrays hold {} elements (nodes, meshes, accessors, materials, "
                             "...), more than the {} "
                             "shadelab reads",
                             total, kMaxGltfElements));
}

void Schema::extensions() {
    std::set<std::string> used;
    optional(root_, "extensionsUsed", "", arrayOf([&](const json& value, const std::string& path) {
                 string()(value, path);
                 used.insert(value.get<std::string>());
             }));
    optional(root_, "extensionsRequired", "",
             arrayOf([&](const json& value, const std::string& path) {
                 string()(value, path);
                 const std::string name = value.get<std::string>();
                 if (!isSupportedExtension(name))
                     throw Error("{}: requires extension {}, which shadelab does not support",
                                 file_, name);
                 if (!used.count(name))
                     fail(path, fmt::format("{} is required but not in extensionsUsed", name));
             }));
    optional(root_, "extensions", "", objectValue());
}

void Schema::scenesAndNodes() {
    optional(root_, "scene", "", indexInto("scenes"));
    topLevel("scenes", [&](const json& scene, const std::string& path) {
        common(scene, path);
        optional(scene, "nodes", path, indices("nodes"));
    });
    topLevel("nodes", [&](const json& node, const std::string& path) {
        common(node, path);
        optional(node, "camera", path, indexInto("cameras"));
        optional(node, "mesh", path, indexInto("meshes"));
        optional(node, "skin", path, indexInto("skins"));
        optional(node, "children", path, indices("nodes"));
        optional(node, "matrix", path, numbers(16));
        optional(node, "translation", path, numbers(3));
        optional(node, "rotation", path, numbers(4));
        optional(node, "scale", path, numbers(3));
        optional(node, "weights", path, numberList());
        if (member(node, "matrix") &&
            (member(node, "translation") || member(node, "rotation") || member(node, "scale")))
            fail(path, "has both 'matrix' and translation, rotation or scale (glTF allows one or "
                       "the other)");
        if (const json* ext = member(node, "extensions"); ext && ext->is_object())
            optional(
                *ext, "KHR_lights_punctual", at(path, "extensions"),
                [&](const json& value, const std::string& p) {
                    required(
                        object(value, p), "light", p,
                        [&](const json& light, const std::string& lp) {
                            const long long index = integer(light, lp);
                            std::size_t count = 0;
                            if (const json* e = member(root_, "extensions"); e && e->is_object())
                                if (const json* k = member(*e, "KHR_lights_punctual");
                                    k && k->is_object())
                                    if (const json* l = member(*k, "lights"); l && l->is_array())
                                        count = l->size();
                            if (index < 0 || static_cast<std::size_t>(index) >= count)
                                fail(
                                    lp,
                                    fmt::format(
                                        "{} is not an index into KHR_lights_punctual's lights ({})",
                                        index, count));
                        });
                });
    });
}

void Schema::meshes() {
    topLevel("meshes", [&](const json& mesh, const std::string& path) {
        common(mesh, path);
        required(mesh, "primitives", path, [&](const json& list, const std::string& p) {
            objects(list, p, [&](const json& primitive, const std::string& pp) {
                optional(primitive, "extensions", pp, objectValue());
                required(primitive, "attributes", pp,
                         [&](const json& attributes, const std::string& ap) {
                             for (const auto& [key, value] : object(attributes, ap).items())
                                 indexInto("accessors")(value, at(ap, key));
                         });
                optional(primitive, "indices", pp, indexInto("accessors"));
                optional(primitive, "material", pp, indexInto("materials"));
                optional(primitive, "mode", pp, integerIn(0, 6));
                optional(primitive, "targets", pp, [&](const json& targets, const std::string& tp) {
                    objects(targets, tp, [&](const json& target, const std::string& t) {
                        for (const auto& [key, value] : target.items())
                            indexInto("accessors")(value, at(t, key));
                    });
                });
            });
            if (list.empty()) fail(p, "must hold at least one primitive");
        });
        optional(mesh, "weights", path, numberList());
    });
}

void Schema::materials() {
    topLevel("materials", [&](const json& material, const std::string& path) {
        common(material, path);
        optional(
            material, "pbrMetallicRoughness", path, [&](const json& value, const std::string& p) {
                const json& pbr = object(value, p);
                optional(pbr, "baseColorFactor", p, [&](const json& factor, const std::string& fp) {
                    numbers(4)(factor, fp);
                    for (std::size_t i = 0; i < 4; ++i)
                        numberIn(0.0, 1.0)(factor[i], at(fp, i));
                });
                optional(pbr, "baseColorTexture", p, textureInfo());
                optional(pbr, "metallicFactor", p, numberIn(0.0, 1.0));
                optional(pbr, "roughnessFactor", p, numberIn(0.0, 1.0));
                optional(pbr, "metallicRoughnessTexture", p, textureInfo());
                optional(pbr, "extensions", p, objectValue());
            });
        optional(material, "normalTexture", path, textureInfo());
        optional(material, "occlusionTexture", path, textureInfo());
        optional(material, "emissiveTexture", path, textureInfo());
        optional(material, "emissiveFactor", path, [&](const json& factor, const std::string& fp) {
            numbers(3)(factor, fp);
            for (std::size_t i = 0; i < 3; ++i)
                numberIn(0.0, 1.0)(factor[i], at(fp, i));
        });
        optional(material, "alphaMode", path, oneOf({"OPAQUE", "MASK", "BLEND"}));
        optional(material, "alphaCutoff", path, numberIn(0.0, HUGE_VAL));
        optional(material, "doubleSided", path, boolean());
    });
}

void Schema::texturesImagesSamplers() {
    topLevel("textures", [&](const json& texture, const std::string& path) {
        common(texture, path);
        optional(texture, "sampler", path, indexInto("samplers"));
        optional(texture, "source", path, indexInto("images"));
    });
    topLevel("images", [&](const json& image, const std::string& path) {
        common(image, path);
        optional(image, "uri", path, string());
        optional(image, "mimeType", path, oneOf({"image/jpeg", "image/png"}));
        optional(image, "bufferView", path, indexInto("bufferViews"));
        const bool uri = member(image, "uri"), view = member(image, "bufferView");
        if (uri == view) fail(path, "must have exactly one of 'uri' and 'bufferView'");
        if (view && !member(image, "mimeType"))
            fail(path, "an image in a buffer view needs 'mimeType'");
    });
    topLevel("samplers", [&](const json& sampler, const std::string& path) {
        common(sampler, path);
        optional(sampler, "magFilter", path, integerOneOf({9728, 9729}));
        optional(sampler, "minFilter", path, integerOneOf({9728, 9729, 9984, 9985, 9986, 9987}));
        optional(sampler, "wrapS", path, integerOneOf({33071, 33648, 10497}));
        optional(sampler, "wrapT", path, integerOneOf({33071, 33648, 10497}));
    });
}

void Schema::accessors() {
    const auto componentType = integerOneOf({5120, 5121, 5122, 5123, 5125, 5126});
    topLevel("accessors", [&](const json& accessor, const std::string& path) {
        common(accessor, path);
        optional(accessor, "bufferView", path, indexInto("bufferViews"));
        optional(accessor, "byteOffset", path, integerIn(0, 1ll << 53));
        required(accessor, "componentType", path, componentType);
        optional(accessor, "normalized", path, boolean());
        required(accessor, "count", path, integerIn(1, 1ll << 53));
        required(accessor, "type", path,
                 oneOf({"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"}));
        for (const char* bound : {"min", "max"})
            optional(accessor, bound, path, numberList());
        optional(accessor, "sparse", path, [&](const json& value, const std::string& p) {
            const json& sparse = object(value, p);
            required(sparse, "count", p, integerIn(1, 1ll << 53));
            required(sparse, "indices", p, [&](const json& v, const std::string& ip) {
                required(object(v, ip), "bufferView", ip, indexInto("bufferViews"));
                optional(v, "byteOffset", ip, integerIn(0, 1ll << 53));
                required(v, "componentType", ip, integerOneOf({5121, 5123, 5125}));
            });
            required(sparse, "values", p, [&](const json& v, const std::string& vp) {
                required(object(v, vp), "bufferView", vp, indexInto("bufferViews"));
                optional(v, "byteOffset", vp, integerIn(0, 1ll << 53));
            });
        });
    });
}

void Schema::buffersAndViews() {
    topLevel("buffers", [&](const json& buffer, const std::string& path) {
        common(buffer, path);
        optional(buffer, "uri", path, string());
        required(buffer, "byteLength", path, integerIn(1, 1ll << 53));
    });
    topLevel("bufferViews", [&](const json& view, const std::string& path) {
        common(view, path);
        required(view, "buffer", path, indexInto("buffers"));
        optional(view, "byteOffset", path, integerIn(0, 1ll << 53));
        required(view, "byteLength", path, integerIn(1, 1ll << 53));
        optional(view, "byteStride", path, [&](const json& value, const std::string& p) {
            const long long stride = integer(value, p);
            if (stride < 4 || stride > 252 || stride % 4)
                fail(p, fmt::format("{} is not a multiple of 4 in 4..252", stride));
        });
        optional(view, "target", path, integerOneOf({34962, 34963}));
        // The view must lie inside the buffer's declared length.
        const json& buffer = root_["buffers"][view["buffer"].get<std::size_t>()];
        const auto offset = member(view, "byteOffset") ? view["byteOffset"].get<double>() : 0.0;
        const auto length = view["byteLength"].get<double>();
        const auto bufferLength = buffer.is_object() && member(buffer, "byteLength")
                                      ? buffer["byteLength"].get<double>()
                                      : 0.0;
        if (offset + length > bufferLength)
            fail(path,
                 fmt::format("bytes {}..{} run past the end of buffer {} ({} bytes)", offset,
                             offset + length, view["buffer"].get<std::size_t>(), bufferLength));
    });
}

void Schema::cameras() {
    topLevel("cameras", [&](const json& camera, const std::string& path) {
        common(camera, path);
        required(camera, "type", path, oneOf({"perspective", "orthographic"}));
        const std::string type = camera["type"].get<std::string>();
        if (type == "perspective") {
            required(camera, "perspective", path, [&](const json& value, const std::string& p) {
                const json& perspective = object(value, p);
                required(perspective, "yfov", p, [&](const json& v, const std::string& vp) {
                    const double yfov = number(v, vp);
                    if (!(yfov > 0.0 && yfov < M_PI))
                        fail(vp, fmt::format("{} is not an angle in (0, pi)", yfov));
                });
                required(perspective, "znear", p, [&](const json& v, const std::string& vp) {
                    if (!(number(v, vp) > 0.0))
                        fail(vp, fmt::format("{} must be greater than 0", v.get<double>()));
                });
                optional(perspective, "zfar", p, [&](const json& v, const std::string& vp) {
                    if (!(number(v, vp) > perspective["znear"].get<double>()))
                        fail(vp, fmt::format("{} must be greater than znear ({})", v.get<double>(),
                                             perspective["znear"].get<double>()));
                });
                optional(perspective, "aspectRatio", p, [&](const json& v, const std::string& vp) {
                    if (!(number(v, vp) > 0.0))
                        fail(vp, fmt::format("{} must be greater than 0", v.get<double>()));
                });
            });
        } else {
            required(camera, "orthographic", path, [&](const json& value, const std::string& p) {
                const json& orthographic = object(value, p);
                for (const char* mag : {"xmag", "ymag"})
                    required(orthographic, mag, p, [&](const json& v, const std::string& vp) {
                        if (number(v, vp) == 0.0) fail(vp, "must not be 0");
                    });
                required(orthographic, "znear", p, [&](const json& v, const std::string& vp) {
                    if (!(number(v, vp) >= 0.0))
                        fail(vp, fmt::format("{} must not be negative", v.get<double>()));
                });
                required(orthographic, "zfar", p, [&](const json& v, const std::string& vp) {
                    if (!(number(v, vp) > orthographic["znear"].get<double>()))
                        fail(vp, fmt::format("{} must be greater than znear ({})", v.get<double>(),
                                             orthographic["znear"].get<double>()));
                });
            });
        }
    });
}

void Schema::lights() {
    const json* ext = member(root_, "extensions");
    if (!ext || !ext->is_object()) return;
    const json* punctual = member(*ext, "KHR_lights_punctual");
    if (!punctual) return;
    const std::string base = "/extensions/KHR_lights_punctual";
    object(*punctual, base);
    optional(*punctual, "lights", base, [&](const json& list, const std::string& lp) {
        objects(list, lp, [&](const json& light, const std::string& path) {
            cosmetic(light, path);
            required(light, "type", path, string());
            optional(light, "color", path, [&](const json& color, const std::string& cp) {
                numbers(3)(color, cp);
                for (std::size_t i = 0; i < 3; ++i)
                    numberIn(0.0, 1.0)(color[i], at(cp, i));
            });
            optional(light, "intensity", path, [&](const json& v, const std::string& p) {
                if (number(v, p) < 0.0)
                    warn(p, fmt::format("{} is negative: the light takes light away",
                                        v.get<double>()));
            });
            optional(light, "range", path, [&](const json& v, const std::string& p) {
                if (!(number(v, p) > 0.0))
                    fail(p, fmt::format("{} must be greater than 0", v.get<double>()));
            });
            const std::string type = light["type"].get<std::string>();
            if (type != "directional" && type != "point" && type != "spot")
                warn(at(path, "type"),
                     fmt::format("'{}' is not a light type glTF knows; drawn as a point light",
                                 type));
            if (type == "spot")
                required(light, "spot", path, [&](const json& value, const std::string& sp) {
                    const json& spot = object(value, sp);
                    double inner = 0.0, outer = M_PI / 4;
                    optional(spot, "innerConeAngle", sp,
                             [&](const json& v, const std::string& p) { inner = number(v, p); });
                    optional(spot, "outerConeAngle", sp,
                             [&](const json& v, const std::string& p) { outer = number(v, p); });
                    if (!(inner >= 0.0 && outer > 0.0 && outer <= M_PI / 2))
                        fail(sp, fmt::format("cone angles {} and {} are outside 0..pi/2", inner,
                                             outer));
                    if (inner >= outer)
                        warn(sp, fmt::format("innerConeAngle {} is not less than outerConeAngle "
                                             "{}: the cone has a hard edge",
                                             inner, outer));
                });
        });
    });
}

// Not drawn (skins are ignored, animations not played) but read by tinygltf, so checked too.
void Schema::skinsAndAnimations() {
    topLevel("skins", [&](const json& skin, const std::string& path) {
        common(skin, path);
        optional(skin, "inverseBindMatrices", path, indexInto("accessors"));
        optional(skin, "skeleton", path, indexInto("nodes"));
        required(skin, "joints", path, indices("nodes"));
    });
    topLevel("animations", [&](const json& animation, const std::string& path) {
        common(animation, path);
        required(animation, "samplers", path, [&](const json& list, const std::string& sp) {
            objects(list, sp, [&](const json& sampler, const std::string& p) {
                required(sampler, "input", p, indexInto("accessors"));
                required(sampler, "output", p, indexInto("accessors"));
                optional(sampler, "interpolation", p, oneOf({"LINEAR", "STEP", "CUBICSPLINE"}));
            });
        });
        const std::size_t samplers = animation["samplers"].size();
        required(animation, "channels", path, [&](const json& list, const std::string& cp) {
            objects(list, cp, [&](const json& channel, const std::string& p) {
                required(channel, "sampler", p, [&](const json& v, const std::string& vp) {
                    const long long index = integer(v, vp);
                    if (index < 0 || static_cast<std::size_t>(index) >= samplers)
                        fail(vp,
                             fmt::format("{} is not an index into this animation's samplers ({})",
                                         index, samplers));
                });
                required(channel, "target", p, [&](const json& v, const std::string& tp) {
                    const json& target = object(v, tp);
                    optional(target, "node", tp, indexInto("nodes"));
                    required(target, "path", tp,
                             oneOf({"translation", "rotation", "scale", "weights"}));
                });
            });
        });
    });
}

void Schema::check() {
    object(root_, "");
    extensions(); // first: a file that requires what shadelab lacks is refused for that reason
    asset();
    elementCount();
    buffersAndViews();
    accessors();
    texturesImagesSamplers();
    materials();
    meshes();
    cameras();
    lights();
    scenesAndNodes();
    skinsAndAnimations();
}

} // namespace

bool isSupportedExtension(const std::string& name) { return kSupportedExtensions.count(name) > 0; }

void checkGltfSchema(const nlohmann::json& document, const std::string& file,
                     std::vector<std::string>& warnings) {
    Schema(document, file, warnings).check();
}

} // namespace shadelab
