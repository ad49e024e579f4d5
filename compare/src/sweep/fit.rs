//! Fitting a convergence curve: the order over the asymptotic range, where the curve flattens
//! (a side's floor, the reference floor) and the thresholds that decide it (see `sweep`'s
//! module doc).

use crate::stats::{LogLogFit, fit_loglog};

use super::results::{Convergence, FloorCause, SideKind};

/// Local slopes within the asymptotic range agree with its fitted order to this, relative
/// (absolute below order 1): tight enough that the bend of a curve into its floor is not
/// averaged into the order.
pub const SLOPE_AGREEMENT: f64 = 0.1;

/// Below this fitted slope a range is flat, not convergent.
pub const FLAT: f64 = 0.3;

/// Errors below this multiple of the reference's own error at the horizon (measured against a
/// reference 100× tighter) are not resolved.
pub const FLOOR_MARGIN: f64 = 10.0;

/// Errors above this fraction of a component's scale (see [`crate::accuracy`]: declared, or
/// the reference's range over the measured horizon) are not small: the side does not track
/// the model there, and such points are left out of the fit. The fit itself runs on
/// `max_i |e_i(T)| / s_i`
/// ([`SweepPoint::error_final_scaled`](super::results::SweepPoint::error_final_scaled)), so
/// each component is judged
/// against its own size: a dc-motor started at rest, whose current swings through ~170 A while
/// its ω stays below 200 rad/s, is no longer measured against `max(1, ‖x0‖∞) = 1` (issue 12 §5).
pub const SATURATION: f64 = 0.1;

/// Fewest points an asymptotic range may have.
pub const MIN_POINTS: usize = 3;

