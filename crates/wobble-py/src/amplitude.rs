//! `wobble.amplitude`: the steady amplitude of φ against one parameter, by simulation, in a
//! forward and a backward sweep (as `wobble amplitude`).

use crate::cols::{self, Cols};
use crate::convert::ser_to_py;
use crate::declared::options_from;
use crate::errors::{self, guard, ParamError};
use crate::grids::{verdict_code, verdict_from};
use crate::params::PyParams;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use wobble::amplitude::{
    amplitude_sweep, AmplitudeOptions, AmplitudePoint, AmplitudeSweep, DirectionRun, Steady,
    SteadyOptions, SweepDirection,
};
use wobble::options::Face;
use wobble::sweep::SweepAxis;

/// The sweep's options from `wobble.amplitude`'s (or a plan's) arguments, validated: the
/// settling options from the declared keywords given (`face`: who was asked).
#[allow(clippy::too_many_arguments)]
pub fn amplitude_options(
    params: &PyParams,
    vary: &str,
    start: f64,
    stop: f64,
    points: usize,
    model: Option<&str>,
    options: Option<&Bound<'_, PyDict>>,
    face: Face,
) -> PyResult<AmplitudeOptions> {
    let kind = params.model_or(model)?;
    let axis = SweepAxis::new(vary, start, stop, points)
        .map_err(|e| ParamError::new_err(format!("vary/start/stop/points: {e}")))?;
    let mut spec = AmplitudeOptions::new(kind, params.p, axis).map_err(errors::basin)?;
    spec.settle = options_from::<SteadyOptions>(options, face)?;
    spec.validate().map_err(errors::basin)?;
    Ok(spec)
}

/// Names of the codes of the `state` columns.
pub const STEADY_NAMES: [&str; 5] = ["decayed", "oscillating", "transient", "fell", "failed"];

fn steady_code(s: &Steady) -> (i8, f64, f64) {
    match *s {
        Steady::Decayed => (0, f64::NAN, f64::NAN),
        Steady::Oscillating { amplitude } => (1, amplitude, f64::NAN),
        Steady::Transient { amplitude, ratio } => (2, amplitude, ratio),
        Steady::Fell { t } => (3, t, f64::NAN),
        Steady::Failed { t } => (4, t, f64::NAN),
        // a state this version of the package does not know: no code of STEADY_NAMES
        _ => (-1, f64::NAN, f64::NAN),
    }
}

fn steady_from(code: i8, a: f64, b: f64) -> PyResult<Steady> {
    Ok(match code {
        0 => Steady::Decayed,
        1 => Steady::Oscillating { amplitude: a },
        2 => Steady::Transient {
            amplitude: a,
            ratio: b,
        },
        3 => Steady::Fell { t: a },
        4 => Steady::Failed { t: a },
        c => return Err(cols::bad_code("state", c)),
    })
}

/// Directions as columns: every field of `AmplitudePoint`, the directions' points one
/// after the other in the order run; per direction its `direction` (0 forward, 1 backward)
/// and its number of `points`; `warnings`, a list per direction.
pub fn direction_columns<'py>(
    py: Python<'py>,
    runs: &[DirectionRun],
) -> PyResult<Bound<'py, PyDict>> {
    let c = Cols::new(py);
    let p: Vec<&AmplitudePoint> = runs.iter().flat_map(|r| &r.points).collect();
    c.put("index", p.iter().map(|p| p.index as u64).collect())?;
    c.put("value", p.iter().map(|p| p.value).collect())?;
    let st: Vec<(i8, f64, f64)> = p.iter().map(|p| steady_code(&p.steady)).collect();
    c.put("state", st.iter().map(|s| s.0).collect())?;
    c.put("state_a", st.iter().map(|s| s.1).collect())?;
    c.put("state_b", st.iter().map(|s| s.2).collect())?;
    c.put("previous", p.iter().map(|p| p.previous).collect())?;
    c.put("period", p.iter().map(|p| p.period).collect())?;
    c.put("time", p.iter().map(|p| p.time).collect())?;
    c.put("continued", p.iter().map(|p| p.continued).collect())?;
    c.put("kicked", p.iter().map(|p| p.kicked).collect())?;
    c.put(
        "verdict",
        p.iter().map(|p| verdict_code(p.verdict)).collect(),
    )?;
    c.put("d_tilde", p.iter().map(|p| p.d_tilde).collect())?;
    let dir = |r: &DirectionRun| match r.direction {
        SweepDirection::Forward => 0i8,
        SweepDirection::Backward => 1,
    };
    c.put("direction", runs.iter().map(dir).collect())?;
    c.put(
        "points",
        runs.iter().map(|r| r.points.len() as u64).collect(),
    )?;
    let w = PyList::empty(py);
    for r in runs {
        w.append(PyList::new(py, &r.warnings)?)?;
    }
    c.d.set_item("warnings", w)?;
    Ok(c.d)
}

