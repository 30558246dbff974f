#include "ui/energy_history.h"

#include <algorithm>
#include <cmath>

namespace arapedit::ui {

void EnergyHistory::add(std::uint64_t generation, int iteration, double energy) {
  if (iteration < 0 || !std::isfinite(energy)) return;
  const bool new_solve = !has_current_ || generation != generation_ ||
                         (!current_.empty() && iteration < current_.back().iteration);
  if (new_solve) {
    // Keep the last solve that has a curve to show; a one-sample solve replaces nothing.
    if (current_.size() >= 2) previous_ = std::move(current_);
    current_.clear();
    generation_ = generation;
    has_current_ = true;
  }
  if (!current_.empty() && current_.back().iteration == iteration) {
    current_.back().energy = energy;  // the same iteration published again (final frame)
    return;
  }
  if (current_.size() >= kMaxSamples) current_.pop_back();
  current_.push_back({iteration, energy});
}

int EnergyHistory::recorded_through(std::uint64_t generation) const {
  return has_current_ && generation == generation_ && !current_.empty() ? current_.back().iteration : 0;
}

void EnergyHistory::clear() {
  has_current_ = false;
  current_.clear();
  previous_.clear();
}

const std::vector<EnergySample>& EnergyHistory::shown_samples() const {
  return current_.size() >= 2 ? current_ : previous_;
}

bool EnergyHistory::showing_previous() const { return current_.size() < 2 && previous_.size() >= 2; }

int EnergyHistory::first_iteration() const {
  const auto& s = shown_samples();
  return s.size() >= 2 ? s.front().iteration : 0;
}

int EnergyHistory::last_iteration() const {
  const auto& s = shown_samples();
  return s.size() >= 2 ? s.back().iteration : 0;
}

std::vector<float> EnergyHistory::curve() const {
  const auto& s = shown_samples();
  std::vector<float> out;
  if (s.size() < 2) return out;
  const int first = s.front().iteration, last = s.back().iteration;
  const int span = last - first;
  const int points = std::min(span + 1, kMaxCurvePoints);
  out.reserve(static_cast<std::size_t>(points));
  std::size_t k = 0;  // samples s[k], s[k+1] bracket the iteration being drawn
  for (int i = 0; i < points; ++i) {
    const double it = points > 1 ? first + static_cast<double>(span) * i / (points - 1) : first;
    while (k + 2 < s.size() && s[k + 1].iteration <= it) ++k;
    const EnergySample& a = s[k];
    const EnergySample& b = s[k + 1];
    const double t = b.iteration > a.iteration ? std::clamp((it - a.iteration) / (b.iteration - a.iteration), 0.0, 1.0) : 1.0;
    out.push_back(static_cast<float>(a.energy + t * (b.energy - a.energy)));
  }
  return out;
}

}  // namespace arapedit::ui
