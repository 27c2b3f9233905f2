// Classification of a sensed force-deformation curve against templates (docs/classification.md).
#include "spg/core/classify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "spg/core/error.hpp"
#include "text_util.hpp"

namespace spg {
namespace {

constexpr int kGridPoints = 101;                 // samples of the common range
constexpr double kMinOverlapMm = 0.2;            // less common range than this: no comparison
constexpr std::size_t kMaxTemplateRows = 10000;  // limits of the table (docs/classification.md)

struct Curve {
  std::vector<double> x, y;
};

/// Strictly increasing x (points sharing a deformation are averaged).
Curve make_curve(std::vector<std::pair<double, double>> pts) {
  std::stable_sort(pts.begin(), pts.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  Curve c;
  for (std::size_t i = 0; i < pts.size();) {
    std::size_t j = i;
    double sum = 0.0;
    while (j < pts.size() && pts[j].first == pts[i].first) {
      sum += pts[j++].second;
    }
    c.x.push_back(pts[i].first);
    c.y.push_back(sum / static_cast<double>(j - i));
    i = j;
  }
  return c;
}

double interp(const Curve& c, double x) {
  std::size_t i =
      static_cast<std::size_t>(std::upper_bound(c.x.begin(), c.x.end(), x) - c.x.begin());
  i = std::clamp<std::size_t>(i, 1, c.x.size() - 1) - 1;
  const double t = (x - c.x[i]) / (c.x[i + 1] - c.x[i]);
  return c.y[i] + t * (c.y[i + 1] - c.y[i]);
}

/// The force difference over the common range: RMS in N and relative to the sensed curve's RMS
/// force on that range (both infinity without enough overlap).
struct Distance {
  double rms_n = std::numeric_limits<double>::infinity();
  double relative = std::numeric_limits<double>::infinity();
};

Distance distance(const Curve& sensed, const Curve& tmpl) {
  const double lo = std::max(sensed.x.front(), tmpl.x.front());
  const double hi = std::min(sensed.x.back(), tmpl.x.back());
  Distance out;
  if (!(hi - lo >= kMinOverlapMm)) {
    return out;
  }
  double diff2 = 0.0, ref2 = 0.0;
  for (int i = 0; i < kGridPoints; ++i) {
    const double x = lo + (hi - lo) * i / (kGridPoints - 1);
    const double fs = interp(sensed, x);
    const double d = fs - interp(tmpl, x);
    diff2 += d * d;
    ref2 += fs * fs;
  }
  out.rms_n = std::sqrt(diff2 / kGridPoints);
  if (ref2 > 0.0) {
    out.relative = std::sqrt(diff2 / ref2);
  }
  return out;
}

/// An accepted step with its 1-sigma against a template's force at the same deformation.
struct Observation {
  double deformation_mm = 0.0;
  double force_n = 0.0;
  double sigma_n = 0.0;
};

/// The accepted steps with a usable interval: the force's own, plus the deformation's through
/// the profile's slope there (a deformation error moves the point along the curve, and the
/// template's force there by about that slope). Template-independent, so it favours no template.
std::vector<Observation> observations(const StiffnessProfile& profile) {
  std::vector<Observation> out;
  for (const auto& s : profile.steps) {
    if (!s.accepted || !std::isfinite(s.deformation_mm) || !std::isfinite(s.force_n)) {
      continue;
    }
    const double sf = s.force_ci95_n / 1.96;
    double k = std::isfinite(s.smoothed_stiffness_n_per_mm) ? s.smoothed_stiffness_n_per_mm
                                                            : s.stiffness_n_per_mm;
    if (!std::isfinite(k)) {
      k = 0.0;
    }
    const double sd = std::isfinite(s.deformation_ci95_mm) ? s.deformation_ci95_mm / 1.96 : 0.0;
    const double sigma = std::sqrt(sf * sf + k * k * sd * sd);
    if (std::isfinite(sigma) && sigma > 0.0) {
      out.push_back({s.deformation_mm, s.force_n, sigma});
    }
  }
  return out;
}

/// Posterior probabilities (uniform prior) from the Gaussian likelihood of the observations
/// inside every overlapping template's range; false when no observation is usable.
bool set_probabilities(const std::vector<Observation>& obs, const std::vector<Curve>& curves,
                       std::vector<RankEntry>& entries, std::vector<double>& loglik, int& used) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < curves.size(); ++t) {
    if (std::isfinite(entries[t].rms_force_n)) {
      lo = std::max(lo, curves[t].x.front());
      hi = std::min(hi, curves[t].x.back());
    }
  }
  std::vector<const Observation*> in;
  for (const auto& o : obs) {
    if (o.deformation_mm >= lo && o.deformation_mm <= hi) {
      in.push_back(&o);
    }
  }
  used = static_cast<int>(in.size());
  if (in.empty()) {
    return false;
  }
  loglik.assign(curves.size(), -std::numeric_limits<double>::infinity());
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < curves.size(); ++t) {
    if (!std::isfinite(entries[t].rms_force_n)) {
      continue;
    }
    double chi2 = 0.0;
    for (const Observation* o : in) {
      const double z = (o->force_n - interp(curves[t], o->deformation_mm)) / o->sigma_n;
      chi2 += z * z;
    }
    loglik[t] = -0.5 * chi2;
    best = std::max(best, loglik[t]);
  }
  double sum = 0.0;
  for (double l : loglik) {
    sum += std::isfinite(l) ? std::exp(l - best) : 0.0;
  }
  for (std::size_t t = 0; t < curves.size(); ++t) {
    entries[t].probability = std::isfinite(loglik[t]) ? std::exp(loglik[t] - best) / sum : 0.0;
  }
  return true;
}

}  // namespace

