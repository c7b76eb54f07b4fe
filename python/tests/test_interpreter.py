"""A good citizen of the interpreter: the GIL is released while the core computes, Ctrl-C
stops a long job, progress is reported. No assertion on speed (machines here are shared):
only on what happens."""

import _thread
import threading
import time

import pytest

import ballpass


def test_other_python_threads_run_during_a_sweep():
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    ballpass.sweep(ballpass.Scenario(), 1000, 4000, 100, settle=0.5, record=1.0)
    stop.set()
    t.join()
    # Holding the GIL for the sweep's length would leave the counter near 0; released, it
    # ticks every millisecond or so of the sweep.
    assert ticks > 20


def test_ctrl_c_stops_a_long_sweep_soon():
    # About 60 s of work if it ran to the end; interrupted after 0.3 s.
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ballpass.sweep(ballpass.Scenario(), 500, 6000, 10, settle=2.0, record=4.0, threads=1)
    elapsed = time.monotonic() - t0
    timer.cancel()
    # The cancel flag is read every step batch; half a second after the interrupt, with slack
    # for a loaded machine.
    assert elapsed < 0.3 + 1.5, elapsed


def test_progress_is_reported_in_order():
    seen = []
    ballpass.sweep(
        ballpass.Scenario(), 1000, 3000, 50, settle=0.3, record=0.5, threads=1,
        progress=lambda d, t: seen.append((d, t)),
    )
    assert seen, "no progress reported"
    done = [d for d, _ in seen]
    assert done == sorted(done)
    assert all(t == 41 for _, t in seen)


def test_an_exception_from_progress_stops_the_job():
    def fail(done, total):
        raise RuntimeError("stop here")

    t0 = time.monotonic()
    with pytest.raises(RuntimeError, match="stop here"):
        # About 60 s of work if it ran to the end.
        ballpass.sweep(ballpass.Scenario(), 500, 6000, 10, settle=2.0, record=4.0, threads=1,
                       progress=fail)
    assert time.monotonic() - t0 < 2.0


@pytest.mark.parametrize("job", ["map", "bifurcation", "simulate"])
def test_ctrl_c_stops_the_lab_and_a_long_simulation_soon(job):
    s = ballpass.Scenario()
    run = {
        # Each about a minute of work or more if it ran to the end.
        "map": lambda: ballpass.map(s, x=("operation.shaft_speed_rpm", 1000, 5000, 100),
                                    y=("shaft.load_x_n", 10, 40, 40), settle=1.0, record=1.0,
                                    threads=1),
        "bifurcation": lambda: ballpass.bifurcation(s, start=1000, stop=5000, steps=2000,
                                                    periods=64),
        "simulate": lambda: ballpass.simulate(s, duration=900, every=100_000),
    }[job]
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        run()
    elapsed = time.monotonic() - t0
    timer.cancel()
    assert elapsed < 0.3 + 1.5, elapsed
