#pragma once
// Reading JSON a stranger wrote (a shard's run.json and report.json, a bench.json): the text's
// nesting bounded before anything is built from it, and every value taken with its type and
// range checked, so that a wrong type or a huge count is one line naming the file and the key,
// never a library's "type_error.302" or a vector sized by a number in the file.
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace shadelab {

// The deepest nesting of arrays and objects in a JSON text, found in one pass (strings
// skipped, escapes included): what a depth limit needs, at a cost linear in the text whatever
// its shape.
std::size_t jsonNestingDepth(std::string_view text);

// The document of `text`, refused with Error "WHAT: ..." when it is not JSON or nests deeper
// than `maxDepth` (checked before parsing: nlohmann's parser keeps its own stack, but dumping,
// comparing and destroying a value recurse per level).
nlohmann::json parseStrangerJson(std::string_view text, std::size_t maxDepth,
                                 const std::string& what);

// What a value is, as a message says it: "an object", "an array", "a string", "a boolean",
// "null", "an integer", "a number" ("a value" for the kinds no text parses to).
const char* jsonTypeName(const nlohmann::json& value);

// `object[key]`, checked; `where` names the object ("run.json", "shards[2]") in the message
// "WHERE: \"key\" ...". The optional forms return `fallback` where the key is absent.
const nlohmann::json& jsonMember(const nlohmann::json& object, const char* key,
                                 const std::string& where);
std::string jsonString(const nlohmann::json& object, const char* key, const std::string& where,
                       std::size_t maxBytes = 1u << 20);
std::int64_t jsonInteger(const nlohmann::json& object, const char* key, const std::string& where,
                         std::int64_t minimum, std::int64_t maximum);
double jsonNumber(const nlohmann::json& object, const char* key, const std::string& where,
                  double minimum, double maximum);
bool jsonBool(const nlohmann::json& object, const char* key, const std::string& where);
const nlohmann::json& jsonArray(const nlohmann::json& object, const char* key,
                                const std::string& where, std::size_t maxElements);
const nlohmann::json& jsonObject(const nlohmann::json& object, const char* key,
                                 const std::string& where);

// The same checks on a value itself (an element of an array): `where` names it ("indices[3]").
std::string jsonStringValue(const nlohmann::json& value, const std::string& where,
                            std::size_t maxBytes = 1u << 20);
std::int64_t jsonIntegerValue(const nlohmann::json& value, const std::string& where,
                              std::int64_t minimum, std::int64_t maximum);

} // namespace shadelab
