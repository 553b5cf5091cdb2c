"""docs/results.md cannot go stale in its exact sections: the planners' (value iteration, TBVI,
BlocksWorld, Rendezvous's optima), whose every number but a run's time and memory is fixed by
the build and the seed. `reproduce.py --section exact` reruns them into a copy of the page, which
must come out as the page is, digit for digit, but for those measured times and peaks."""

import re
import shutil
import tempfile
import unittest
from pathlib import Path

from helpers import MARL_RUN, ROOT, run_script

# A table cell of seconds or megabytes: what a run measures of the machine, not of the method.
MEASURED = re.compile(r"\| [0-9][0-9,.]* (s|MB) (?=\|)")


def exact_sections(text):
    """The page's sections that --section exact writes, each time and memory cell blanked."""
    headings = ("## Figure 8", "## Figure 9", "## BlocksWorld", "## Rendezvous: exact optima")
    parts = [p for p in ("\n" + text).split("\n## ") if ("## " + p).startswith(headings)]
    return [MEASURED.sub("| (measured) ", "## " + p) for p in parts]


class ResultsPageTest(unittest.TestCase):
    def test_the_exact_sections_reproduce_to_the_digit(self):
        page = ROOT / "docs/results.md"
        with tempfile.TemporaryDirectory() as tmp:
            copy = Path(tmp, "results.md")
            shutil.copy(page, copy)
            r = run_script("reproduce.py", "--section", "exact", "--out", Path(tmp, "out"),
                           "--doc", copy, "--figures", Path(tmp, "figures"), "--marl-run",
                           MARL_RUN)
            self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
            expected, got = exact_sections(page.read_text()), exact_sections(copy.read_text())
        self.assertEqual(len(expected), 4)
        for want, have in zip(expected, got):
            self.assertEqual(have, want, "docs/results.md is stale: rerun scripts/reproduce.py "
                                         "--section exact")

    def test_measured_cells_are_the_only_ones_blanked(self):
        row = "| 6 | 332,640 | 43 | 23 | 3.6 s | 648 MB |"
        self.assertEqual(MEASURED.sub("| (measured) ", row),
                         "| 6 | 332,640 | 43 | 23 | (measured) | (measured) |")


if __name__ == "__main__":
    unittest.main()
