"""What the bench-script tests share: the command line (SCRIPT BINDIR OUTDIR),
a smoke run of the script, checks that record failures instead of stopping,
and the verdict as the exit status.

    checks = ScriptChecks("stability_map_script")
    first = checks.run_smoke()
    checks.check(first.returncode == 0, f"smoke exit {first.returncode}")
    checks.finish()
"""

import subprocess
import sys


class ScriptChecks:
    def __init__(self, name):
        self.name = name
        self.script, self.bindir, self.outdir = sys.argv[1:4]
        self.failures = []

    def check(self, cond, what):
        if not cond:
            self.failures.append(what)
            print("FAIL:", what)

    def run_smoke(self, *extra):
        return subprocess.run(["/usr/bin/python3", self.script, "--smoke", "--jobs", "2", "--bin",
                               self.bindir, "--out", self.outdir, *extra],
                              capture_output=True, text=True)

    def finish(self):
        print(f"{self.name}:", "FAILED " + "; ".join(self.failures) if self.failures else "ok")
        sys.exit(1 if self.failures else 0)
