#pragma once
// (Internal: the library and its programs share it; nlohmann stays out of the installed headers.)
// A star reading as the JSON that `apathy fit`, `apathy fit-landmarks` and the viewer's exports
// write: the emotion and strength, how clearly the face reads, and the two nearest lines.
#include "apathy/star.hpp"

#include <nlohmann/json.hpp>

namespace apathy {

/// Adds "emotion", "strength" (null without a star), "reading" (describe_reading), "clarity",
/// "off_star", "levels_from_apathy" and "nearest_lines" to `j`; a reading that did not measure how
/// far off the star the face is (read_star's) has clarity "not measured" and off_star null.
inline void add_reading_json(nlohmann::json& j, const StarReading& r) {
    if (r.line < 0) {
        j["emotion"] = nullptr;
        j["strength"] = nullptr;
        return;
    }
    j["emotion"] = r.emotion;
    j["strength"] = r.strength;
    j["reading"] = describe_reading(r);
    if (!r.off_star_measured) {  // the nearest half-line in coordinates: how far off the star was not measured
        j["clarity"] = "not measured";
        j["off_star"] = nullptr;
        j["nearest_lines"] = nlohmann::json::array({{{"emotion", r.emotion}, {"strength", r.strength}, {"off_star", nullptr}}});
        return;
    }
    j["clarity"] = clarity_name(r.clarity);
    j["off_star"] = r.off_star;
    j["levels_from_apathy"] = r.levels_from_apathy;
    j["nearest_lines"] = nlohmann::json::array();
    j["nearest_lines"].push_back({{"emotion", r.emotion}, {"strength", r.strength}, {"off_star", r.off_star}});
    if (r.second_line >= 0) {
        j["nearest_lines"].push_back({{"emotion", r.second_emotion}, {"strength", r.second_strength}, {"off_star", r.second_off_star}});
        j["off_plane_of_both"] = r.pair_off_star;
    }
}

}  // namespace apathy
