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
  /// RMS force difference over the common range (N): symmetric, the same scale for every
  /// template (infinity without overlap).
  double rms_force_n = 0.0;
  /// Posterior probability of this template given the profile's step intervals, uniform prior
  /// over the templates (docs/classification.md, "Probabilities"); NaN when the profile carries
  /// no usable interval.
  double probability = kNaN;
};

struct Classification {
  std::string label;  ///< best match, empty when no template overlaps
  double score = 0.0;
  double margin = 0.0;  ///< score of first minus score of second
  /// Probability of the best match (NaN: the profile has no intervals); 1 / templates means
  /// "can't tell".
  double probability = kNaN;
  /// Accepted steps the probabilities rest on (inside every overlapping template's range).
  int probability_steps = 0;
  std::vector<RankEntry> ranking;  ///< best first (most probable; by score without intervals)
};

Classification classify(const StiffnessProfile& profile,
                        const std::vector<StiffnessTemplate>& templates);

/// Most templates (columns) one compression table may carry ("TOO_MANY_TEMPLATES" beyond).
inline constexpr std::size_t kMaxTemplatesPerTable = 100;

/// Parses `delta_o_mm,<label>_n,...` ('#' comments). Throws InvalidArgument.
std::vector<StiffnessTemplate> parse_compression_csv(const std::string& text);

}  // namespace spg
