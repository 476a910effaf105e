//! The Method of Moving Asymptotes (Svanberg 1987) for one inequality constraint, with the
//! asymptote update, move limits and approximation terms of Svanberg's `mmasub` (2007 note "MMA
//! and GCMMA", a0 = 1, a = 0, c = 1000, d = 1). The convex separable subproblem is solved by its
//! dual (Svanberg 1987, section 5), a concave function of the one multiplier lambda: x(lambda)
//! in closed form per variable, lambda by bisection on the dual gradient.

/// Asymptote and approximation parameters of `mmasub`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MmaOptions {
    /// Initial asymptote distance, as a fraction of xmax - xmin.
    pub asyinit: f64,
    /// Asymptote expansion when a variable keeps its direction, and contraction when it
    /// oscillates.
    pub asyincr: f64,
    pub asydecr: f64,
    /// The bounds alpha, beta stay this fraction of the way from the asymptotes to x.
    pub albefa: f64,
    /// Regularization of the approximation terms (`raa0`).
    pub raa0: f64,
    /// Linear and quadratic cost of the elastic variable y of the constraint.
    pub c: f64,
    pub d: f64,
}

impl Default for MmaOptions {
    /// Svanberg's defaults: asyinit 0.5, asyincr 1.2, asydecr 0.7, albefa 0.1, raa0 1e-5,
    /// c 1000, d 1.
    fn default() -> Self {
        MmaOptions { asyinit: 0.5, asyincr: 1.2, asydecr: 0.7, albefa: 0.1, raa0: 1e-5, c: 1000.0, d: 1.0 }
    }
}

/// Relative width of the multiplier bracket at which the dual bisection stops.
const DUAL_TOLERANCE: f64 = 1e-12;

/// Bisection steps at most (the bracket halves each time).
const DUAL_MAX_STEPS: usize = 200;

/// The state of MMA between iterations: the last two iterates and the asymptotes, over the
/// variables with `design[e]` (the others are left as they are). Variables lie in [0, 1].
#[derive(Debug, Clone)]
pub struct Mma {
    options: MmaOptions,
    design: Vec<bool>,
    iteration: usize,
    xold1: Vec<f64>,
    xold2: Vec<f64>,
    low: Vec<f64>,
    upp: Vec<f64>,
}

/// The objective and constraint at the current design: f0's gradient, and the constraint
/// f1(x) <= 0 with its gradient.
pub struct MmaPoint<'a> {
    pub df0dx: &'a [f64],
    pub f1: f64,
    pub df1dx: &'a [f64],
}

impl Mma {
    /// MMA over the variables `design[e]` with `options`.
    pub fn new(design: &[bool], options: MmaOptions) -> Mma {
        let n = design.len();
        Mma {
            options,
            design: design.to_vec(),
            iteration: 0,
            xold1: Vec::new(),
            xold2: Vec::new(),
            low: vec![0.0; n],
            upp: vec![1.0; n],
        }
    }

    /// One MMA step from `x`: moves every design variable by at most `move_limit` and returns
    /// the minimizer of the convex approximation of min f0 s.t. f1 <= 0 within [0, 1].
    pub fn update(&mut self, x: &[f64], point: &MmaPoint, move_limit: f64) -> Vec<f64> {
        let o = self.options;
        self.iteration += 1;
        let vars: Vec<usize> = (0..x.len()).filter(|&e| self.design[e]).collect();
        // Asymptotes (xmax - xmin = 1).
        for &e in &vars {
            if self.iteration <= 2 {
                self.low[e] = x[e] - o.asyinit;
                self.upp[e] = x[e] + o.asyinit;
            } else {
                let trend = (x[e] - self.xold1[e]) * (self.xold1[e] - self.xold2[e]);
                let gamma = if trend < 0.0 {
                    o.asydecr
                } else if trend > 0.0 {
                    o.asyincr
                } else {
                    1.0
                };
                self.low[e] = (x[e] - gamma * (self.xold1[e] - self.low[e])).clamp(x[e] - 10.0, x[e] - 0.01);
                self.upp[e] = (x[e] + gamma * (self.upp[e] - self.xold1[e])).clamp(x[e] + 0.01, x[e] + 10.0);
            }
        }
        // Bounds, and the coefficients p, q of f0 and f1.
        let mut terms = Vec::with_capacity(vars.len());
        let mut b = -point.f1;
        for &e in &vars {
            let (l, u, xe) = (self.low[e], self.upp[e], x[e]);
            let alpha = (l + o.albefa * (xe - l)).max(xe - move_limit).max(0.0);
            let beta = (u - o.albefa * (u - xe)).min(xe + move_limit).min(1.0);
            let pq = |g: f64| {
                let (pos, neg) = (g.max(0.0), (-g).max(0.0));
                ((u - xe).powi(2) * (1.001 * pos + 0.001 * neg + o.raa0), (xe - l).powi(2) * (0.001 * pos + 1.001 * neg + o.raa0))
            };
            let (p0, q0) = pq(point.df0dx[e]);
            let (p1, q1) = pq(point.df1dx[e]);
            b += p1 / (u - xe) + q1 / (xe - l);
            terms.push(Term { e, l, u, alpha, beta, p0, q0, p1, q1 });
        }
        let lambda = dual_multiplier(&terms, b, &o);
        let mut x_new = x.to_vec();
        for t in &terms {
            x_new[t.e] = t.minimizer(lambda);
        }
        self.xold2 = std::mem::replace(&mut self.xold1, x.to_vec());
        x_new
    }
}

/// One variable of the subproblem: asymptotes, bounds and approximation coefficients.
struct Term {
    e: usize,
    l: f64,
    u: f64,
    alpha: f64,
    beta: f64,
    p0: f64,
    q0: f64,
    p1: f64,
    q1: f64,
}

impl Term {
    /// The minimizer over [alpha, beta] of (p0 + lambda p1) / (u - x) + (q0 + lambda q1) / (x - l).
    fn minimizer(&self, lambda: f64) -> f64 {
        let (p, q) = ((self.p0 + lambda * self.p1).sqrt(), (self.q0 + lambda * self.q1).sqrt());
        ((p * self.l + q * self.u) / (p + q)).clamp(self.alpha, self.beta)
    }

    /// The constraint approximation's term at `x`.
    fn constraint(&self, x: f64) -> f64 {
        self.p1 / (self.u - x) + self.q1 / (x - self.l)
    }
}

/// The multiplier maximizing the dual: the root of its gradient g(x(lambda)) - b - y(lambda),
/// which falls monotonically, with y(lambda) = max(0, (lambda - c) / d) the elastic variable.
fn dual_multiplier(terms: &[Term], b: f64, o: &MmaOptions) -> f64 {
    let gradient = |lambda: f64| {
        let g: f64 = terms.iter().map(|t| t.constraint(t.minimizer(lambda))).sum();
        g - b - ((lambda - o.c) / o.d).max(0.0)
    };
    if gradient(0.0) <= 0.0 {
        return 0.0;
    }
    let mut hi = 1.0;
    while gradient(hi) > 0.0 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..DUAL_MAX_STEPS {
        if hi - lo <= DUAL_TOLERANCE * hi {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if gradient(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
