"""Check counting shared by the core-dynamics CLI tests (test_invdyn.py,
test_demo.py): a failed check prints what failed; finish() prints the tally
and exits 1 when a check failed or none ran."""
import sys


class Checks:
    def __init__(self):
        self.checks = 0
        self.failures = 0

    def __call__(self, cond, what):
        self.checks += 1
        if not cond:
            self.failures += 1
            print("FAIL:", what)

    def finish(self):
        print(f"{self.checks} checks, {self.failures} failed")
        sys.exit(1 if self.failures or not self.checks else 0)
