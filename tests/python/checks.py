"""The tally every Python test keeps: check(cond, what) prints "ok: what" or
"FAIL: what"; finish() prints the counts and exits 1 if any check failed.
column_case() is the small dam break the frame tests write."""
import sys

passed = 0
failures = 0


def check(cond, what):
    global passed, failures
    print(("ok: " if cond else "FAIL: ") + what, flush=True)
    if cond:
        passed += 1
    else:
        failures += 1
    return bool(cond)


def finish():
    print(f"{passed} passed, {failures} failed")
    sys.exit(1 if failures else 0)


def column_case(name, dim, lo, hi, fhi, dx, end):
    """A tank from lo to hi with a water block from lo to fhi (lists of dim
    coordinates, m), spacing dx, run to `end` s with a frame every 0.01 s."""
    return f"""[case]
name = "{name}"
dimension = {dim}
[tank]
min = {lo}
max = {hi}
[[fluid]]
min = {lo}
max = {fhi}
[particles]
dx = {dx}
[time]
end = {end}
[output]
frame_interval = 0.01
"""
