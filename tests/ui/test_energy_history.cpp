// The solver panel's energy curve: built from skipped frames, per solve, never blank while a
// drag restarts the solve.
#include <doctest/doctest.h>

#include <cmath>

#include "ui/energy_history.h"

using arapedit::ui::EnergyHistory;

TEST_CASE("frames that skip iterations give a per-iteration curve through the samples") {
  EnergyHistory h;
  CHECK(h.curve().empty());
  h.add(7, 1, 10.0);
  CHECK(h.curve().empty());  // one sample is no curve
  h.add(7, 4, 4.0);
  h.add(7, 5, 3.0);
  const auto c = h.curve();
  REQUIRE(c.size() == 5);  // iterations 1..5
  CHECK(c[0] == doctest::Approx(10.0));
  CHECK(c[1] == doctest::Approx(8.0));  // linear between iteration 1 and 4
  CHECK(c[2] == doctest::Approx(6.0));
  CHECK(c[3] == doctest::Approx(4.0));
  CHECK(c[4] == doctest::Approx(3.0));
  CHECK(h.first_iteration() == 1);
  CHECK(h.last_iteration() == 5);
  CHECK_FALSE(h.showing_previous());
}

TEST_CASE("a new generation starts a new solve; the previous curve shows until it has two samples") {
  EnergyHistory h;
  h.add(1, 1, 5.0);
  h.add(1, 9, 1.0);
  h.add(2, 1, 6.0);  // the drag moved on: a one-sample solve
  CHECK(h.showing_previous());
  CHECK(h.last_iteration() == 9);
  CHECK(h.curve().front() == doctest::Approx(5.0));
  h.add(3, 1, 7.0);  // another one-sample solve must not replace the shown curve
  CHECK(h.last_iteration() == 9);
  h.add(3, 2, 6.5);
  CHECK_FALSE(h.showing_previous());
  CHECK(h.curve().size() == 2);
  CHECK(h.curve().back() == doctest::Approx(6.5));
}

TEST_CASE("an iteration count going down is a restart; the same iteration again updates it") {
  EnergyHistory h;
  h.add(1, 1, 5.0);
  h.add(1, 3, 2.0);
  h.add(1, 3, 1.5);  // final frame republished with its converged energy
  CHECK(h.curve().back() == doctest::Approx(1.5));
  CHECK(h.shown_samples().size() == 2);
  h.add(1, 1, 9.0);  // restarted (same generation, re-posted structure)
  CHECK(h.showing_previous());
  h.add(1, 2, 8.0);
  CHECK(h.curve().front() == doctest::Approx(9.0));
}

TEST_CASE("non-finite energies and negative iterations are ignored; long solves are thinned") {
  EnergyHistory h;
  h.add(1, 0, 3.0);
  h.add(1, 1, NAN);
  h.add(1, -1, 1.0);
  h.add(1, 100000, 1.0);
  const auto c = h.curve();
  CHECK(c.size() == static_cast<std::size_t>(EnergyHistory::kMaxCurvePoints));
  CHECK(c.front() == doctest::Approx(3.0));
  CHECK(c.back() == doctest::Approx(1.0));
  for (float v : c) CHECK(std::isfinite(v));
  h.clear();
  CHECK(h.curve().empty());
}
