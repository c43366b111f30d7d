#pragma once
// FBM models on disk: `model.json` (schema "fbm-model", version kFbmModelSchemaVersion, laid
// out in README.md), the DOT tree, and labelled matrices as CSV.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "fbm/core/fbm_model.h"

namespace fbm {

nlohmann::json ModelToJson(const FbmModel& model);
// Throws fbm::Error naming `name` when the JSON is not an fbm model of a known schema version.
FbmModel ModelFromJson(const nlohmann::json& json, const std::string& name);

void WriteModelJson(const FbmModel& model, const std::string& path);
// The text of a model.json; fbm::Error naming `name` for anything that is not a valid model.
FbmModel ParseModelJson(std::string_view text, const std::string& name);
FbmModel ReadModelJson(const std::string& path);

// One node per group labelled with its markers, edges parent -> child labelled with the
// child's votes for the parent.
std::string ModelToDot(const FbmModel& model);

// M x M matrix with the labels as first row and first column; NaN as an empty cell.
std::string EncodeLabelledMatrixCsv(const std::vector<std::string>& labels, const Eigen::MatrixXd& matrix);

}  // namespace fbm
