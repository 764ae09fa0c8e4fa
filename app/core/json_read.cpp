#include "core/json_read.h"

#include <cmath>

#include "core/error.h"
#include "core/text.h"

namespace shadelab {
using nlohmann::json;

namespace {

std::string keyed(const std::string& where, const char* key) {
    return fmt::format("{}: \"{}\"", where, key);
}

} // namespace

std::size_t jsonNestingDepth(std::string_view text) {
    std::size_t depth = 0, deepest = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char ch = text[i];
        if (inString) {
            if (ch == '\\')
                ++i; // the escaped character, whatever it is
            else if (ch == '"')
                inString = false;
            continue;
        }
        if (ch == '"')
            inString = true;
        else if (ch == '[' || ch == '{')
            deepest = std::max(deepest, ++depth);
        else if ((ch == ']' || ch == '}') && depth > 0)
            --depth;
    }
    return deepest;
}

json parseStrangerJson(std::string_view text, std::size_t maxDepth, const std::string& what) {
    if (const std::size_t depth = jsonNestingDepth(text); depth > maxDepth)
        throw Error("{}: its JSON nests {} levels deep, more than the {} shadelab reads", what,
                    depth, maxDepth);
    try {
        return json::parse(text.begin(), text.end());
    } catch (const json::exception&
                 e) { // parse_error, and out_of_range for a number past a double (1e999)
        // "[json.exception.parse_error.101] parse error at ...": the words only
        std::string why = e.what();
        if (const auto end = why.find("] ");
            why.starts_with("[json.exception") && end != std::string::npos)
            why.erase(0, end + 2);
        throw Error("{}: not JSON ({})", what, excerpt(why, 160));
    }
}

const json& jsonMember(const json& object, const char* key, const std::string& where) {
    if (!object.is_object()) throw Error("{}: is {}, not an object", where, jsonTypeName(object));
    const auto it = object.find(key);
    if (it == object.end()) throw Error("{}: no \"{}\"", where, key);
    return *it;
}

std::string jsonStringValue(const json& value, const std::string& where, std::size_t maxBytes) {
    if (!value.is_string()) throw Error("{}: is {}, not a string", where, jsonTypeName(value));
    const std::string& text = value.get_ref<const std::string&>();
    if (text.size() > maxBytes)
        throw Error("{}: a string of {} bytes, more than {}", where, text.size(), maxBytes);
    return text;
}

std::int64_t jsonIntegerValue(const json& value, const std::string& where, std::int64_t minimum,
                              std::int64_t maximum) {
    std::int64_t number = 0;
    if (value.is_number_unsigned()) {
        const auto u = value.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(maximum))
            throw Error("{}: {} is more than {}", where, u, maximum);
        number = static_cast<std::int64_t>(u);
    } else if (value.is_number_integer()) {
        number = value.get<std::int64_t>();
    } else {
        throw Error("{}: is {}, not a whole number", where, jsonTypeName(value));
    }
    if (number < minimum || number > maximum)
        throw Error("{}: {} is not a whole number from {} to {}", where, number, minimum, maximum);
    return number;
}

std::string jsonString(const json& object, const char* key, const std::string& where,
                       std::size_t maxBytes) {
    return jsonStringValue(jsonMember(object, key, where), keyed(where, key), maxBytes);
}

std::int64_t jsonInteger(const json& object, const char* key, const std::string& where,
                         std::int64_t minimum, std::int64_t maximum) {
    return jsonIntegerValue(jsonMember(object, key, where), keyed(where, key), minimum, maximum);
}

double jsonNumber(const json& object, const char* key, const std::string& where, double minimum,
                  double maximum) {
    const json& value = jsonMember(object, key, where);
    if (!value.is_number())
        throw Error("{}: is {}, not a number", keyed(where, key), jsonTypeName(value));
    const double number = value.get<double>();
    if (!(number >= minimum && number <= maximum))
        throw Error("{}: {} is not a number from {} to {}", keyed(where, key), number, minimum,
                    maximum);
    return number;
}

bool jsonBool(const json& object, const char* key, const std::string& where) {
    const json& value = jsonMember(object, key, where);
    if (!value.is_boolean())
        throw Error("{}: is {}, not true or false", keyed(where, key), jsonTypeName(value));
    return value.get<bool>();
}

const json& jsonArray(const json& object, const char* key, const std::string& where,
                      std::size_t maxElements) {
    const json& value = jsonMember(object, key, where);
    if (!value.is_array())
        throw Error("{}: is {}, not an array", keyed(where, key), jsonTypeName(value));
    if (value.size() > maxElements)
        throw Error("{}: {} elements, more than {}", keyed(where, key), value.size(), maxElements);
    return value;
}

const json& jsonObject(const json& object, const char* key, const std::string& where) {
    const json& value = jsonMember(object, key, where);
    if (!value.is_object())
        throw Error("{}: is {}, not an object", keyed(where, key), jsonTypeName(value));
    return value;
}

const char* jsonTypeName(const json& value) {
    switch (value.type()) {
    case json::value_t::null:
        return "null";
    case json::value_t::object:
        return "an object";
    case json::value_t::array:
        return "an array";
    case json::value_t::string:
        return "a string";
    case json::value_t::boolean:
        return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
        return "an integer";
    case json::value_t::number_float:
        return "a number";
    default:
        return "a value";
    }
}

} // namespace shadelab
