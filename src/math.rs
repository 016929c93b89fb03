//! Shared maths of every stage: the 2D vector type, scalar root finders (no allocation,
//! deterministic), linear interpolation of sampled curves and peak finding. Depends on nothing
//! else in the crate.

use nalgebra::Vector2;

/// A 2D vector in metres or newtons.
pub type Vec2 = Vector2<f64>;

/// Brent's method on a bracket [a, b] with f(a), f(b) of opposite sign (or zero).
/// `f` may fail (return `None`), which aborts the search. Returns x with |bracket| < `xtol`.
pub fn brent<F>(mut f: F, a: f64, b: f64, fa: f64, fb: f64, xtol: f64) -> Option<f64>
where
    F: FnMut(f64) -> Option<f64>,
{
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if fa.signum() == fb.signum() {
        return None;
    }
    if fa.abs() < fb.abs() {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
    }
    let mut c = a;
    let mut fc = fa;
    let mut mflag = true;
    let mut d = 0.0;
    for _ in 0..200 {
        if fb == 0.0 || (b - a).abs() < xtol {
            return Some(b);
        }
        let mut s = if fa != fc && fb != fc {
            a * fb * fc / ((fa - fb) * (fa - fc))
                + b * fa * fc / ((fb - fa) * (fb - fc))
                + c * fa * fb / ((fc - fa) * (fc - fb))
        } else {
            b - fb * (b - a) / (fb - fa)
        };
        let q = (3.0 * a + b) / 4.0;
        let out = !((s > q.min(b)) && (s < q.max(b)));
        if out
            || (mflag && (s - b).abs() >= (b - c).abs() / 2.0)
            || (!mflag && (s - b).abs() >= (c - d).abs() / 2.0)
            || (mflag && (b - c).abs() < xtol)
            || (!mflag && (c - d).abs() < xtol)
        {
            s = (a + b) / 2.0;
            mflag = true;
        } else {
            mflag = false;
        }
        let fs = f(s)?;
        d = c;
        c = b;
        fc = fb;
        if fa.signum() != fs.signum() {
            b = s;
            fb = fs;
        } else {
            a = s;
            fa = fs;
        }
        if fa.abs() < fb.abs() {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut fa, &mut fb);
        }
    }
    Some(b)
}

/// One probe of [`locate_switch`]: which side of the switch `x` is on, its value, and the
/// signed distance to the switch the caller can tell there (≥ 0 before it, ≤ 0 after it).
pub enum Probe<T> {
    /// Before the switch: the value and its (non-negative) indicator.
    Before(T, f64),
    /// After it: the value, if there is one, and its (non-positive) indicator, if known.
    After(Option<T>, Option<f64>),
}

/// An end of a [`locate_switch`] bracket: where, the value there and its indicator.
#[derive(Clone, Copy, Debug)]
pub struct Probed<T> {
    /// The position.
    pub x: f64,
    /// The value there.
    pub value: T,
    /// The signed indicator there, when known.
    pub s: Option<f64>,
}

