"""The statistics that scripts/reproduce.py puts into docs/results.md, on hand-checked data."""

import math
import sys
import unittest

import numpy as np

from helpers import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import reproduce  # noqa: E402


def run_with(values, start=1000, every=1000):
    rows = [{"step": str(start + i * every), "policy_value": str(v)} for i, v in enumerate(values)]
    return {"rows": rows, "metrics": {}}


class ConvergenceTest(unittest.TestCase):
    def test_first_and_stays_within(self):
        run = run_with([0.0, 0.30, 0.10, 0.31, 0.32, 0.33])
        self.assertEqual(reproduce.first_within(run, 0.33, 0.05), 2000)
        self.assertEqual(reproduce.stays_within(run, 0.33, 0.05), 4000)
        self.assertIsNone(reproduce.first_within(run, 1.0, 0.05))
        self.assertIsNone(reproduce.stays_within(run_with([0.3, 0.0]), 0.3, 0.01))

    def test_steps_cell_counts_the_runs_that_never_converged(self):
        self.assertEqual(reproduce.steps_cell([None, None]), "none of 2")
        cell = reproduce.steps_cell([1000, 3000, None])
        # Mean 2000, t interval 2000 +- 12.706 * 1414.2 / sqrt(2) = +- 12706.
        self.assertTrue(cell.startswith("2000 [-10706, 14706]"), cell)
        self.assertTrue(cell.endswith("1 of 3 never"), cell)


class ComparisonTest(unittest.TestCase):
    def test_welch_interval_by_hand(self):
        a, b = [10.0, 12.0, 14.0], [1.0, 2.0, 3.0, 4.0]
        d, lo, hi = reproduce.welch_interval(a, b)
        # var a / 3 = 4/3, var b / 4 = (5/3)/4; Welch df = 3.23, rounded down: t_{0.975, 3} = 3.182.
        se = math.sqrt(4 / 3 + 5 / 12)
        self.assertAlmostEqual(d, 9.5)
        self.assertAlmostEqual(hi - d, 3.182 * se, places=6)
        self.assertAlmostEqual(d - lo, 3.182 * se, places=6)

    def test_permutation_test_separates_and_does_not_invent_differences(self):
        rng = np.random.default_rng(1)
        same = reproduce.permutation_test(rng.normal(0, 1, 10), rng.normal(0, 1, 10), 4000)
        apart = reproduce.permutation_test(rng.normal(0, 1, 10), rng.normal(3, 1, 10), 4000)
        self.assertGreater(same, 0.05)
        self.assertLess(apart, 0.001)
        # Fully separated samples of 3 and 3: 2 of the 20 labellings are as extreme.
        exact = reproduce.permutation_test([1, 2, 3], [10, 11, 12], 20000)
        self.assertAlmostEqual(exact, 0.1, delta=0.01)

    def test_one_section_is_replaced_in_place_or_appended(self):
        page = "# Title\n\nintro\n\n## A\n\nold a\n\n## B\n\nold b\n"
        self.assertEqual(reproduce.replace_section(page, "## A\n\nnew a\n"),
                         "# Title\n\nintro\n\n## A\n\nnew a\n\n## B\n\nold b\n")
        self.assertEqual(reproduce.replace_section(page, "## B\n\nnew b\n"),
                         "# Title\n\nintro\n\n## A\n\nold a\n\n## B\n\nnew b\n")
        self.assertEqual(reproduce.replace_section(page, "## C\n\nc\n"), page + "\n## C\n\nc\n")


if __name__ == "__main__":
    unittest.main()
