# SPDX-License-Identifier: GPL-3.0-or-later
"""Ctrl-C stops a long simplify() with KeyboardInterrupt, promptly and cleanly."""

import os
import signal
import subprocess
import sys
import textwrap

from conftest import data

# A run of minutes: the thesis's exact engine (one eigensolve per trial collapse) on the
# bunny. The child reports its first progress call, then waits to be interrupted.
CHILD = textwrap.dedent("""
    import sys, time
    import specsimp
    V, F = specsimp.read_mesh(sys.argv[1])
    started = []
    def progress(phase, fraction):
        if not started:
            started.append(1)
            print("started", flush=True)
    t0 = time.monotonic()
    try:
        specsimp.simplify(V, F, target=300, method="exact", evaluate=False,
                          progress=progress)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(42)
    print("finished", flush=True)
""")


def interrupted(script, wait, within):
    """Runs `script` on the bunny in a child, sends it SIGINT `wait` seconds after it printed
    "started", and checks that it then ended with KeyboardInterrupt within `within` seconds
    (far less than the whole run), quietly."""
    child = subprocess.Popen([sys.executable, "-c", script, data("bunny.off")],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=os.environ.copy())
    try:
        assert child.stdout.readline().strip() == "started"
        # Well inside the run (far longer in all): a wait, not a measurement.
        try:
            child.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            pass
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=within)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 42, (out, err)
    assert out.strip() == "interrupted"
    assert "Traceback" not in err


def test_sigint_raises_keyboard_interrupt():
    interrupted(CHILD, 1.0, 20)


# A long evaluation: the bunny against itself with a thousand eigenvectors.
EVAL_CHILD = textwrap.dedent("""
    import sys
    import specsimp
    V, F = specsimp.read_mesh(sys.argv[1])
    print("started", flush=True)
    try:
        specsimp.evaluate(V, F, V, F, k=1000)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(42)
    print("finished", flush=True)
""")


def test_sigint_stops_a_long_evaluation():
    # Ctrl-C is looked for inside the eigensolve, not only after it.
    interrupted(EVAL_CHILD, 2.0, 8)