/// Shrink a bracket `(before, after]` of a switch (a predicate that holds at `before.x` and
/// not at `after.x`) to at most `xtol`, each probe classified by `probe` exactly as a bisection
/// would classify it: the ends always straddle the switch, and the result is a bisection's to
/// within `xtol`. Where the sides carry an indicator that is continuous up to the switch and
/// vanishes there (a margin before it, minus a margin after it), the probes are placed where
/// the indicator extrapolates to zero: by the secant through the last two probes on the side
/// the last probe fell on, else by regula falsi across the bracket. The two sides may meet at
/// a kink (a contact force that vanishes before a switch and a gap that opens after it, at
/// other rates), which is why one side's secant is preferred to interpolation across.
/// - Once the estimate moves by less than `xtol`/2, the next probe goes `xtol`/2 past it to
///   the far side, which closes the bracket.
/// - Every probe stays `xtol`/2 inside the bracket.
/// - Bisection takes over after two probes that neither halved the bracket nor halved the
///   estimate's last move, where an indicator is missing or exactly zero, and after 64 probes.
///
/// Typically 4-6 probes where bisection takes log2(width/xtol), 20 from 1 mm to 1 nm.
pub fn locate_switch<T: Copy>(
    mut before: Probed<T>,
    mut after: Probed<T>,
    xtol: f64,
    mut probe: impl FnMut(f64, &Probed<T>) -> Probe<T>,
) -> (Probed<T>, Probed<T>) {
    // The probe before each end on its side (x, indicator), and where the last probe fell.
    let mut prev_before: Option<(f64, f64)> = None;
    let mut prev_after: Option<(f64, f64)> = None;
    let mut last_before: Option<bool> = None;
    let mut reference_width = after.x - before.x;
    let mut stalled = 0;
    let (mut last_estimate, mut last_change): (Option<f64>, f64) = (None, f64::INFINITY);
    let mut probes = 0;
    while after.x - before.x > xtol {
        probes += 1;
        let (a, b) = (before.x, after.x);
        let estimate = switch_estimate((&before, prev_before), (&after, prev_after), last_before)
            .filter(|_| stalled < 2 && probes < 64);
        let change = match (estimate, last_estimate) {
            (Some(e), Some(l)) => (e - l).abs(),
            _ => f64::INFINITY,
        };
        // An estimate that stopped moving is the switch to well within `xtol`: the next probe
        // goes just past it, to the far side, and closes the bracket.
        let x = match estimate {
            Some(e) if change < 0.5 * xtol => match last_before {
                Some(true) => e + 0.5 * xtol,
                _ => e - 0.5 * xtol,
            },
            Some(e) => e,
            None => 0.5 * (a + b),
        }
        .clamp(a + 0.5 * xtol, b - 0.5 * xtol);
        last_estimate = estimate;
        match probe(x, &before) {
            Probe::Before(value, s) => {
                prev_before = before.s.map(|s| (before.x, s));
                before = Probed {
                    x,
                    value,
                    s: Some(s),
                };
                last_before = Some(true);
            }
            Probe::After(value, s) => {
                prev_after = after.s.map(|s| (after.x, s));
                after = Probed {
                    x,
                    value: value.unwrap_or(after.value),
                    s: value.and(s),
                };
                last_before = Some(false);
            }
        }
        let converging = change < 0.5 * last_change;
        last_change = change;
        if after.x - before.x <= 0.5 * reference_width || converging {
            reference_width = reference_width.min(after.x - before.x);
            stalled = 0;
        } else {
            stalled += 1;
        }
    }
    (before, after)
}

/// Where [`locate_switch`]'s indicators put the switch: by the secant through the last two
/// probes on the side the last probe fell on (`last_before`), else by regula falsi across
/// the bracket; `None` without usable indicators.
fn switch_estimate<T>(
    (before, prev_before): (&Probed<T>, Option<(f64, f64)>),
    (after, prev_after): (&Probed<T>, Option<(f64, f64)>),
    last_before: Option<bool>,
) -> Option<f64> {
    let (a, b) = (before.x, after.x);
    let secant = |p: Option<(f64, f64)>, end: &Probed<T>| -> Option<f64> {
        let ((x0, s0), (x1, s1)) = (p?, (end.x, end.s?));
        let slope = (s1 - s0) / (x1 - x0);
        (slope < 0.0).then(|| x1 - s1 / slope)
    };
    // A side's indicator past zero says the switch is at that end (an indicator of exactly
    // zero says nothing: a constraint that holds as an equality on that side).
    let cross = match (before.s, after.s) {
        (Some(sa), _) if sa < 0.0 => Some(a),
        (_, Some(sb)) if sb > 0.0 => Some(b),
        (Some(sa), Some(sb)) if sa > 0.0 && sb < 0.0 => Some(a + (b - a) * sa / (sa - sb)),
        _ => None,
    };
    match last_before {
        Some(true) => secant(prev_before, before),
        Some(false) => secant(prev_after, after),
        None => None,
    }
    .filter(|x| x.is_finite())
    .or(cross)
}

