#pragma once
// Classification of a sensed profile against force-deformation templates (compression tests).
#include <cstddef>
#include <string>
#include <vector>

#include "spg/core/sensing.hpp"

namespace spg {

struct TemplatePoint {
  double deformation_mm = 0.0;
  double force_n = 0.0;
};

struct StiffnessTemplate {
  std::string label;
  std::vector<TemplatePoint> points;  ///< sorted by deformation
};

struct RankEntry {
  std::string label;
  double score = 0.0;     ///< 0..1, higher is better
  double distance = 0.0;  ///< the documented distance (docs/classification.md)
};

struct Classification {
  std::string label;  ///< best match, empty when no template overlaps
  double score = 0.0;
  double margin = 0.0;             ///< score of first minus score of second
  std::vector<RankEntry> ranking;  ///< best first
};

Classification classify(const StiffnessProfile& profile,
                        const std::vector<StiffnessTemplate>& templates);

/// Most templates (columns) one compression table may carry ("TOO_MANY_TEMPLATES" beyond).
inline constexpr std::size_t kMaxTemplatesPerTable = 100;

/// Parses `delta_o_mm,<label>_n,...` ('#' comments). Throws InvalidArgument.
std::vector<StiffnessTemplate> parse_compression_csv(const std::string& text);

}  // namespace spg
