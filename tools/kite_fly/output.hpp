// Files of a kite-fly run directory: timeseries.csv (one row per cycle), summary.json,
// snapshots.json (Fig. 5/6), paths.csv (every reference path and when it came into force,
// Fig. 7), identifications.csv (every identification attempt, Fig. 8).
#pragma once

#include "flight.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace kite::fly {

nlohmann::json summary_json(const Summary& s);
// Writes every file; "" or the error.
std::string write_outputs(const Flight& f, const config::SystemConfig& c, Ablation a,
                          const std::string& dir);
std::string write_text(const std::string& path, const std::string& text);
// The ablation table (markdown).
std::string ablation_table(const std::vector<std::pair<Ablation, Summary>>& rows,
                           const std::string& scenario);

}  // namespace kite::fly