/// Golden section's bracket of a maximum: a < c < d < b, with f(c) and f(d) known.
struct GoldenBracket {
    g: f64,
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    fc: f64,
    fd: f64,
}

impl GoldenBracket {
    /// The bracket [a, b] and its two inner points (their values still to be set).
    fn new(a: f64, b: f64) -> GoldenBracket {
        let g = 0.5 * (5f64.sqrt() - 1.0);
        GoldenBracket {
            g,
            a,
            b,
            c: b - g * (b - a),
            d: a + g * (b - a),
            fc: f64::NAN,
            fd: f64::NAN,
        }
    }

    fn open(&self, xtol: f64) -> bool {
        (self.b - self.a).abs() > xtol
    }

    /// Shrink the bracket away from the worse inner point: the new inner point to evaluate,
    /// and whether it is the lower one (c).
    fn shrink(&mut self) -> (f64, bool) {
        if self.fc > self.fd {
            self.b = self.d;
            self.d = self.c;
            self.fd = self.fc;
            self.c = self.b - self.g * (self.b - self.a);
            (self.c, true)
        } else {
            self.a = self.c;
            self.c = self.d;
            self.fc = self.fd;
            self.d = self.a + self.g * (self.b - self.a);
            (self.d, false)
        }
    }

    /// The new inner point's value.
    fn set(&mut self, is_c: bool, v: f64) {
        if is_c {
            self.fc = v;
        } else {
            self.fd = v;
        }
    }

    /// Whether the new inner point is the better one (the next shrink keeps it).
    fn new_is_better(&self, is_c: bool) -> bool {
        if is_c {
            self.fc > self.fd
        } else {
            self.fd >= self.fc
        }
    }

    /// The point the shrink after the next needs, if the new point (`is_c`: c) turns out the
    /// better (`better`) or not: a new c in [a, d], or a new d in [c, b].
    fn after(&self, is_c: bool, better: bool) -> f64 {
        if is_c == better {
            self.d - self.g * (self.d - self.a)
        } else {
            self.c + self.g * (self.b - self.c)
        }
    }

    fn best(&self) -> (f64, f64) {
        if self.fc > self.fd {
            (self.c, self.fc)
        } else {
            (self.d, self.fd)
        }
    }
}

/// Golden-section search for a maximum of `f` on [a, b].
pub fn golden_max<F>(mut f: F, a: f64, b: f64, xtol: f64) -> Option<(f64, f64)>
where
    F: FnMut(f64) -> Option<f64>,
{
    let mut br = GoldenBracket::new(a, b);
    br.fc = f(br.c)?;
    br.fd = f(br.d)?;
    while br.open(xtol) {
        let (x, is_c) = br.shrink();
        let v = f(x)?;
        br.set(is_c, v);
    }
    Some(br.best())
}

/// [`golden_max`] on two threads, with the same result bit for bit: it compares the same points
/// in the same order, but evaluates each point the search needs together with a guess at the
/// next one, and the first two points together. The guess is that the new point turns out as
/// the last one did (better or worse than the point kept); a right guess saves a whole
/// evaluation's wait, a wrong one costs the second thread's time. For expensive `f` (a whole
/// force-displacement curve per point).
pub fn golden_max_par<F>(f: F, a: f64, b: f64, xtol: f64) -> Option<(f64, f64)>
where
    F: Fn(f64) -> Option<f64> + Sync,
{
    let mut br = GoldenBracket::new(a, b);
    let (fc, fd) = rayon::join(|| f(br.c), || f(br.d));
    (br.fc, br.fd) = (fc?, fd?);
    // The guessed point and its value, from the last evaluation round.
    let mut guess: Option<(f64, Option<f64>)> = None;
    // Whether the last new point was the better inner one.
    let mut better = false;
    while br.open(xtol) {
        let (x, is_c) = br.shrink();
        let next = br.after(is_c, better);
        let v = match guess.take() {
            Some((gx, gv)) if gx.to_bits() == x.to_bits() => gv,
            _ => {
                let (v, gv) = rayon::join(|| f(x), || f(next));
                guess = Some((next, gv));
                v
            }
        }?;
        br.set(is_c, v);
        better = br.new_is_better(is_c);
    }
    Some(br.best())
}

