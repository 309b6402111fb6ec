#!/usr/bin/env python3
"""Runs the hostile-input, load and fault tests (tests/hostile/t_*.py, or the
ones named) one after the other, each in its own process; prints each one's
closing line, the known failures and figures they reported, and a total.

    BUILD=build python3 tests/hostile/run.py [t_input t_slow ...]

Last line "N passed, N failed"; exit status 1 if any test failed or died.
"""

import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv):
    names = argv or sorted(f[:-3] for f in os.listdir(HERE) if re.match(r"t_.*\.py$", f))
    passed = failed = 0
    lines = []
    for name in names:
        path = os.path.join(HERE, name if name.endswith(".py") else name + ".py")
        print("######## %s" % os.path.basename(path), flush=True)
        t0 = time.time()
        p = subprocess.Popen([sys.executable, "-u", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, errors="replace")
        last = ""
        for line in p.stdout:
            sys.stdout.write(line)
            sys.stdout.flush()
            if line.strip():
                last = line.strip()
        rc = p.wait()
        m = re.match(r"^(\d+) passed, (\d+) failed", last)
        if m:
            passed += int(m.group(1))
            failed += int(m.group(2))
        if rc != 0 and (not m or int(m.group(2)) == 0):
            failed += 1          # died without saying so
            last = "%s (exit status %d)" % (last, rc)
        lines.append("%-16s %-28s %.0f s" % (os.path.basename(path), last, time.time() - t0))
    print("######## summary")
    for line in lines:
        print("  " + line)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
