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