/// Linear interpolation at `x` of points sorted by x, each read as (x, y) by `xy`; `None`
/// outside [first x, last x].
pub fn interpolate<T>(points: &[T], x: f64, xy: impl Fn(&T) -> (f64, f64)) -> Option<f64> {
    let (x0, y0) = xy(points.first()?);
    let (x1, y1) = xy(points.last()?);
    if x < x0 || x > x1 {
        return None;
    }
    let i = points.partition_point(|p| xy(p).0 <= x);
    if i == 0 {
        return Some(y0);
    }
    if i >= points.len() {
        return Some(y1);
    }
    let ((xa, ya), (xb, yb)) = (xy(&points[i - 1]), xy(&points[i]));
    if xb <= xa {
        return Some(yb);
    }
    Some(ya + (x - xa) / (xb - xa) * (yb - ya))
}

/// Round away the last bits of binary noise (e.g. 12.000000000000004 mm) in reported grid
/// values: to 1e-9 of the unit.
pub fn tidy(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// The first largest `y` of `(x, y)` points and where it is: `None` for no points. Ties keep the
/// earliest point, so a flat top reports where it starts.
pub fn peak(points: impl IntoIterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    for (x, y) in points {
        if best.is_none_or(|(_, b)| y > b) {
            best = Some((x, y));
        }
    }
    best
}

/// Solve the m×m system `a x = b` in place (Gaussian elimination, partial pivoting), for `m` no
/// larger than the arrays; `b` receives x. False when singular or not finite.
pub fn solve_linear<const M: usize>(a: &mut [[f64; M]; M], b: &mut [f64; M], m: usize) -> bool {
    for col in 0..m {
        let piv = (col..m)
            .max_by(|&i, &k| a[i][col].abs().total_cmp(&a[k][col].abs()))
            .unwrap_or(col);
        if a[piv][col].abs() < 1e-300 || !a[piv][col].is_finite() {
            return false;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in (col + 1)..m {
            let f = a[row][col] / a[col][col];
            for k in col..m {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    for row in (0..m).rev() {
        let mut acc = b[row];
        for k in (row + 1)..m {
            acc -= a[row][k] * b[k];
        }
        b[row] = acc / a[row][row];
    }
    b[..m].iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Locate the switch at `r` in (0, 1] to 1e-9 with the indicators `before` and `after` (None:
    /// none known there): the bracket and the number of probes.
    fn switch_at(
        r: f64,
        before: impl Fn(f64) -> f64,
        after: impl Fn(f64) -> Option<f64>,
    ) -> (f64, f64, usize) {
        let mut probes = 0;
        let (lo, hi) = locate_switch(
            Probed {
                x: 0.0,
                value: (),
                s: Some(before(0.0)),
            },
            Probed {
                x: 1.0,
                value: (),
                s: after(1.0),
            },
            1e-9,
            |x, _| {
                probes += 1;
                if x <= r {
                    Probe::Before((), before(x))
                } else {
                    Probe::After(Some(()), after(x))
                }
            },
        );
        (lo.x, hi.x, probes)
    }

    #[test]
    fn a_switch_at_a_kink_is_located_in_a_few_probes() {
        let r = 0.313_7;
        // A contact force that vanishes at one rate before, a gap that opens at another after.
        let (lo, hi, probes) = switch_at(r, |x| 5.0 * (r - x), |x| Some(1.3 * (r - x)));
        assert!(lo <= r && r < hi && hi - lo <= 1e-9, "({lo}, {hi}]");
        assert!(probes <= 8, "{probes} probes, bisection takes 30");
        // A margin that vanishes like a square root (a fold) on one side.
        let (lo, hi, probes) = switch_at(r, |x| (r - x).sqrt(), |x| Some(2.0 * (r - x)));
        assert!(lo <= r && r < hi && hi - lo <= 1e-9, "({lo}, {hi}]");
        assert!(probes <= 12, "{probes} probes");
        // A margin a little negative just before the switch (within a feasibility tolerance).
        let (lo, hi, _) = switch_at(r, |x| (r - x) - 1e-12, |x| Some(r - x));
        assert!(lo <= r && r < hi && hi - lo <= 1e-9, "({lo}, {hi}]");
    }

    #[test]
    fn a_switch_without_indicators_is_bisected() {
        let r = 0.713_3;
        let (lo, hi, probes) = switch_at(r, |_| 0.0, |_| None);
        let (mut a, mut b) = (0.0, 1.0);
        while b - a > 1e-9 {
            let m = 0.5 * (a + b);
            if m <= r {
                a = m
            } else {
                b = m
            }
        }
        assert_eq!((lo.to_bits(), hi.to_bits()), (a.to_bits(), b.to_bits()));
        assert_eq!(probes, 30);
    }

    #[test]
    fn brent_finds_cubic_root() {
        let f = |x: f64| Some(x * x * x - 2.0);
        let r = brent(f, 0.0, 2.0, -2.0, 6.0, 1e-14).unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-12);
    }

    #[test]
    fn golden_finds_parabola_peak() {
        let (x, fx) = golden_max(|x| Some(1.0 - (x - 0.3) * (x - 0.3)), 0.0, 1.0, 1e-9).unwrap();
        assert!((x - 0.3).abs() < 1e-6 && (fx - 1.0).abs() < 1e-9);
    }

    #[test]
    fn golden_on_two_threads_is_golden_bit_for_bit() {
        // A kinked, asymmetric function, so that the search goes both ways.
        let f = |x: f64| Some(-(x - 0.3).abs() - 0.2 * (x - 0.3).max(0.0) + (7.0 * x).sin() * 1e-3);
        for (a, b) in [(0.0, 1.0), (-2.0, 0.31), (0.29, 5.0)] {
            let seq = golden_max(f, a, b, 1e-9).unwrap();
            let par = golden_max_par(f, a, b, 1e-9).unwrap();
            assert_eq!(
                (seq.0.to_bits(), seq.1.to_bits()),
                (par.0.to_bits(), par.1.to_bits())
            );
        }
        assert_eq!(golden_max_par(|_| None, 0.0, 1.0, 1e-9), None);
    }

    #[test]
    fn interpolation_is_linear_between_points_and_none_outside() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (3.0, 0.0)];
        assert_eq!(interpolate(&pts, 0.5, |p| *p), Some(1.0));
        assert_eq!(interpolate(&pts, 2.0, |p| *p), Some(1.0));
        assert_eq!(interpolate(&pts, 3.5, |p| *p), None);
    }

    #[test]
    fn peak_keeps_the_first_of_equal_maxima() {
        assert_eq!(peak([(0.0, 1.0), (1.0, 3.0), (2.0, 3.0)]), Some((1.0, 3.0)));
        assert_eq!(peak(std::iter::empty()), None);
    }

    #[test]
    fn linear_solve_matches_a_known_solution() {
        let mut a = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let x = [1.0, -2.0, 0.5];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|k| a[i][k] * x[k]).sum();
        }
        assert!(solve_linear(&mut a, &mut b, 3));
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-12);
        }
    }
}
