"""Ctrl-C (SIGINT) during a long ``Scene.run()`` or ``World.step(n)`` raises
``KeyboardInterrupt`` at once, not after the run."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import ROOT

# A run far longer than the test waits: the paper's hopper run for 1000 s of simulated time
# (its steps are 10 us near the sand, 200 us in flight: hours of wall clock).
LONG = textwrap.dedent(f"""
    import sys, time
    import sandhopper as sh
    scene = sh.Scene.load({str(ROOT / "scenes/paper_vertical.toml")!r},
                          set={{"stop.at": "time", "stop.t_max_s": 1000.0}})
    what = sys.argv[1]
    print("started", flush=True)
    t0 = time.monotonic()
    try:
        if what == "run":
            scene.run()
        else:
            w = sh.World(scene)
            w.step(1 << 40)
    except KeyboardInterrupt:
        print("KeyboardInterrupt", flush=True)
        if what == "world":
            # The world keeps the steps it took, and steps on.
            steps = w.steps
            assert steps > 0 and w.step(10) and w.steps == steps + 10
            print("world steps on", flush=True)
        sys.exit(0)
    print("finished", flush=True)
    sys.exit(1)
""")


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")
@pytest.mark.parametrize("what", ["run", "world"])
def test_sigint_raises_keyboard_interrupt_quickly(what):
    p = subprocess.Popen([sys.executable, "-c", LONG, what], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(1.0)  # well inside the run
        t_sig = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=20)
        latency = time.monotonic() - t_sig
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert p.returncode == 0, (out, err)
    assert "KeyboardInterrupt" in out, (out, err)
    assert "PanicException" not in err
    if what == "world":
        assert "world steps on" in out
    # Signals are looked at every 64 steps (at most ~13 ms of stepping); the rest is the
    # interpreter's exit. Far below the run's length.
    assert latency < 5.0, latency