/// The inverse of [`direction_columns`], for `n` directions.
pub fn direction_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<DirectionRun>> {
    let dirs: Vec<i8> = cols::get(d, "direction", n)?;
    let counts: Vec<u64> = cols::get(d, "points", n)?;
    let m = d
        .get_item("index")?
        .ok_or_else(|| ParamError::new_err("tile columns: `index` is missing"))?
        .len()?;
    if counts.iter().sum::<u64>() != m as u64 {
        return Err(ParamError::new_err(format!(
            "tile columns: the directions' `points` add up to {}, the columns hold {m}",
            counts.iter().sum::<u64>()
        )));
    }
    let index: Vec<u64> = cols::get(d, "index", m)?;
    let value: Vec<f64> = cols::get(d, "value", m)?;
    let state: Vec<i8> = cols::get(d, "state", m)?;
    let sa: Vec<f64> = cols::get(d, "state_a", m)?;
    let sb: Vec<f64> = cols::get(d, "state_b", m)?;
    let previous: Vec<f64> = cols::get(d, "previous", m)?;
    let period: Vec<f64> = cols::get(d, "period", m)?;
    let time: Vec<f64> = cols::get(d, "time", m)?;
    let continued: Vec<bool> = cols::get(d, "continued", m)?;
    let kicked: Vec<bool> = cols::get(d, "kicked", m)?;
    let verdict: Vec<i8> = cols::get(d, "verdict", m)?;
    let d_tilde: Vec<f64> = cols::get(d, "d_tilde", m)?;
    let point = |k: usize| {
        Ok(AmplitudePoint {
            index: index[k] as usize,
            value: value[k],
            steady: steady_from(state[k], sa[k], sb[k])?,
            previous: previous[k],
            period: period[k],
            time: time[k],
            continued: continued[k],
            kicked: kicked[k],
            verdict: verdict_from(verdict[k])?,
            d_tilde: d_tilde[k],
        })
    };
    let warnings: Vec<Vec<String>> = match d.get_item("warnings")? {
        Some(w) => w.extract()?,
        None => vec![Vec::new(); n],
    };
    if warnings.len() != n {
        return Err(ParamError::new_err(format!(
            "tile columns: `warnings` holds {} lists for {n} directions",
            warnings.len()
        )));
    }
    let mut out = Vec::with_capacity(n);
    let mut k = 0;
    for ((&dir, &count), warnings) in dirs.iter().zip(&counts).zip(warnings) {
        let direction = match dir {
            0 => SweepDirection::Forward,
            1 => SweepDirection::Backward,
            c => return Err(cols::bad_code("direction", c)),
        };
        let points = (k..k + count as usize)
            .map(point)
            .collect::<PyResult<Vec<_>>>()?;
        k += count as usize;
        out.push(DirectionRun {
            direction,
            points,
            warnings,
        });
    }
    Ok(out)
}

/// A forward and backward amplitude sweep.
#[pyclass(module = "wobble", name = "Amplitude", frozen)]
pub struct PyAmplitude {
    pub s: AmplitudeSweep,
}

impl PyAmplitude {
    /// The points of one direction in axis order.
    fn by_index(&self, dir: SweepDirection) -> Vec<&AmplitudePoint> {
        let mut v: Vec<&AmplitudePoint> = match dir {
            SweepDirection::Forward => self.s.forward.iter().collect(),
            SweepDirection::Backward => self.s.backward.iter().collect(),
        };
        v.sort_by_key(|p| p.index);
        v
    }

