//! The tile entry points a distributed front end calls (wobble-py's `wobble.distributed`):
//! sweep rows, basin cells, ensemble runs and amplitude directions, computed apart and put
//! together by index, give the whole call's result bit for bit, whatever the tiling; a tile
//! outside the grid is refused; an invalid point is the same error as in the whole call.

use wobble::amplitude::{
    amplitude_direction, amplitude_sweep, AmplitudeOptions, AmplitudeSweep, SteadyOptions,
    SweepDirection,
};
use wobble::basin::{basin_cells, basin_map, BasinMap, BasinOptions, PushOptions};
use wobble::noise::{ensemble, ensemble_runs, summarize, Disturbance, EnsembleOptions};
use wobble::sweep::{sweep, sweep_rows, Cell, SweepAxis, SweepError, SweepOptions};
use wobble::{cases, ModelKind, Params};

fn cell_bits(c: &Cell) -> (Option<&'static str>, u64, Option<u32>) {
    (
        c.verdict.map(|v| v.name()),
        c.abscissa.to_bits(),
        c.unstable,
    )
}

fn tiled<T>(n: usize, size: usize, tile: impl Fn(std::ops::Range<usize>) -> Vec<T>) -> Vec<T> {
    let mut out = Vec::new();
    let mut a = 0;
    while a < n {
        let b = (a + size).min(n);
        out.extend(tile(a..b));
        a = b;
    }
    out
}

/// Rows of a delayed-pd P × D chart (warm starts run along each row) in tiles of 1, 3 and 7
/// rows, on one thread and two: the whole sweep's cells, bit for bit.
#[test]
fn sweep_rows_put_together_are_the_sweep() {
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        Params::default(),
        SweepAxis::new("P", 0.0, 120.0, 23).unwrap(),
        SweepAxis::new("D", -10.0, 40.0, 11).unwrap(),
    )
    .unwrap()
    // with the abscissa, whose warm starts run along each row
    .abscissa(true);
    let whole: Vec<_> = sweep(&spec, &|_, _| {}).unwrap().cells;
    let whole: Vec<_> = whole.iter().map(cell_bits).collect();
    for (size, threads) in [(1, Some(1)), (3, Some(2)), (7, None)] {
        let t = tiled(11, size, |r| sweep_rows(&spec, r, threads).unwrap());
        let t: Vec<_> = t.iter().map(cell_bits).collect();
        assert_eq!(t, whole, "tiles of {size} rows");
    }
    assert!(matches!(
        sweep_rows(&spec, 10..12, None),
        Err(SweepError::Tile { rows: 11, .. })
    ));
    assert!(sweep_rows(&spec, 4..4, None).is_err());
}

/// s_t from −50 to 50 N m: the controlled models need s_t > 0, so the first column(s) are
/// invalid; the tile holding the first bad point reports the very error of the whole
/// sweep (same point, same message).
#[test]
fn an_invalid_point_is_the_same_error_in_a_tile() {
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        Params::default(),
        SweepAxis::new("P", 0.0, 100.0, 5).unwrap(),
        SweepAxis::new("s_t", -50.0, 50.0, 5).unwrap(),
    )
    .unwrap();
    let whole = sweep(&spec, &|_, _| {}).unwrap_err();
    let tile = sweep_rows(&spec, 0..2, Some(1)).unwrap_err();
    assert!(
        matches!(whole, SweepError::InvalidPoint { i: 0, j: 0, .. }),
        "{whole}"
    );
    assert_eq!(tile.to_string(), whole.to_string());
}

/// A 5 × 3 safe-push map of E.1 over V × τ with a 4 s horizon (some points stable, some
/// not) in tiles of 1, 4 and 7 cells: the whole map, bit for bit, warnings included.
#[test]
fn basin_cells_put_together_are_the_map() {
    let mut spec = BasinOptions::new(
        ModelKind::DelayedPd,
        cases::get("E.1").unwrap().params,
        SweepAxis::new("V", 1.0, 6.0, 5).unwrap(),
        SweepAxis::new("tau", 0.05, 0.35, 3).unwrap(),
    )
    .unwrap();
    spec.push = PushOptions::default().horizon(4.0).refine(4);
    let whole = basin_map(&spec, &|_, _| {}).unwrap();
    let json = |m: &BasinMap| serde_json::to_string(&(&m.cells, &m.warnings)).unwrap();
    assert!(whole.simulations() > 0, "some points are simulated");
    for (size, threads) in [(1, Some(1)), (4, Some(2)), (7, None)] {
        let mut s = spec.clone();
        s.threads = threads;
        let cells = tiled(15, size, |r| basin_cells(&s, r).unwrap());
        let m = BasinMap::from_cells(spec.clone(), cells).unwrap();
        assert_eq!(json(&m), json(&whole), "tiles of {size} cells");
    }
    assert!(basin_cells(&spec, 14..16).is_err());
    assert!(BasinMap::from_cells(spec.clone(), whole.cells[..3].to_vec()).is_err());
}

/// 40 runs of the white-noise ensemble at Table E.1 (upright start) in tiles of 1, 6 and
/// 40 runs, reduced by `summarize`: the whole ensemble's JSON, byte for byte.
#[test]
fn ensemble_runs_put_together_are_the_ensemble() {
    let mut p = Params::default();
    p.initial.sigma = 0.0;
    let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.1));
    spec.runs = 40;
    spec.t_end = 8.0;
    spec.seed = 7;
    let whole = serde_json::to_string(&ensemble(&spec).unwrap()).unwrap();
    for (size, threads) in [(1, Some(1)), (6, Some(2)), (40, None)] {
        let mut s = spec.clone();
        s.threads = threads;
        let runs = tiled(40, size, |r| ensemble_runs(&s, r).unwrap());
        let e = serde_json::to_string(&summarize(&spec, &runs)).unwrap();
        assert_eq!(e, whole, "tiles of {size} runs");
    }
    assert!(ensemble_runs(&spec, 39..41).is_err());
}

/// E.4 along D (19–21 N m s, 3 values, short settling): the forward and backward runs
/// done apart and put together are `amplitude_sweep`'s result, bit for bit.
#[test]
fn amplitude_directions_put_together_are_the_sweep() {
    let mut spec = AmplitudeOptions::new(
        ModelKind::DelayedPd,
        cases::get("E.4").unwrap().params,
        SweepAxis::new("D", 19.0, 21.0, 3).unwrap(),
    )
    .unwrap();
    spec.settle = SteadyOptions::default()
        .window(5.0)
        .min_time(10.0)
        .max_time(20.0);
    let whole = amplitude_sweep(&spec, &|_, _| {}).unwrap();
    let f = amplitude_direction(&spec, SweepDirection::Forward, &|| {}).unwrap();
    let b = amplitude_direction(&spec, SweepDirection::Backward, &|| {}).unwrap();
    let json = |s: &AmplitudeSweep| {
        serde_json::to_string(&(&s.forward, &s.backward, &s.crossings, &s.warnings)).unwrap()
    };
    let put = AmplitudeSweep::from_directions(spec.clone(), f.clone(), b.clone()).unwrap();
    assert_eq!(json(&put), json(&whole));
    assert!(
        AmplitudeSweep::from_directions(spec, b, f).is_err(),
        "directions swapped"
    );
}
