#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Ctrl-C latency of specsimp.simplify from Python (issue 17 item 3).

Runs simplify(MESH, target) in a child interpreter, sends SIGINT at several delays after
its first progress call and prints how long the child took to raise KeyboardInterrupt.
    PYTHONPATH=build/python /usr/bin/python3 bench/python_interrupt.py MESH [TARGET] [METHOD]
"""
import os
import signal
import subprocess
import sys
import time

CHILD = r'''
import sys, specsimp
V, F = specsimp.read_mesh(sys.argv[1])
started = []
def progress(phase, fraction):
    if not started:
        started.append(1)
        print("started", flush=True)
try:
    specsimp.simplify(V, F, target=int(sys.argv[2]), method=sys.argv[3], progress=progress,
                      evaluate=False)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
'''


def main():
    mesh = sys.argv[1]
    target = sys.argv[2] if len(sys.argv) > 2 else "3000"
    method = sys.argv[3] if len(sys.argv) > 3 else "fast"
    latencies = []
    for delay in [1.0, 2.5, 4.0, 6.0, 8.0]:
        child = subprocess.Popen([sys.executable, "-c", CHILD, mesh, target, method],
                                 stdout=subprocess.PIPE, text=True, env=dict(os.environ))
        if child.stdout.readline().strip() != "started":
            sys.exit("the child did not start")
        time.sleep(delay)
        t0 = time.time()
        child.send_signal(signal.SIGINT)
        outcome = child.stdout.readline().strip()
        latency = time.time() - t0
        child.wait()
        latencies.append(latency)
        print(f"SIGINT {delay:.1f} s after the first progress call: {outcome} {latency:.2f} s later")
    print(f"max {max(latencies):.2f} s")


if __name__ == "__main__":
    main()