    fn columns<'py>(&self, py: Python<'py>, dir: SweepDirection) -> PyResult<Bound<'py, PyDict>> {
        let p = self.by_index(dir);
        let d = PyDict::new(py);
        let f =
            |g: &dyn Fn(&AmplitudePoint) -> f64| -> Vec<f64> { p.iter().map(|x| g(x)).collect() };
        d.set_item(
            "amplitude",
            PyArray1::from_vec(py, f(&|x| x.steady.amplitude())),
        )?;
        d.set_item(
            "state",
            p.iter().map(|x| x.steady.name()).collect::<Vec<_>>(),
        )?;
        d.set_item("period", PyArray1::from_vec(py, f(&|x| x.period)))?;
        d.set_item("previous", PyArray1::from_vec(py, f(&|x| x.previous)))?;
        d.set_item("time", PyArray1::from_vec(py, f(&|x| x.time)))?;
        d.set_item(
            "continued",
            PyArray1::from_vec(py, p.iter().map(|x| x.continued).collect()),
        )?;
        d.set_item(
            "kicked",
            PyArray1::from_vec(py, p.iter().map(|x| x.kicked).collect()),
        )?;
        d.set_item(
            "verdict",
            PyArray1::from_vec(py, p.iter().map(|x| verdict_code(x.verdict)).collect()),
        )?;
        Ok(d)
    }
}

#[pymethods]
impl PyAmplitude {
    /// The parameter varied.
    #[getter]
    fn key(&self) -> &str {
        &self.s.spec.axis.key
    }
    /// Its values, shape (points,).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.s.spec.axis.values())
    }
    /// The forward sweep in axis order: dict of arrays amplitude [rad] (0 decayed, NaN
    /// after a fall), state (names: decayed, oscillating, transient, fell, failed), period
    /// [s], previous (the window before), time [s], continued, kicked, verdict (codes of
    /// `wobble.VERDICT_NAMES`).
    #[getter]
    fn forward<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.columns(py, SweepDirection::Forward)
    }
    /// The backward sweep, also in axis order (it was run from the last value down).
    #[getter]
    fn backward<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.columns(py, SweepDirection::Backward)
    }
    /// The linear stability changes inside the range: list of dicts value, kind
    /// (saddle-node, hopf with omega [rad/s], neutral), stable_above.
    #[getter]
    fn crossings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        ser_to_py(py, &self.s.crossings)
    }
    /// Warnings (|d̃| ≥ 1, failures, values that did not settle).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.s.warnings.clone()
    }
    /// Values where forward and backward disagree: list of (value, forward state,
    /// backward state).
    fn hysteresis(&self) -> Vec<(f64, &'static str, &'static str)> {
        self.s
            .hysteresis()
            .into_iter()
            .map(|(v, f, b)| (v, f.name(), b.name()))
            .collect()
    }
    /// Every point as dicts: forward, backward (in the order run), crossings, warnings.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let j = serde_json::json!({
            "key": self.s.spec.axis.key,
            "forward": self.s.forward,
            "backward": self.s.backward,
            "crossings": self.s.crossings,
            "warnings": self.s.warnings,
        });
        crate::convert::to_py(py, &j)
    }
    fn __repr__(&self) -> String {
        let a = &self.s.spec.axis;
        format!(
            "Amplitude({:?} from {} to {}, {} values, {} crossings)",
            a.key,
            a.min,
            a.max,
            a.points,
            self.s.crossings.len()
        )
    }
}

/// amplitude(params, vary, start, stop, points=wobble::amplitude::SweepPoints::default().points, model=None, options=None, progress=None)
/// -> Amplitude. See `help(wobble.amplitude)`; `options` are the declared keywords
/// (`wobble::amplitude::SteadyOptions`).
#[pyfunction]
#[pyo3(signature = (params, vary, start, stop, points=wobble::amplitude::SweepPoints::default().points, model=None, options=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn amplitude(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    vary: &str,
    start: f64,
    stop: f64,
    #[pyo3(from_py_with = crate::args::points)] points: usize,
    model: Option<&str>,
    options: Option<&Bound<'_, PyDict>>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyAmplitude> {
    guard(|| {
        let spec = amplitude_options(
            &params,
            vary,
            start,
            stop,
            points,
            model,
            options,
            Face::Python,
        )?;
        let total = 2 * spec.axis.points;
        let s = crate::call::long(py, progress, total, errors::basin, move |ctl| {
            amplitude_sweep(&spec, &|d, _| ctl.tick(d))
        })?;
        Ok(PyAmplitude { s })
    })
}