/// Fits the order of one side's curve `(h, error)` (error `None`: diverged) over the errors
/// between `floor` and `ceiling`.
pub fn converge(
    side: String,
    kind: SideKind,
    expected_order: Option<u32>,
    curve: &[(f64, Option<f64>)],
    (floor, ceiling): (f64, f64),
) -> Convergence {
    let (curve, spread) = merge_equal_h(curve);
    let resolved = |e: Option<f64>| e.filter(|&e| e.is_finite() && e > floor && e < ceiling);
    // Indices (into `curve`) of the usable points, in order of decreasing h.
    let usable: Vec<usize> = (0..curve.len())
        .filter(|&i| resolved(curve[i].1).is_some())
        .collect();
    let window = asymptotic_window(&curve, &usable);
    let mut c = Convergence {
        side,
        kind,
        expected_order,
        fit: None,
        range: None,
        flattens_below: None,
        floor_error: None,
        floor_cause: None,
        pre_asymptotic_above: None,
        finding: String::new(),
    };
    let Some((lo, hi, fit)) = window else {
        let diverged = curve.iter().filter(|p| p.1.is_none()).count();
        let smallest = curve
            .iter()
            .filter_map(|p| p.1)
            .fold(f64::INFINITY, f64::min);
        c.finding = if !smallest.is_finite() {
            "every point diverged: no order".to_string()
        } else if smallest >= ceiling {
            format!(
                "every error is at least {ceiling:.1e} of a component's scale: this side does not track the model at \
                 these steps ({diverged} diverged)"
            )
        } else if usable.is_empty() && smallest <= floor {
            c.floor_error = Some(smallest);
            c.floor_cause = Some(FloorCause::Reference);
            format!(
                "every error is at or below the reference floor ({floor:.1e}): too accurate to \
                 fit an order here (use larger dt or a longer horizon)"
            )
        } else if usable.len() < MIN_POINTS {
            format!(
                "{} points between the reference floor and saturation ({diverged} diverged): \
                 too few to fit an order (at least {MIN_POINTS})",
                usable.len()
            )
        } else {
            let floor_error = usable
                .iter()
                .filter_map(|&i| curve[i].1)
                .fold(f64::INFINITY, f64::min);
            c.floor_error = Some(floor_error);
            c.floor_cause = Some(FloorCause::Side);
            format!(
                "no convergent range: the error stays near {floor_error:.2e} over h = \
                 {:.3e}…{:.3e} (an error floor of this side)",
                curve.last().map_or(0.0, |p| p.0),
                curve[0].0
            )
        };
        return c;
    };
    let (h_lo, h_hi) = (curve[lo].0, curve[hi].0);
    c.fit = Some(fit);
    c.range = Some([h_lo, h_hi]);
    let mut finding = format!(
        "order {:.2} (r² = {:.4}) over h = {h_lo:.3e}…{h_hi:.3e}",
        fit.slope, fit.r2
    );
    if let Some(p) = expected_order {
        finding.push_str(&format!(" (formal order {p})"));
    }
    if hi > 0 {
        c.pre_asymptotic_above = Some(h_hi);
        let diverged = curve[..hi].iter().filter(|p| p.1.is_none()).count();
        finding.push_str(&format!(
            "; pre-asymptotic above h = {h_hi:.3e}{}",
            if diverged > 0 {
                format!(" ({diverged} diverged)")
            } else {
                String::new()
            }
        ));
    }
    if lo + 1 < curve.len() {
        let below = &curve[lo + 1..];
        let floor_error = below
            .iter()
            .filter_map(|p| p.1)
            .fold(f64::INFINITY, f64::min);
        let at_reference = below.iter().any(|p| resolved(p.1).is_none());
        c.flattens_below = Some(h_lo);
        if floor_error.is_finite() {
            c.floor_error = Some(floor_error);
        }
        let cause = if at_reference {
            FloorCause::Reference
        } else {
            FloorCause::Side
        };
        c.floor_cause = Some(cause);
        finding.push_str(&match cause {
            FloorCause::Reference => format!(
                "; below h = {h_lo:.3e} the error ({floor_error:.2e}) is under the reference \
                 floor ({floor:.1e}): not resolved"
            ),
            FloorCause::Side => format!(
                "; flattens below h = {h_lo:.3e} at {floor_error:.2e} (an error floor of this side)"
            ),
        });
    }
    if spread > EQUAL_H_SPREAD {
        finding.push_str(&format!(
            "; at equal h = dt/substeps the errors differ by up to ×{spread:.3} (dt and substeps \
             are not interchangeable)"
        ));
    }
    c.finding = finding;
    c
}

/// Errors at equal `h` from different `(dt, substeps)` that differ by more than this factor
/// are reported.
pub const EQUAL_H_SPREAD: f64 = 1.01;

/// The curve sorted by decreasing `h`, points of equal `h` (to 1e-12) merged into one whose
/// error is their geometric mean (`None` if any diverged), and the largest ratio of errors
/// among merged points.
pub(super) fn merge_equal_h(curve: &[(f64, Option<f64>)]) -> (Vec<(f64, Option<f64>)>, f64) {
    let mut sorted = curve.to_vec();
    sorted.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut merged: Vec<(f64, Vec<Option<f64>>)> = Vec::new();
    for (h, e) in sorted {
        match merged.last_mut() {
            Some((mh, es)) if (*mh - h).abs() <= 1e-12 * mh.abs() => es.push(e),
            _ => merged.push((h, vec![e])),
        }
    }
    let mut spread = 1.0f64;
    let out = merged
        .into_iter()
        .map(|(h, es)| {
            let all: Option<Vec<f64>> = es.into_iter().collect();
            let e = all.map(|v| {
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
                if lo > 0.0 {
                    spread = spread.max(hi / lo);
                }
                if v.iter().all(|&e| e > 0.0) {
                    (v.iter().map(|e| e.ln()).sum::<f64>() / v.len() as f64).exp()
                } else {
                    lo
                }
            });
            (h, e)
        })
        .collect();
    (out, spread)
}

