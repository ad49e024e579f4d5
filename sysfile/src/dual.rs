//! Numbers an expression is evaluated over: `f64`, and hyper-dual numbers for exact first and
//! second derivatives (forward mode, no finite differences).

/// What an expression needs of a number: the arithmetic and the file format's functions.
pub trait Scalar: Copy {
    /// A constant (zero derivatives).
    fn constant(v: f64) -> Self;
    /// The value part.
    fn re(self) -> f64;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    fn neg(self) -> Self;
    /// `self^n` for a whole constant `n`.
    fn powi(self, n: i32) -> Self;
    /// `self^c` for a constant `c`.
    fn powc(self, c: f64) -> Self;
    /// `self^o`, both variable.
    fn pow(self, o: Self) -> Self;
    /// `g(self)` given `g`, `g'` and `g''` at the value.
    fn chain(self, g: f64, g1: f64, g2: f64) -> Self;
    fn atan2(self, o: Self) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn constant(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self + o
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self - o
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self * o
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self / o
    }
    #[inline(always)]
    fn neg(self) -> Self {
        -self
    }
    #[inline(always)]
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
    #[inline(always)]
    fn powc(self, c: f64) -> Self {
        self.powf(c)
    }
    #[inline(always)]
    fn pow(self, o: Self) -> Self {
        self.powf(o)
    }
    #[inline(always)]
    fn chain(self, g: f64, _g1: f64, _g2: f64) -> Self {
        g
    }
    #[inline(always)]
    fn atan2(self, o: Self) -> Self {
        f64::atan2(self, o)
    }
}

/// A hyper-dual number `a + b·ε₁ + c·ε₂ + d·ε₁ε₂` with `ε₁² = ε₂² = 0`: evaluating `L` at
/// `x + ε₁·v + ε₂·w` gives `L(x)`, `∇L·v`, `∇L·w` and `vᵀ∇²L·w` exactly (Fike & Alonso,
/// "The development of hyper-dual numbers for exact second-derivative calculations",
/// AIAA 2011-886).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperDual {
    pub re: f64,
    pub e1: f64,
    pub e2: f64,
    pub e12: f64,
}

impl HyperDual {
    /// `re + e1·ε₁ + e2·ε₂`.
    pub fn new(re: f64, e1: f64, e2: f64) -> Self {
        HyperDual {
            re,
            e1,
            e2,
            e12: 0.0,
        }
    }
}

