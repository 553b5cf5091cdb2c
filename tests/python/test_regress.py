import unittest

from helpers import run_script


class RegressTest(unittest.TestCase):
    # The test command runs every case right after these tests; here two fast ones show that a
    # healthy build passes, so the slow learning cases do not run twice.
    def test_goldens_pass(self):
        r = run_script("regress.py", "--only", "vi_gridworld", "--only", "uav_patrol")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("regress: 3 passed, 0 failed", r.stdout)

    # Prove that it can fail: a step size of 1e-6 stops the linear TBVI case from converging.
    def test_a_broken_setting_is_a_regression(self):
        r = run_script("regress.py", "--only", "tbvi_linear", "--override", "algorithm.alpha=1e-6")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("REGRESSION", r.stdout)
        self.assertIn("not converged", r.stdout)

    # And for DQN: a rate held at 0.01 (20x the decayed schedule's start) keeps the Rendezvous
    # policy from reaching the optimum.
    def test_a_broken_dqn_is_a_regression(self):
        r = run_script("regress.py", "--only", "dqn_rendezvous",
                       "--override", "optimizer.learning_rate=0.01",
                       "--override", "optimizer.final_learning_rate=0.01")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("REGRESSION", r.stdout)


if __name__ == "__main__":
    unittest.main()
