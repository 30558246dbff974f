#pragma once
// EnergyHistory: the solver panel's energy-versus-iteration curve, built from the frames the UI
// actually takes from the live session. The UI takes only the newest frame each UI frame, so
// iterations are skipped: every taken frame is kept as an (iteration, energy) sample of its
// solve and the curve is resampled per iteration between samples. A solve is identified by its
// target generation (a restart for newer targets is a new solve; an iteration count going down
// is one too). Until the current solve has two samples, the previous solve's curve stays on
// show, so the plot is not blank while a drag restarts the solve every frame.
// Inputs: iteration ≥ 0 (0 = the pose before the first iteration), energy finite; other
// samples are ignored. Never throws.
// Thread-safety: a plain value; UI thread only.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace arapedit::ui {

struct EnergySample {
  int iteration = 0;
  double energy = 0.0;
};

class EnergyHistory {
 public:
  /// Most samples kept per solve (later ones replace the last so the end stays current).
  static constexpr std::size_t kMaxSamples = 4096;
  /// Most points of the resampled curve.
  static constexpr int kMaxCurvePoints = 2000;

  /// Records one taken frame.
  void add(std::uint64_t generation, int iteration, double energy);
  /// Last iteration recorded for the solve of `generation` (0 when that is not the current solve):
  /// where a caller feeding a solve's full energy list continues from.
  [[nodiscard]] int recorded_through(std::uint64_t generation) const;
  /// Forgets everything (a new document).
  void clear();

  /// Samples of the solve on show: the current one when it has ≥ 2 samples, else the previous.
  [[nodiscard]] const std::vector<EnergySample>& shown_samples() const;
  /// The shown solve's energy per iteration from its first to its last sample (linear between
  /// samples), at most kMaxCurvePoints points (evenly thinned beyond that). Empty when no solve
  /// has two samples yet.
  [[nodiscard]] std::vector<float> curve() const;
  /// First and last iteration of the shown curve (0, 0 when empty).
  [[nodiscard]] int first_iteration() const;
  [[nodiscard]] int last_iteration() const;
  /// True when the shown curve is the previous solve's (the current one is still too short).
  [[nodiscard]] bool showing_previous() const;

 private:
  std::uint64_t generation_ = 0;
  bool has_current_ = false;
  std::vector<EnergySample> current_, previous_;
};

}  // namespace arapedit::ui
