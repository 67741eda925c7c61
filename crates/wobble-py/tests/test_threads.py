"""The GIL is released during long calls, Ctrl-C stops them, and progress is reported.

No test here depends on the machine's speed or load: interrupts are sent from inside the
call (its progress callback, its Python history, or once its worker thread runs), never
after a fixed delay, and nothing is timed."""

import _thread
import os
import signal
import sys
import threading
import time

import numpy as np
import pytest

import wobble

BIG = dict(x=("P", 0, 100, 1000), y=("D", 0, 40, 1000))


def send_ctrl_c(how="interrupt_main"):
    """Ctrl-C to the main thread: `_thread.interrupt_main()` or a real SIGINT."""
    if how == "interrupt_main":
        _thread.interrupt_main()
    else:
        os.kill(os.getpid(), signal.SIGINT)


def ctrl_c_from_progress(how="interrupt_main"):
    """A progress callback that sends Ctrl-C from inside the call at its first report of
    unfinished work (done < total: the call is still running then), and the record of
    every report. No clock: whatever the machine's speed or load, the interrupt arrives
    while the call runs, and the watcher (src/interrupt.rs) raises it before any further
    report."""
    state = {"reports": [], "sent": None}

    def cb(done, total):
        state["reports"].append((done, total))
        if state["sent"] is None and done < total:
            state["sent"] = len(state["reports"])
            send_ctrl_c(how)

    return cb, state


def assert_stopped_while_running(state):
    """The interrupt was sent while the call was running and stopped it: no report of
    finished work, at most the one report that sent it."""
    assert state["sent"] is not None, f"the call ended before a report of unfinished work: {state}"
    assert len(state["reports"]) == state["sent"], f"reports after the interrupt: {state}"
    assert all(d < n for d, n in state["reports"]), state


def worker_threads():
    """Ids of the running threads named `wobble-worker` (src/interrupt.rs), from /proc."""
    out = set()
    for task in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{task}/comm") as f:
                if f.read().strip() == "wobble-worker":
                    out.add(task)
        except OSError:
            pass
    return out


def ctrl_c_once_a_worker_runs(before):
    """Send Ctrl-C as soon as a wobble worker thread that is not in `before` runs (for a
    call without a progress report: polled, no fixed delay); stops polling once
    `state["done"]` is set."""
    state = {}

    def fire():
        while "done" not in state:
            new = worker_threads() - before
            if new:
                state["worker"] = new.pop()
                send_ctrl_c()
                return
            time.sleep(0.001)

    threading.Thread(target=fire, daemon=True).start()
    return state


@pytest.mark.parametrize("how", ["interrupt_main", "SIGINT"])
def test_ctrl_c_stops_a_big_sweep(how):
    p = wobble.Params(V=3.0)
    cb, state = ctrl_c_from_progress(how)
    with pytest.raises(KeyboardInterrupt):
        wobble.sweep(p, progress=cb, **BIG)
    assert_stopped_while_running(state)
    # the module still works afterwards
    assert wobble.stability(p).verdict


def test_ctrl_c_stops_a_basin():
    p = wobble.Params(case="E.1")
    cb, state = ctrl_c_from_progress()
    with pytest.raises(KeyboardInterrupt):
        wobble.basin(p, x=("V", 0.5, 8, 100), y=("tau", 0.02, 0.34, 100), progress=cb)
    assert_stopped_while_running(state)


def test_ctrl_c_stops_a_long_simulation_with_a_python_history():
    # the history is evaluated on the worker thread during the run: its 100th evaluation
    # sends Ctrl-C, so the run is running then, however fast the machine
    p = wobble.Params(case="E.4")
    calls = []

    def hist(t):
        calls.append(t)
        if len(calls) == 100:
            send_ctrl_c()
        return [0.0, 0.0, p.V * t, 0.0, 0.0], [0.0, 0.0, p.V, 0.0, 0.0]

    with pytest.raises(KeyboardInterrupt):
        wobble.simulate(p, t_end=1e5, rtol=1e-12, atol=1e-14, history=hist, max_steps=10**7)
    assert len(calls) >= 100


def test_ctrl_c_returns_from_a_long_simulation_with_a_builtin_history():
    # the library's simulate cannot be stopped yet: control comes back at once, the run
    # finishes in the background (bounded by max_steps). Ctrl-C is sent once its worker
    # thread runs; that the worker still runs after KeyboardInterrupt shows the call came
    # back before the run ended (1e5 s at rtol 1e-12: ≥ 340136 steps, seconds of work)
    p = wobble.Params(case="E.4")
    state = ctrl_c_once_a_worker_runs(worker_threads())
    try:
        with pytest.raises(KeyboardInterrupt):
            # (the limit is above the 1e5 s / 0.294 s = 340136 steps a run must take, which
            # would be refused before it starts)
            wobble.simulate(p, t_end=1e5, rtol=1e-12, atol=1e-14, max_steps=400_000)
    finally:
        state["done"] = True
    assert "worker" in state, "no worker thread was seen"
    assert state["worker"] in worker_threads(), "the run had ended: the call was not interrupted"


def test_gil_is_released_during_a_sweep():
    # With an effectively infinite switch interval the interpreter never takes the GIL
    # from a running thread: another Python thread runs only when this one releases it.
    # The first progress report wakes the other thread; the sweep is stopped (by an
    # exception from a later report) once that thread has run — which, with the GIL held
    # through the Rust work, could not happen before the sweep's end. No clock involved.
    woke, ran = threading.Event(), threading.Event()

    class Stop(Exception):
        pass

    def other():
        woke.wait()
        ran.set()

    def cb(done, total):
        woke.set()
        if ran.is_set() and done < total:
            raise Stop

    th = threading.Thread(target=other)
    old = sys.getswitchinterval()
    sys.setswitchinterval(1e6)
    try:
        th.start()
        with pytest.raises(Stop):
            wobble.sweep(wobble.Params(V=3.0), progress=cb, **BIG)
    finally:
        sys.setswitchinterval(old)
        woke.set()
        th.join()
    assert ran.is_set()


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


def test_ctrl_c_stops_a_basin_with_a_python_law():
    # the law runs on the worker thread (one thread: it holds the GIL on every call); its
    # 200th call sends Ctrl-C, so the map is running then, however fast the machine. The
    # watcher raises KeyboardInterrupt and sets the cancel flag, after which the law
    # returns without calling Python and every remaining run ends at its first step: the
    # worker thread ends (the whole map would take hours; the wait is a hang guard)
    p = wobble.Params(case="E.1")
    calls = [0]

    def law(t, phi, sigma):
        calls[0] += 1
        if calls[0] == 200:
            send_ctrl_c()
        return p.P * phi[0] + p.D * sigma[0]

    before = worker_threads()
    with pytest.raises(KeyboardInterrupt):
        wobble.basin(p, x=("V", 0.5, 8, 100), y=("h", 1.5, 2.0, 100),
                     controller=wobble.Controller(law=law, lags=[p.tau]))
    assert calls[0] >= 200
    for _ in range(6000):
        if not (worker_threads() - before):
            break
        time.sleep(0.01)
    assert not (worker_threads() - before), "the worker still runs after the interrupt"
    assert wobble.stability(p).verdict
