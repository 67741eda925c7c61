//! Event functions and root location on the dense output.

/// Which sign changes of `g` count as an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// `g` goes from negative to non-negative.
    Rising,
    /// `g` goes from positive to non-positive.
    Falling,
    /// Either.
    #[default]
    Both,
}

type EventFn<'a> = Box<dyn Fn(f64, &[f64]) -> f64 + 'a>;

/// An event function `g(t, x)`, located where it changes sign.
///
/// Sign changes are detected between the ends of each accepted step (two roots inside one
/// step cancel and are missed: limit `h_max` if that matters) and the root is then located
/// on the dense output with Brent's method to about 1e-13 in `t` (relative to `max(1, |t|)`).
/// A root at the initial time is not reported. A terminal event stops the integration at the
/// root with the dense-output state there.
pub struct Event<'a> {
    pub(crate) g: EventFn<'a>,
    pub(crate) direction: Direction,
    pub(crate) terminal: bool,
}

impl<'a> Event<'a> {
    /// A non-terminal event on every sign change of `g`.
    pub fn new(g: impl Fn(f64, &[f64]) -> f64 + 'a) -> Self {
        Self {
            g: Box::new(g),
            direction: Direction::Both,
            terminal: false,
        }
    }

    /// Only count sign changes in `direction`.
    pub fn direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Stop the integration at this event.
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }
}

impl std::fmt::Debug for Event<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// Brent's method (zeroin): a root of `f` in the bracket between `a` and `b`, given
/// `fa = f(a)` and `fb = f(b)` of opposite signs (or one of them zero). Works for `a > b`
/// too. The bracket is shrunk until it is below `2ε|x| + xtol/2`; at most 200 iterations.
///
/// ## Reference
/// R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall 1973, ch. 4.
pub fn brent(
    mut f: impl FnMut(f64) -> f64,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    xtol: f64,
) -> f64 {
    if fb == 0.0 {
        return b;
    }
    if fa == 0.0 {
        return a;
    }
    let (mut a, mut fa, mut b, mut fb) = (a, fa, b, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    b
}

/// An event's root on `[a, b]` to 1e-13 relative (Brent).
pub(crate) fn locate_root(f: impl FnMut(f64) -> f64, a: f64, fa: f64, b: f64, fb: f64) -> f64 {
    let xtol = 1e-13 * a.abs().max(b.abs()).max(1.0);
    brent(f, (a, fa), (b, fb), xtol)
}