Classification classify(const StiffnessProfile& profile,
                        const std::vector<StiffnessTemplate>& templates) {
  if (templates.empty()) {
    throw InvalidArgument("NO_TEMPLATES", "no templates to classify against");
  }
  std::vector<std::pair<double, double>> sp;
  for (const auto& c : profile.curve) {
    if (!std::isfinite(c.deformation_mm) || !std::isfinite(c.force_n)) {
      throw InvalidArgument("NON_FINITE", "the profile curve has a non-finite point");
    }
    sp.emplace_back(c.deformation_mm, c.force_n);
  }
  const Curve sensed = make_curve(sp);
  if (sensed.x.size() < 2) {
    throw FailedPrecondition("PROFILE_UNUSABLE",
                             "the profile curve needs at least two distinct deformations");
  }
  std::set<std::string> labels;
  std::vector<RankEntry> entries;
  std::vector<Curve> curves;
  for (const auto& t : templates) {
    if (t.label.empty() || !labels.insert(t.label).second) {
      throw InvalidArgument("BAD_TEMPLATE",
                            "template labels must be non-empty and unique ('" + t.label + "')");
    }
    std::vector<std::pair<double, double>> tp;
    bool any_force = false;
    for (const auto& p : t.points) {
      if (!std::isfinite(p.deformation_mm) || !std::isfinite(p.force_n)) {
        throw InvalidArgument("NON_FINITE", "template '" + t.label + "' has a non-finite point");
      }
      any_force = any_force || p.force_n != 0.0;
      tp.emplace_back(p.deformation_mm, p.force_n);
    }
    Curve tc = make_curve(tp);
    if (tc.x.size() < 2 || !any_force) {
      throw InvalidArgument(
          "BAD_TEMPLATE", "template '" + t.label + "' needs two distinct deformations and a force");
    }
    RankEntry e;
    e.label = t.label;
    const Distance d = distance(sensed, tc);
    e.rms_force_n = d.rms_n;
    e.distance = d.relative;
    e.score = std::isfinite(e.distance) ? 1.0 / (1.0 + e.distance) : 0.0;
    entries.push_back(e);
    curves.push_back(std::move(tc));
  }
  Classification out;
  std::vector<double> loglik;
  const bool probable =
      set_probabilities(observations(profile), curves, entries, loglik, out.probability_steps);
  // Best first: the most probable (ties by score), or by score without intervals.
  std::vector<std::size_t> order(entries.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (probable && loglik[a] != loglik[b]) {
      return loglik[a] > loglik[b];
    }
    return entries[a].score > entries[b].score;
  });
  for (std::size_t i : order) {
    out.ranking.push_back(entries[i]);
  }
  const RankEntry& best = out.ranking.front();
  if (best.score > 0.0) {
    out.label = best.label;
    out.score = best.score;
    out.margin = out.ranking.size() > 1 ? best.score - out.ranking[1].score : best.score;
    out.probability = best.probability;
  }
  return out;
}

std::vector<StiffnessTemplate> parse_compression_csv(const std::string& text) {
  const auto lines = detail::content_lines(text, "the compression table");
  if (lines.empty()) {
    throw InvalidArgument("EMPTY_TABLE", "the compression table is empty");
  }
  detail::check_count(lines.size() - 1, kMaxTemplateRows, "the compression table", "rows");
  const auto header = detail::split_fields(lines[0].text);
  const std::string where = "line " + std::to_string(lines[0].number) + ": ";
  if (header.size() < 2 || header[0] != "delta_o_mm") {
    throw InvalidArgument("BAD_HEADER", where + "header must be delta_o_mm,<label>_n,...");
  }
  if (header.size() - 1 > kMaxTemplatesPerTable) {
    throw InvalidArgument(
        "TOO_MANY_TEMPLATES",
        where + "more than " + std::to_string(kMaxTemplatesPerTable) + " templates");
  }
  std::vector<StiffnessTemplate> out;
  for (std::size_t c = 1; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (h.size() < 3 || h.compare(h.size() - 2, 2, "_n") != 0) {
      throw InvalidArgument("BAD_HEADER", where + "column '" + h + "' must be <label>_n");
    }
    StiffnessTemplate t;
    t.label = h.substr(0, h.size() - 2);
    for (const auto& prev : out) {
      if (prev.label == t.label) {
        throw InvalidArgument("DUPLICATE_LABEL", where + "label '" + t.label + "' is given twice");
      }
    }
    out.push_back(t);
  }
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = detail::split_fields(lines[i].text);
    const int n = lines[i].number;
    if (f.size() != header.size()) {
      throw InvalidArgument("PARSE_ERROR", "line " + std::to_string(n) + ": expected " +
                                               std::to_string(header.size()) + " fields, got " +
                                               std::to_string(f.size()));
    }
    const double d = detail::parse_number(f[0], n, "delta_o_mm");
    if (d < 0.0) {
      throw InvalidArgument("NEGATIVE_DEFORMATION",
                            "line " + std::to_string(n) + ": delta_o_mm is negative");
    }
    if (!out[0].points.empty() && !(d > out[0].points.back().deformation_mm)) {
      throw InvalidArgument(
          "UNSORTED", "line " + std::to_string(n) + ": delta_o_mm must increase from row to row");
    }
    for (std::size_t c = 1; c < f.size(); ++c) {
      const double force = detail::parse_number(f[c], n, header[c]);
      if (force < 0.0) {  // a compression test measures a push: never a pull
        throw InvalidArgument("NEGATIVE_FORCE",
                              "line " + std::to_string(n) + ": " + header[c] + " is negative");
      }
      out[c - 1].points.push_back({d, force});
    }
  }
  if (out[0].points.size() < 2) {
    throw InvalidArgument("EMPTY_TABLE", "the compression table needs at least two rows");
  }
  return out;
}

}  // namespace spg
