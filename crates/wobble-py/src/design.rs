//! `wobble.design` and `wobble.hopf`: the best gains over speed (as `wobble design`) and
//! the Hopf normal form of the delayed skater (as `wobble hopf`).

use crate::cols::Cols;
use crate::declared::options_from;
use crate::errors::{self, guard, AnalysisError, ParamError};
use crate::params::PyParams;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use wobble::design::{
    design_over_speed, highest_speed_chart_with, ChartMethod, ChartOptions, DesignError,
    DesignOptions, DesignSettings, HighestSpeedChart,
};
use wobble::options::Face;
use wobble::orbits::{orbit_parameter, skater_normal_form_here, skater_normal_forms, Criticality};
use wobble::report_json::num;

fn design_err(e: DesignError) -> PyErr {
    match e {
        DesignError::Exec(_) | DesignError::Param { .. } | DesignError::Axis(_) => errors::param(e),
        DesignError::Option { .. } => errors::param(e),
        _ => AnalysisError::new_err(e.to_string()),
    }
}

/// Refuse a model variant the analysis does not take, in the library's words
/// ([`wobble::capability::require`]).
fn require(params: &PyParams, analysis: wobble::capability::Analysis) -> PyResult<()> {
    wobble::capability::require(analysis, params.model, &params.p).map_err(errors::param)
}

/// design(params, threads=None, options=None) -> dict of arrays
///
/// At each speed (the declared option `speeds`, as `wobble design --speeds`) the gains that
/// maximise the delay margin and the area of the gains stable up to the rider's τ: the
/// arrays V, P, D, p_tilde, d_tilde, delay_margin [s], margin_ratio, region_area,
/// region_open, r, P_c, tau_max (NaN where `--json` has null) and evaluations, in the
/// order of `wobble design --json`'s "speeds". `options` are the declared keywords
/// (`wobble::design::DesignSettings`, margins in % as the CLI's).
#[pyfunction]
#[pyo3(signature = (params, threads=None, options=None))]
pub fn design<'py>(
    py: Python<'py>,
    params: PyRef<'py, PyParams>,
    #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        require(&params, wobble::capability::Analysis::Design)?;
        let settings: DesignSettings = options_from(options, Face::Python)?;
        let mut o = DesignOptions::new(params.p, settings.speed_axis()).map_err(design_err)?;
        o.search = settings.search();
        o.threads = threads;
        o.validate().map_err(design_err)?;
        let n = o.speeds.points;
        // boxed: the error is large for a closure's result (clippy::result_large_err)
        let rows = crate::call::long(
            py,
            None,
            n,
            |e: Box<_>| design_err(*e),
            move |_| design_over_speed(&o).map_err(Box::new),
        )?;
        let c = Cols::new(py);
        let col = |f: &dyn Fn(&wobble::design::SpeedDesign) -> f64| -> Vec<f64> {
            rows.iter().map(f).collect()
        };
        c.put("V", col(&|d| d.V))?;
        c.put("P", col(&|d| d.P))?;
        c.put("D", col(&|d| d.D))?;
        c.put("p_tilde", col(&|d| d.p_tilde))?;
        c.put("d_tilde", col(&|d| d.d_tilde))?;
        c.put("delay_margin", col(&|d| d.delay_margin))?;
        c.put("margin_ratio", col(&|d| d.margin_ratio))?;
        c.put("region_area", col(&|d| d.region_area))?;
        c.put("region_open", rows.iter().map(|d| d.region_open).collect())?;
        c.put("r", col(&|d| d.r))?;
        c.put("P_c", col(&|d| d.P_c))?;
        c.put("tau_max", col(&|d| d.tau_max))?;
        c.put(
            "evaluations",
            rows.iter().map(|d| d.evaluations as u64).collect(),
        )?;
        Ok(c.d)
    })
}

/// The highest-speed chart of `wobble design --x … --y …`: per board the highest speed up
/// to which the rider keeps the delay margin asked for.
#[pyclass(module = "wobble", name = "DesignChart", frozen)]
pub struct PyDesignChart {
    c: HighestSpeedChart,
}

