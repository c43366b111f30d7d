#pragma once
// A marker-set convention as data: which body segment a marker label names, and the segment
// tree, so that recordings labelled by a known convention (Plug-in-Gait, ...) can be scored like
// synthetic captures. Schema "fbm-label-map", version 1 (README):
//
//   {"schema": "fbm-label-map", "schema_version": 1, "name": "...", "source": "...",
//    "segments": [{"name": "head", "parent": null}, {"name": "thorax", "parent": "head"}, ...],
//    "rules": [{"match": "^(L|R)?(FHD|BHD)$", "segment": "head"},
//              {"match": "^L(SHO|UPA|ELB)$", "segment": "Lupperarm"}, ...]}
//
// The tree is rooted as FBM roots it (one segment without a parent). A label is matched after
// its "Subject:" prefix is removed; the first rule whose ECMAScript regular expression matches
// the whole label wins; a label no rule matches lies on no segment (left out of scores, counted).
// A rule's "segment" may be "$1": the segment named by the expression's first capture group.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fbm/core/reference_structure.h"

namespace fbm {

// Throws fbm::Error naming `name` for a malformed map (unknown parent, no or two roots, a bad
// regular expression, a rule naming an unknown segment).
ReferenceStructure ReferenceFromLabelMap(const nlohmann::json& map, const std::vector<std::string>& labels,
                                         const std::string& name);
bool IsLabelMap(const nlohmann::json& json);

}  // namespace fbm