/// The asymptotic range: `(lo, hi, fit)` with `hi ≤ lo` indices into `curve` (sorted by
/// decreasing h), the longest run of consecutive usable points whose local slopes agree with
/// the fit; among equally long runs, the one at the smallest h.
pub(super) fn asymptotic_window(
    curve: &[(f64, Option<f64>)],
    usable: &[usize],
) -> Option<(usize, usize, LogLogFit)> {
    // Runs of usable points that are consecutive in `curve` (no diverged or floored point
    // in between).
    let mut runs: Vec<Vec<usize>> = Vec::new();
    for &i in usable {
        match runs.last_mut() {
            Some(run) if run.last() == Some(&(i - 1)) => run.push(i),
            _ => runs.push(vec![i]),
        }
    }
    let mut best: Option<(usize, usize, LogLogFit)> = None;
    for run in &runs {
        for len in (MIN_POINTS..=run.len()).rev() {
            if best.as_ref().is_some_and(|(lo, hi, _)| lo - hi + 1 > len) {
                break;
            }
            for start in (0..=run.len() - len).rev() {
                let idx = &run[start..start + len];
                let h: Vec<f64> = idx.iter().map(|&i| curve[i].0).collect();
                let e: Vec<f64> = idx.iter().filter_map(|&i| curve[i].1).collect();
                let Some(fit) = fit_loglog(&h, &e) else {
                    continue;
                };
                if fit.slope < FLAT {
                    continue;
                }
                let agree = (1..h.len()).all(|k| {
                    let local = (e[k - 1] / e[k]).log10() / (h[k - 1] / h[k]).log10();
                    (local - fit.slope).abs() <= SLOPE_AGREEMENT * fit.slope.max(1.0)
                });
                let (lo, hi) = (idx[len - 1], idx[0]);
                let better = match &best {
                    None => true,
                    Some((blo, bhi, _)) => {
                        len > blo - bhi + 1 || (len == blo - bhi + 1 && lo > *blo)
                    }
                };
                if agree && better {
                    best = Some((lo, hi, fit));
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(hs: &[f64], f: impl Fn(f64) -> f64) -> Vec<(f64, Option<f64>)> {
        hs.iter().map(|&h| (h, Some(f(h)))).collect()
    }

    const HS: [f64; 7] = [0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125, 0.0015625];

    #[test]
    fn fits_a_clean_power_law() {
        let c = converge(
            "rk4".into(),
            SideKind::Harness,
            Some(4),
            &curve(&HS, |h| 2.0 * h.powi(4)),
            (2e-10, 1.0),
        );
        let fit = c.fit.unwrap();
        assert!((fit.slope - 4.0).abs() < 1e-9, "{c:?}");
        assert_eq!(fit.points, 5, "two smallest are below the floor: {c:?}");
        assert_eq!(c.floor_cause, Some(FloorCause::Reference));
        assert_eq!(c.flattens_below, Some(0.00625));
    }

    #[test]
    fn finds_a_side_floor_and_a_pre_asymptotic_start() {
        // Order 1 with an error floor of 1e-5 (constraint softness) and a blown-up first point.
        let mut c = curve(&HS, |h| 1e-2 * h + 1e-5);
        c[0].1 = None;
        let c = converge(
            "impulse".into(),
            SideKind::Engine,
            Some(1),
            &c,
            (1e-12, 1.0),
        );
        let fit = c.fit.unwrap();
        assert!((fit.slope - 1.0).abs() < 0.15, "{c:?}");
        assert_eq!(c.floor_cause, Some(FloorCause::Side), "{c:?}");
        assert_eq!(c.pre_asymptotic_above, Some(0.05), "{c:?}");
        assert!(c.flattens_below.unwrap() < 0.05, "{c:?}");
    }

    #[test]
    fn a_flat_curve_has_no_order() {
        let c = converge(
            "x".into(),
            SideKind::Engine,
            None,
            &curve(&HS, |_| 3e-3),
            (1e-12, 1.0),
        );
        assert!(c.fit.is_none());
        assert_eq!(c.floor_cause, Some(FloorCause::Side));
    }
}