#[pymethods]
impl PyDesignChart {
    /// The board or stance parameter on the horizontal axis.
    #[getter]
    fn x_key(&self) -> &str {
        &self.c.options.x.key
    }
    /// The parameter on the vertical axis.
    #[getter]
    fn y_key(&self) -> &str {
        &self.c.options.y.key
    }
    /// Horizontal axis values (SI units of `x_key`; κ in degrees), shape (len(x),).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.c.options.x.values())
    }
    /// Vertical axis values, shape (len(y),).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.c.options.y.values())
    }
    /// The highest speed [m/s] up to which the margin holds at every speed from
    /// `speed_min` (float64, NaN where it fails at `speed_min` already; `speed_max` where it
    /// never fails), shape (len(y), len(x)): design_chart.csv's `highest_speed`.
    #[getter]
    fn highest_speed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let o = &self.c.options;
        crate::convert::array2(py, o.y.points, o.x.points, self.c.speed.clone())
    }
    /// "r-scaling" (undamped boards: exact up to the bisection) or "speed-scan" (damped
    /// trucks: the last of `speed_points` speeds that kept the margin, within one step).
    #[getter]
    fn method(&self) -> &'static str {
        match self.c.method {
            ChartMethod::RScaling => "r-scaling",
            _ => "speed-scan",
        }
    }
    /// The delay margin asked for, (1 + margin/100) τ [s].
    #[getter]
    fn target_margin(&self) -> f64 {
        self.c.target_margin
    }
    /// The lowest speed considered [m/s].
    #[getter]
    fn speed_min(&self) -> f64 {
        self.c.options.speed_min
    }
    /// The highest speed considered [m/s].
    #[getter]
    fn speed_max(&self) -> f64 {
        self.c.options.speed_max
    }
    /// The board's own point and its highest speed: (x, y, speed) (speed NaN: none).
    #[getter]
    fn current(&self) -> (f64, f64, f64) {
        self.c.current
    }
    /// The chart's part of `wobble design --x … --y … --json` ("chart"): x, y, speed_min,
    /// speed_max, fraction, target_margin, current, method, speed_points,
    /// inverse_r_intervals, target_tau_tilde (NaN as None).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        // the fields of wobble-report's `chart_metadata` (not a dependency of this crate)
        let c = &self.c;
        let o = &c.options;
        let v = serde_json::json!({
            "x": o.x,
            "y": o.y,
            "speed_min": o.speed_min,
            "speed_max": o.speed_max,
            "fraction": o.fraction,
            "target_margin": c.target_margin,
            "current": {"x": num(c.current.0), "y": num(c.current.1),
                        "highest_speed": num(c.current.2)},
            "method": c.method,
            "speed_points": match c.method {
                ChartMethod::SpeedScan => serde_json::json!(o.speed_points),
                _ => serde_json::Value::Null,
            },
            "inverse_r_intervals": c.set.as_ref().map(|s| &s.intervals),
            "target_tau_tilde": c.set.as_ref().map(|s| s.target_tilde),
        });
        crate::convert::to_py(py, &v)
    }
    fn __repr__(&self) -> String {
        let o = &self.c.options;
        format!(
            "DesignChart(x={:?} × {}, y={:?} × {}, method={:?}, target_margin={:.4} s)",
            o.x.key,
            o.x.points,
            o.y.key,
            o.y.points,
            self.method(),
            self.c.target_margin
        )
    }
}

