#pragma once
// (Internal: the library's readers and the viewer's scene reader share it.)
// Integer fields of the JSON an input file holds. nlohmann's get<int>() of a float converts it
// with a cast, which is undefined behaviour when the float lies beyond int's range (the fuzzer
// found `"version": 1e300` in a scene), so every integer a reader takes from outside bytes comes
// through here: a JSON integer within the range the field allows, else one InputError naming the
// file and the field.
#include "apathy/error.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace apathy {

inline long long json_integer(const nlohmann::json& j, const std::string& source, const std::string& field,
                              long long lowest = std::numeric_limits<int>::min(), long long highest = std::numeric_limits<int>::max()) {
    if (!j.is_number_integer()) throw InputError(source, field + " is not an integer");
    // An unsigned beyond long long's range would wrap in get<long long>(); it is out of range anyway.
    const bool in_range = j.is_number_unsigned() ? highest >= 0 && j.get<std::uint64_t>() <= static_cast<std::uint64_t>(highest) &&
                                                       (lowest <= 0 || j.get<std::uint64_t>() >= static_cast<std::uint64_t>(lowest))
                                                 : j.get<long long>() >= lowest && j.get<long long>() <= highest;
    if (!in_range)
        throw InputError(source, field + " is " + j.dump() + ", outside " + std::to_string(lowest) + ".." + std::to_string(highest));
    return j.get<long long>();
}

/// `object[key]` as an integer, or `fallback` when the object has no such key.
inline long long json_integer_or(const nlohmann::json& object, const std::string& key, long long fallback, const std::string& source,
                                 long long lowest = std::numeric_limits<int>::min(), long long highest = std::numeric_limits<int>::max()) {
    return object.contains(key) ? json_integer(object.at(key), source, key, lowest, highest) : fallback;
}

/// A JSON array of integers, each within [lowest, highest].
inline std::vector<int> json_int_vector(const nlohmann::json& j, const std::string& source, const std::string& field,
                                        int lowest = std::numeric_limits<int>::min(), int highest = std::numeric_limits<int>::max()) {
    if (!j.is_array()) throw InputError(source, field + " is not a list");
    std::vector<int> values;
    values.reserve(j.size());
    for (const nlohmann::json& v : j) values.push_back(static_cast<int>(json_integer(v, source, field, lowest, highest)));
    return values;
}

}  // namespace apathy