impl Scalar for HyperDual {
    fn constant(v: f64) -> Self {
        HyperDual::new(v, 0.0, 0.0)
    }
    fn re(self) -> f64 {
        self.re
    }
    fn add(self, o: Self) -> Self {
        HyperDual {
            re: self.re + o.re,
            e1: self.e1 + o.e1,
            e2: self.e2 + o.e2,
            e12: self.e12 + o.e12,
        }
    }
    fn sub(self, o: Self) -> Self {
        self.add(o.neg())
    }
    fn mul(self, o: Self) -> Self {
        HyperDual {
            re: self.re * o.re,
            e1: self.re * o.e1 + self.e1 * o.re,
            e2: self.re * o.e2 + self.e2 * o.re,
            e12: self.re * o.e12 + self.e1 * o.e2 + self.e2 * o.e1 + self.e12 * o.re,
        }
    }
    fn div(self, o: Self) -> Self {
        let r = 1.0 / o.re;
        self.mul(o.chain(r, -r * r, 2.0 * r * r * r))
    }
    fn neg(self) -> Self {
        HyperDual {
            re: -self.re,
            e1: -self.e1,
            e2: -self.e2,
            e12: -self.e12,
        }
    }
    fn powi(self, n: i32) -> Self {
        let a = self.re;
        let nf = f64::from(n);
        let g1 = if n == 0 { 0.0 } else { nf * a.powi(n - 1) };
        let g2 = if n == 0 || n == 1 {
            0.0
        } else {
            nf * (nf - 1.0) * a.powi(n - 2)
        };
        self.chain(a.powi(n), g1, g2)
    }
    fn powc(self, c: f64) -> Self {
        let a = self.re;
        self.chain(
            a.powf(c),
            c * a.powf(c - 1.0),
            c * (c - 1.0) * a.powf(c - 2.0),
        )
    }
    fn pow(self, o: Self) -> Self {
        // a^b = exp(b·ln a)
        let ln = self.chain(self.re.ln(), 1.0 / self.re, -1.0 / (self.re * self.re));
        let p = o.mul(ln);
        let e = p.re.exp();
        p.chain(e, e, e)
    }
    fn chain(self, g: f64, g1: f64, g2: f64) -> Self {
        HyperDual {
            re: g,
            e1: g1 * self.e1,
            e2: g1 * self.e2,
            e12: g1 * self.e12 + g2 * self.e1 * self.e2,
        }
    }
    fn atan2(self, o: Self) -> Self {
        // atan2(y, x) = θ with dθ = (x·dy − y·dx)/(x² + y²); second order through the quotient.
        let (y, x) = (self, o);
        let r2 = x.mul(x).add(y.mul(y));
        // Exact: d θ along ε₁ is (x·y₁ − y·x₁)/r²; build θ as a hyper-dual from its parts.
        let t1 = (x.re * y.e1 - y.re * x.e1) / r2.re;
        let t2 = (x.re * y.e2 - y.re * x.e2) / r2.re;
        // Second mixed derivative: differentiate t1 along ε₂.
        let n1 = HyperDual {
            re: x.re * y.e1 - y.re * x.e1,
            e1: 0.0,
            e2: x.e2 * y.e1 + x.re * y.e12 - y.e2 * x.e1 - y.re * x.e12,
            e12: 0.0,
        };
        let d = r2;
        let t12 = (n1.e2 * d.re - n1.re * d.e2) / (d.re * d.re);
        HyperDual {
            re: f64::atan2(y.re, x.re),
            e1: t1,
            e2: t2,
            e12: t12,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{Expr, Sym};

    /// `∂f/∂a`, `∂f/∂b` and `∂²f/∂a∂b` of `src` at `(a, b)` by hyper-dual evaluation.
    fn derivatives(src: &str, a: f64, b: f64) -> (f64, f64, f64) {
        let c = Expr::parse(src)
            .unwrap()
            .compile(
                |n| match n {
                    "a" => Some(Sym::State(0)),
                    "b" => Some(Sym::State(1)),
                    _ => None,
                },
                &[],
            )
            .unwrap();
        let x = [HyperDual::new(a, 1.0, 0.0), HyperDual::new(b, 0.0, 1.0)];
        let v = c.eval(&x, &[], HyperDual::constant(0.0));
        (v.e1, v.e2, v.e12)
    }

    #[test]
    fn every_function_differentiates_exactly() {
        let (a, b) = (0.7f64, 1.3f64);
        // (expression, ∂/∂a, ∂/∂b, ∂²/∂a∂b), written by hand.
        let cases: [(&str, f64, f64, f64); 9] = [
            (
                "sin(a*b)",
                b * (a * b).cos(),
                a * (a * b).cos(),
                (a * b).cos() - a * b * (a * b).sin(),
            ),
            ("cos(a)*b", -a.sin() * b, a.cos(), -a.sin()),
            (
                "tan(a)*b^2",
                b * b / (a.cos() * a.cos()),
                2.0 * b * a.tan(),
                2.0 * b / (a.cos() * a.cos()),
            ),
            (
                "exp(a*b)",
                b * (a * b).exp(),
                a * (a * b).exp(),
                (1.0 + a * b) * (a * b).exp(),
            ),
            ("ln(a*b)", 1.0 / a, 1.0 / b, 0.0),
            (
                "sqrt(a*b)",
                0.5 * (b / a).sqrt(),
                0.5 * (a / b).sqrt(),
                0.25 / (a * b).sqrt(),
            ),
            (
                "atan2(b, a)",
                -b / (a * a + b * b),
                a / (a * a + b * b),
                (b * b - a * a) / (a * a + b * b).powi(2),
            ),
            (
                "pow(a, b)",
                b * a.powf(b - 1.0),
                a.powf(b) * a.ln(),
                a.powf(b - 1.0) * (1.0 + b * a.ln()),
            ),
            ("a/b", 1.0 / b, -a / (b * b), -1.0 / (b * b)),
        ];
        for (src, da, db, dab) in cases {
            let (ea, eb, eab) = derivatives(src, a, b);
            for (got, want, what) in [(ea, da, "∂/∂a"), (eb, db, "∂/∂b"), (eab, dab, "∂²/∂a∂b")]
            {
                assert!(
                    (got - want).abs() <= 1e-14 * (1.0 + want.abs()),
                    "{src} {what}: {got} vs {want}"
                );
            }
        }
    }
}