/// design_chart(params, x, y, threads=None, progress=None, options=None) -> DesignChart.
/// See `help(wobble.design_chart)`; `options` are the declared keywords
/// (`wobble::design::DesignSettings`).
#[pyfunction]
#[pyo3(signature = (params, x, y, threads=None, progress=None, options=None))]
pub fn design_chart(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    progress: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyDesignChart> {
    guard(|| {
        require(&params, wobble::capability::Analysis::Design)?;
        // the checks and the options of `wobble design --x --y`, in its order
        let settings: DesignSettings = options_from(options, Face::Python)?;
        let speeds_axis = settings.speed_axis();
        let mut o = DesignOptions::new(params.p, speeds_axis.clone()).map_err(design_err)?;
        o.search = settings.search();
        o.threads = crate::call::threads(threads)?;
        o.validate().map_err(design_err)?;
        let mut c = ChartOptions::new(
            params.p,
            crate::args::axis("x", x)?,
            crate::args::axis("y", y)?,
            speeds_axis.min.max(0.0),
            speeds_axis.max,
        )
        .map_err(design_err)?;
        c.fraction = settings.fraction();
        c.speed_points = speeds_axis.points;
        c.search = o.search;
        c.threads = o.threads;
        c.validate().map_err(design_err)?;
        let total = match c.method() {
            ChartMethod::RScaling => c.r_scan,
            _ => c.x.points * c.y.points + 1,
        };
        let chart = crate::call::long(
            py,
            progress,
            total,
            |e: Box<_>| design_err(*e),
            move |ctl| highest_speed_chart_with(&c, &|done, _| ctl.tick(done)).map_err(Box::new),
        )?;
        Ok(PyDesignChart { c: chart })
    })
}

fn criticality(c: Criticality) -> &'static str {
    match c {
        Criticality::Supercritical => "supercritical",
        Criticality::Subcritical => "subcritical",
        _ => "undetermined",
    }
}

/// hopf(params, param, lo=None, hi=None, options=None) -> list[dict]
///
/// The Hopf normal form at every Hopf point of the delayed skater for `param` ("P", "D" or
/// "V") in [lo, hi] (a scan of the declared option `scan`'s samples), or at `params` itself when lo and hi are
/// None (which must then be a Hopf point; undamped only): dicts as `wobble hopf --json`'s
/// "hopf_points" — parameter, value, omega [rad/s], period [s], crossing_speed, d_tilde,
/// c1 {re, im}, lyapunov_coefficient ℓ₁ [1/rad²] (< 0 supercritical), criticality, kappa
/// (Δparam ≈ κ A²), amplitude_law, null_residual.
#[pyfunction]
#[pyo3(signature = (params, param, lo=None, hi=None, options=None))]
pub fn hopf<'py>(
    py: Python<'py>,
    params: PyRef<'py, PyParams>,
    param: &str,
    lo: Option<f64>,
    hi: Option<f64>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyList>> {
    guard(|| {
        require(&params, wobble::capability::Analysis::Hopf)?;
        let opts: wobble::orbits::HopfOptions =
            crate::declared::options_from(options, wobble::options::Face::Python)?;
        let scan = opts.scan;
        let which = orbit_parameter(param).map_err(errors::orbit)?;
        let p = params.p;
        let range = match (lo, hi) {
            (Some(a), Some(b)) => Some((a, b)),
            (None, None) => None,
            _ => {
                return Err(ParamError::new_err(
                    "lo/hi: give both ends of the range, or neither (params is a Hopf point)",
                ))
            }
        };
        let points = crate::call::long(py, None, scan, errors::orbit, move |_| match range {
            Some((a, b)) => skater_normal_forms(&p, which, a, b, scan),
            None => skater_normal_form_here(&p, which).map(|h| vec![h]),
        })?;
        let out = PyList::empty(py);
        for h in &points {
            let d = PyDict::new(py);
            d.set_item("parameter", h.param.key())?;
            d.set_item("value", h.value)?;
            d.set_item("omega", h.omega)?;
            d.set_item("period", h.period)?;
            d.set_item("crossing_speed", h.crossing_speed)?;
            d.set_item("d_tilde", h.d_tilde)?;
            let c1 = PyDict::new(py);
            c1.set_item("re", h.c1.0)?;
            c1.set_item("im", h.c1.1)?;
            d.set_item("c1", c1)?;
            d.set_item("lyapunov_coefficient", h.lyapunov_coefficient)?;
            d.set_item("criticality", criticality(h.criticality))?;
            d.set_item("kappa", h.kappa)?;
            // the same text as wobble-report's normal_form_json
            d.set_item(
                "amplitude_law",
                format!(
                    "max|φ| ≈ √(({} − {})/{:.6e}) rad",
                    h.param.key(),
                    h.value,
                    h.kappa
                ),
            )?;
            d.set_item("null_residual", h.null_residual)?;
            out.append(d)?;
        }
        Ok(out)
    })
}
