"""The GIL is released during long calls, Ctrl-C stops them within a second, and progress
is reported."""

import _thread
import os
import signal
import threading
import time

import numpy as np
import pytest

import wobble

BIG = dict(x=("P", 0, 100, 1000), y=("D", 0, 40, 1000))


def interrupt_after(delay, how="interrupt_main"):
    """Deliver Ctrl-C to the main thread after `delay` s; return the moment it was sent."""
    sent = {}

    def fire():
        time.sleep(delay)
        sent["t"] = time.monotonic()
        if how == "interrupt_main":
            _thread.interrupt_main()
        else:
            os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=fire, daemon=True).start()
    return sent


@pytest.mark.parametrize("how", ["interrupt_main", "SIGINT"])
def test_ctrl_c_stops_a_big_sweep_within_one_second(how):
    p = wobble.Params(V=3.0)
    t0 = time.monotonic()
    sent = interrupt_after(0.3, how)
    with pytest.raises(KeyboardInterrupt):
        wobble.sweep(p, **BIG)
    now = time.monotonic()
    assert "t" in sent, "the sweep ended before the interrupt was sent"
    assert now - sent["t"] < 1.0
    assert now - t0 < 5.0
    # the module still works afterwards
    assert wobble.stability(p).verdict


def test_ctrl_c_stops_a_basin_within_one_second():
    p = wobble.Params(case="E.1")
    sent = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        wobble.basin(p, x=("V", 0.5, 8, 100), y=("tau", 0.02, 0.34, 100))
    assert time.monotonic() - sent["t"] < 1.0


def test_ctrl_c_stops_a_long_simulation_with_a_python_history():
    p = wobble.Params(case="E.4")
    hist = lambda t: ([0.0, 0.0, p.V * t, 0.0, 0.0], [0.0, 0.0, p.V, 0.0, 0.0])  # noqa: E731
    sent = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        wobble.simulate(p, t_end=1e5, rtol=1e-12, atol=1e-14, history=hist, max_steps=10**7)
    assert time.monotonic() - sent["t"] < 1.0


def test_ctrl_c_returns_from_a_long_simulation_with_a_builtin_history():
    # the library's simulate cannot be stopped yet: control comes back at once, the run
    # finishes in the background (bounded by max_steps)
    p = wobble.Params(case="E.4")
    sent = interrupt_after(0.2)
    with pytest.raises(KeyboardInterrupt):
        # (the limit is above the 1e5 s / 0.294 s = 340136 steps a run must take, which would
        # be refused before it starts)
        wobble.simulate(p, t_end=1e5, rtol=1e-12, atol=1e-14, max_steps=400_000)
    assert time.monotonic() - sent["t"] < 1.0


def test_gil_is_released_during_a_sweep():
    ticks = []
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    th = threading.Thread(target=counter)
    p = wobble.Params(V=3.0)
    th.start()
    time.sleep(0.05)
    # sweeps one after another until 0.3 s have been spent inside them (however fast one
    # sweep is), each window recorded
    windows = []
    while sum(t1 - t0 for t0, t1 in windows) < 0.3:
        t0 = time.monotonic()
        g = wobble.sweep(p, x=("P", 0, 100, 400), y=("D", 0, 40, 400), abscissa=True)
        windows.append((t0, time.monotonic()))
    stop.set()
    th.join()
    assert g.verdict.shape == (400, 400)
    inside = sum(t1 - t0 for t0, t1 in windows)
    during = [t for t in ticks if any(t0 <= t <= t1 for t0, t1 in windows)]
    # the other thread kept running inside the sweeps: at least a tick every 50 ms on
    # average (with the GIL held there would be none)
    assert len(during) >= inside / 0.05


def test_progress_callback_is_called_with_growing_counts_and_the_total():
    calls = []
    wobble.sweep(wobble.Params(V=3.0), x=("P", 0, 100, 600), y=("D", 0, 40, 600),
                 progress=lambda d, n: calls.append((d, n)))
    assert calls and calls[-1] == (360000, 360000)
    assert all(n == 360000 for _, n in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_an_exception_in_the_progress_callback_stops_the_sweep():
    def cb(done, total):
        if done < total:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        wobble.sweep(wobble.Params(V=3.0), progress=cb, **BIG)


def test_text_progress_bar_without_tqdm(monkeypatch, capsys):
    import builtins

    real_import = builtins.__import__

    def no_tqdm(name, *a, **k):
        if name.startswith("tqdm"):
            raise ImportError("no tqdm")
        return real_import(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)
    wobble.sweep(wobble.Params(V=3.0), x=("P", 0, 100, 300), y=("D", 0, 40, 300), progress=True)
    err = capsys.readouterr().err
    assert "sweep [" in err and "90000/90000" in err


def test_sweeps_from_two_threads_at_once_give_the_same_grid():
    p = wobble.Params(V=3.0)
    out = {}

    def run(k):
        out[k] = wobble.sweep(p, x=("P", 0, 100, 120), y=("D", 0, 40, 90))

    ths = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in ths:
        t.start()
    for t in ths:
        t.join()
    np.testing.assert_array_equal(out[0].verdict, out[1].verdict)
    np.testing.assert_array_equal(out[0].abscissa, out[1].abscissa)
