//! Forward-mode dual numbers, nestable (`Dual<Dual<f64>>`), for exact first and second
//! derivatives in the first-principles derivation.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real scalar that the kinematics can be written in: `f64` or a (nested) [`Dual`].
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + std::fmt::Debug
{
    /// A constant.
    fn cst(v: f64) -> Self;
    /// The real (innermost value) part, for pivoting.
    fn re(self) -> f64;
    /// sin x.
    fn sin(self) -> Self;
    /// cos x.
    fn cos(self) -> Self;
    /// sinh x.
    fn sinh(self) -> Self;
    /// cosh x.
    fn cosh(self) -> Self;
    /// √x.
    fn sqrt(self) -> Self;
    /// arsinh x.
    fn asinh(self) -> Self;
}

impl Scalar for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn re(self) -> f64 {
        self
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn sinh(self) -> Self {
        f64::sinh(self)
    }
    fn cosh(self) -> Self {
        f64::cosh(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn asinh(self) -> Self {
        f64::asinh(self)
    }
}

/// a + b ε with ε² = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<T> {
    /// Value.
    pub v: T,
    /// Derivative (coefficient of ε).
    pub e: T,
}

impl<T: Scalar> Dual<T> {
    /// v + e ε.
    pub fn new(v: T, e: T) -> Self {
        Dual { v, e }
    }
}

impl<T: Scalar> Add for Dual<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual::new(self.v + o.v, self.e + o.e)
    }
}
impl<T: Scalar> Sub for Dual<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual::new(self.v - o.v, self.e - o.e)
    }
}
impl<T: Scalar> Mul for Dual<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual::new(self.v * o.v, self.v * o.e + self.e * o.v)
    }
}
impl<T: Scalar> Div for Dual<T> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        Dual::new(q, (self.e - q * o.e) / o.v)
    }
}
impl<T: Scalar> Neg for Dual<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual::new(-self.v, -self.e)
    }
}

impl<T: Scalar> Scalar for Dual<T> {
    fn cst(v: f64) -> Self {
        Dual::new(T::cst(v), T::cst(0.0))
    }
    fn re(self) -> f64 {
        self.v.re()
    }
    fn sin(self) -> Self {
        Dual::new(self.v.sin(), self.e * self.v.cos())
    }
    fn cos(self) -> Self {
        Dual::new(self.v.cos(), -(self.e * self.v.sin()))
    }
    fn sinh(self) -> Self {
        Dual::new(self.v.sinh(), self.e * self.v.cosh())
    }
    fn cosh(self) -> Self {
        Dual::new(self.v.cosh(), self.e * self.v.sinh())
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        Dual::new(r, self.e / (T::cst(2.0) * r))
    }
    fn asinh(self) -> Self {
        let d = (T::cst(1.0) + self.v * self.v).sqrt();
        Dual::new(self.v.asinh(), self.e / d)
    }
}

/// Solve the small dense system `a x = b` (row-major n×n) by Gaussian elimination with
/// partial pivoting on the real parts. Returns `None` if a pivot vanishes.
pub fn solve<S: Scalar>(n: usize, a: &mut [S], b: &mut [S]) -> Option<()> {
    for k in 0..n {
        let (piv, max) = (k..n)
            .map(|i| (i, a[i * n + k].re().abs()))
            .fold((k, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if max < 1e-300 {
            return None;
        }
        if piv != k {
            for j in 0..n {
                a.swap(k * n + j, piv * n + j);
            }
            b.swap(k, piv);
        }
        for i in k + 1..n {
            let f = a[i * n + k] / a[k * n + k];
            for j in k..n {
                a[i * n + j] = a[i * n + j] - f * a[k * n + j];
            }
            b[i] = b[i] - f * b[k];
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s = s - a[k * n + j] * b[j];
        }
        b[k] = s / a[k * n + k];
    }
    Some(())
}
