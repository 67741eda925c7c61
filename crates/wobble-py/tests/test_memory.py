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
