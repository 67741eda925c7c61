"""No memory growth over 10 000 calls (resident set size and Python allocations)."""

import gc
import tracemalloc

import wobble


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def calls(n):
    for _ in range(n):
        p = wobble.Params(case="E.1", V=3.0, model="pd")
        s = wobble.stability(p)
        s.to_dict()
        s.rightmost_roots
        p.groups()
        try:
            wobble.Params(Vv=1.0)
        except wobble.ParamError:
            pass


def test_no_growth_over_10000_calls():
    calls(2000)  # warm up allocator pools and caches
    gc.collect()
    tracemalloc.start()
    before_py = tracemalloc.get_traced_memory()[0]
    before = rss_bytes()
    calls(10_000)
    gc.collect()
    after = rss_bytes()
    after_py = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    # a leak of one small object per call would be ≥ 10 000 × 100 B = 1 MB
    assert after_py - before_py < 200_000, after_py - before_py
    assert after - before < 4_000_000, after - before


def test_no_growth_over_10000_simulation_samples():
    sim = wobble.simulate(wobble.Params(case="E.4"), t_end=2.0)
    for _ in range(500):
        sim.sample(50)
        sim.at(1.0)
    gc.collect()
    before = rss_bytes()
    for _ in range(10_000):
        sim.sample(50)
        sim.at(1.0)
        sim.y
    gc.collect()
    assert rss_bytes() - before < 4_000_000


# --- the memory limit: the keyword `max_memory` where the CLI has `--max-memory` ---------
import inspect  # noqa: E402

import pytest  # noqa: E402

MEMORY_CALLS = {
    # a call whose memory estimate is known, with the functions of the analysis
    "chart": (wobble.sweep, lambda **kw: wobble.sweep(
        wobble.Params(), x=("P", 0, 90, 50), y=("D", -10, 35, 50), **kw)),
    "ensemble": (wobble.ensemble, lambda **kw: wobble.ensemble(
        wobble.Params(), 0.1, runs=100, t_end=1.0, **kw)),
    "orbits": (wobble.orbits, lambda **kw: wobble.orbits(
        wobble.Params(case="E.4"), "P", 40, 70, max_points=2, **kw)),
}


@pytest.mark.parametrize("analysis", sorted(MEMORY_CALLS))
def test_max_memory_is_the_declared_keyword(analysis):
    fn, call = MEMORY_CALLS[analysis]
    decl = {d["key"]: d for d in wobble._declared.DECLARATIONS[analysis]}["max_memory"]
    # the default in the signature is the library's declaration (2 GiB,
    # wobble::executor::DEFAULT_MAX_MEMORY), not a number typed in Python
    assert inspect.signature(fn).parameters["max_memory"].default == decl["default"] == 2 << 30
    assert "cli" in decl["omitted"]  # the CLI's own --max-memory reads sizes like 4G
    # 1 kB is below any of these calls' estimates (a 50 × 50 grid alone is 2 500 points
    # of several bytes): refused before the work, naming the figure and the limit
    with pytest.raises(wobble.ParamError, match=r"needs .* more than the limit of 1\.0 KiB"):
        call(max_memory=1024)
    for bad in (-1, 0, 1.5, "4G", True, 2**64):
        with pytest.raises(ValueError, match="max_memory"):
            call(max_memory=bad)


def test_whole_number_keywords_refuse_negative_values_by_name():
    # PyO3's own conversion of -1 to an unsigned int is an OverflowError naming nothing;
    # every count keyword is read through its declaration instead: ValueError (ParamError)
    p = wobble.Params(case="E.1")
    for call, key in [
        (lambda: wobble.simulate(p, max_steps=-1), "max_steps"),
        (lambda: wobble.simulate(p, samples=-1), "samples"),
        (lambda: wobble.ensemble(p, 0.1, runs=-1), "runs"),
        (lambda: wobble.ensemble(p, 0.1, seed=2**64), "seed"),
        (lambda: wobble.basin(p, x=("V", 1, 2, 2), y=("tau", 0.1, 0.3, 2), max_points=-1),
         "max_points"),
        (lambda: wobble.orbits(wobble.Params(case="E.4"), "P", 40, 70, nodes=-1), "nodes"),
    ]:
        with pytest.raises(ValueError, match=key) as e:
            call()
        assert not isinstance(e.value, OverflowError), key
