//! `index.html`: the report a reader opens first. One self-contained file — inline CSS, inline
//! SVG plots, no script from anywhere, no network — that opens from disk.
//!
//! An overview table of every system × flavour links to a section per system with its plots —
//! per run the trajectories of both sides overlaid per state component, the divergence on a
//! log axis with the tolerance and the trust horizon, the energy drift, the x–y path of
//! vehicles; per system the convergence of the modest sweep (log–log, fitted orders) and its
//! speed–accuracy front (Pareto front ringed) — its formula checks and its studies.

use std::fmt::Write as _;

use super::model::Report;
use super::tables::{agreement_cell, worst_component};
use crate::front::FrontReport;
use crate::plot::{Chart, Mark};
use crate::run::{RunReport, Trajectory};
use crate::sweep::{SideKind, SweepReport};
use crate::text::sci;

/// Plot size in px.
const W: u32 = 440;
const H: u32 = 290;

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn anchor(system: &str) -> String {
    format!("sys-{system}")
}

const STYLE: &str = r#"
body { font-family: "DejaVu Sans", Verdana, sans-serif; margin: 0 auto; max-width: 1500px; padding: 1em 2em; color: #222; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #ddd; padding-bottom: 0.2em; margin-top: 2em; }
h3 { margin-bottom: 0.3em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { color: #17651f; font-weight: bold; } .fail { color: #b00020; font-weight: bold; }
.agree { color: #17651f; } .disagree { color: #b00020; } .inconclusive { color: #8a6d00; }
.diverged { color: #8a4b00; font-weight: bold; }
.plots { display: flex; flex-wrap: wrap; gap: 0.6em; }
figure.plot { margin: 0; border: 1px solid #e3e3e3; padding: 0.2em; background: #fff; }
figure.plot figcaption { font-size: 0.8em; color: #555; max-width: 440px; }
.note { color: #555; font-size: 0.9em; max-width: 75em; }
code { background: #f5f5f5; padding: 0 0.2em; }
"#;

/// The whole page.
pub fn render(report: &Report) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>xval report</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
    );
    let _ = write!(
        h,
        "<h1>xval report</h1>\n<p class=\"note\">{} — {} runs{}. Each run starts the engine \
         (a Rapier scene or an independent formulation), the converged reference (the book's \
         model by DOP853, landing on every tick) and semi-implicit Euler at the engine's substep \
         from the identical state with the identical zero-order-held input. Errors are \
         engine − reference, max over time and state components, in SI units.</p>\n",
        escape(&report.generator),
        report.runs.len(),
        if report.quick {
            ", <b>quick</b> (horizons / 10): a look, not the numbers to quote"
        } else {
            ""
        }
    );
    overview(&mut h, report);
    formula_checks(&mut h, report);
    let mut systems: Vec<&str> = report.runs.iter().map(|r| r.system).collect();
    systems.dedup();
    for system in systems {
        system_section(&mut h, report, system);
    }
    h.push_str(SELF_CHECK);
    h.push_str("</body>\n</html>\n");
    h
}

/// A page with the report's style and self-check around `body` (for tests of the check).
pub fn render_page_for_test(body: &str) -> String {
    format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>test</title>\
         <style>{STYLE}</style></head><body>{body}{SELF_CHECK}</body></html>"
    )
}

/// Counts the plots and those without drawn data (no series drawn with a point — the chart's
/// `data-series` — no line or dot in the picture, or collapsed to nothing on screen), into
/// `<body data-plots-total data-plots-bad>`: the browser test reads them back from the
/// rendered DOM.
const SELF_CHECK: &str = r#"<script>
(function () {
  var figures = document.querySelectorAll("figure.plot");
  var bad = [];
  figures.forEach(function (f) {
    var svg = f.querySelector("svg");
    var drawn = svg !== null && Number(svg.getAttribute("data-series") || "0") > 0 &&
      svg.querySelector("polyline, circle") !== null;
    var box = svg ? svg.getBoundingClientRect() : { width: 0, height: 0 };
    if (!drawn || box.width < 50 || box.height < 50) { bad.push(f.getAttribute("data-plot")); }
  });
  document.body.setAttribute("data-plots-total", String(figures.length));
  document.body.setAttribute("data-plots-bad", bad.join(" "));
})();
</script>
"#;

fn verdict_cell(r: &RunReport) -> String {
    format!(
        "<td class=\"{}\">{}</td>",
        r.verdict,
        escape(&r.verdict_words())
    )
}

fn num(v: Option<f64>) -> String {
    format!("<td class=\"num\">{}</td>", sci(v))
}

fn overview(h: &mut String, report: &Report) {
    h.push_str(
        "<h2 id=\"overview\">Overview</h2>\n<table>\n<tr><th>system</th><th>ex.</th><th>flavour</th>\
         <th title=\"do the model and the second formulation describe the same physics \
         (convergence)\">agreement</th><th title=\"per state component: error over the trust \
         horizon / the component's scale, against the tolerance\">accuracy</th>\
         <th>worst component: error / scale</th><th>tolerance</th>\
         <th title=\"regression band of the overall state error (tolerances.state, SI)\">band</th><th>energy drift</th>\
         <th>constraint residual</th><th title=\"fitted convergence order of this flavour in \
         the system's modest sweep\">order</th><th>engine µs/step</th><th>derivation findings</th>\
         <th>audit flags</th></tr>\n",
    );
    for r in &report.runs {
        let findings: Vec<String> = report
            .derivations
            .iter()
            .filter(|d| d.system == r.system && !d.agrees)
            .map(|d| {
                let comps: Vec<&str> = d.disagreements.iter().map(|x| x.component).collect();
                format!("{} ≠ {} ({})", d.variant, d.default, comps.join(", "))
            })
            .collect();
        let flags: Vec<&str> = r.audit.iter().map(|f| f.code).collect();
        let (worst, tolerance) = worst_component(&r.accuracy);
        let order = fitted_order(report, r.system, r.scenario.flavour)
            .map_or("—".to_string(), |slope| format!("{slope:.2}"));
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#{}\">{}</a></td><td>{}</td><td>{}</td><td class=\"agreement {}\">{}</td>{}<td>{}</td><td>{}</td><td class=\"{}\">{}</td>{}{}<td class=\"num\">{}</td><td class=\"num\">{:.2}</td><td>{}</td><td>{}</td></tr>",
            anchor(r.system),
            escape(r.system),
            escape(r.exercise),
            escape(r.scenario.flavour),
            r.agreement
                .as_ref()
                .map_or("inconclusive".to_string(), |a| a.verdict.to_string()),
            escape(&agreement_cell(r)),
            verdict_cell(r),
            escape(&worst),
            escape(&tolerance),
            r.band_verdict,
            r.band_verdict,
            num(r.metrics.engine.energy_drift.map(|d| d.max)),
            num(r.metrics.engine.constraint_residual_max),
            order,
            r.timings.engine_us_per_step,
            if findings.is_empty() {
                "—".to_string()
            } else {
                escape(&findings.join("; "))
            },
            if flags.is_empty() {
                "—".to_string()
            } else {
                escape(&flags.join(", "))
            },
        );
    }
    h.push_str("</table>\n");
}

/// The fitted order of `flavour` in `system`'s modest sweep (`None`: no sweep — a discrete
/// system — or no asymptotic range).
fn fitted_order(report: &Report, system: &str, flavour: &str) -> Option<f64> {
    report
        .sweeps
        .iter()
        .find(|s| s.system == system)?
        .convergence
        .iter()
        .find(|c| c.kind == SideKind::Engine && c.side == flavour)?
        .fit
        .map(|f| f.slope)
}

fn formula_checks(h: &mut String, report: &Report) {
    if !report.derivations.is_empty() {
        h.push_str(
            "<h2 id=\"derivations\">Derivations</h2>\n<p class=\"note\">Each variant of f (the \
             formula as printed, an independent derivation) against the default variant at \
             sampled states and inputs.</p>\n<table>\n<tr><th>system</th><th>variant</th><th>vs</th>\
             <th>agrees</th><th>component</th><th>worst relative difference</th><th>at state</th>\
             <th>input</th></tr>\n",
        );
        for d in &report.derivations {
            if d.disagreements.is_empty() {
                let _ = writeln!(
                    h,
                    "<tr><td><a href=\"#{}\">{}</a></td><td>{}</td><td>{}</td><td class=\"pass\">yes</td><td>—</td><td>—</td><td>—</td><td>—</td></tr>",
                    anchor(d.system),
                    escape(d.system),
                    escape(d.variant),
                    escape(d.default)
                );
            }
            for x in &d.disagreements {
                let _ = writeln!(
                    h,
                    "<tr><td><a href=\"#{}\">{}</a></td><td>{}</td><td>{}</td><td class=\"fail\">no</td><td>{}</td>{}<td>{}</td><td>{}</td></tr>",
                    anchor(d.system),
                    escape(d.system),
                    escape(d.variant),
                    escape(d.default),
                    escape(x.component),
                    num(Some(x.worst_relative)),
                    escape(&format!("{:.4?}", x.worst_state)),
                    escape(&format!("{:.4?}", x.worst_input)),
                );
            }
        }
        h.push_str("</table>\n");
    }
    h.push_str(
        "<h2 id=\"linearity\">Linearity</h2>\n<p class=\"note\">Superposition test of f: \
         f(αx₁ + βx₂, αu₁ + βu₂) against αf(x₁, u₁) + βf(x₂, u₂) at sampled pairs.</p>\n<table>\n\
         <tr><th>system</th><th>linear (harness)</th><th>book says</th><th>worst residual</th></tr>\n",
    );
    let word = |b: bool| if b { "yes" } else { "no" };
    for l in &report.linearity {
        // Colour only where the book says something: agreement or a finding.
        let class = match l.book_says {
            None => "",
            Some(b) if b == l.linear => "pass",
            Some(_) => "fail",
        };
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#{}\">{}</a></td><td class=\"{}\">{}</td><td>{}</td>{}</tr>",
            anchor(l.system),
            escape(l.system),
            class,
            word(l.linear),
            l.book_says.map_or("—", word),
            num(Some(l.worst_residual)),
        );
    }
    h.push_str("</table>\n");
}

fn system_section(h: &mut String, report: &Report, system: &str) {
    let runs: Vec<&RunReport> = report.runs.iter().filter(|r| r.system == system).collect();
    let Some(first) = runs.first() else {
        return;
    };
    let _ = writeln!(
        h,
        "<h2 id=\"{}\">{} — exercise {}</h2>",
        anchor(system),
        escape(system),
        escape(first.exercise)
    );
    let s = &first.scenario;
    let params: Vec<String> = s
        .params
        .0
        .iter()
        .map(|(k, v)| format!("{k} = {}", analytic::Num(*v)))
        .collect();
    let _ = writeln!(
        h,
        "<p class=\"note\">Parameters {}; initial state ({}) = {}; input {}; horizon {} s.</p>",
        escape(&params.join(", ")),
        escape(&s.states.join(", ")),
        escape(&format!("{:?}", s.initial_state)),
        escape(&if s.input.is_empty() {
            "(none)".to_string()
        } else {
            s.input.join("; ")
        }),
        s.horizon
    );
    for r in runs {
        run_section(h, r);
    }
    science_section(h, report, system);
    for study in report.studies.iter().filter(|st| st.system == system) {
        let _ = writeln!(h, "<h3>Study: {}</h3>\n<table>\n<tr>", escape(study.title));
        for c in &study.columns {
            let _ = write!(h, "<th>{}</th>", escape(c));
        }
        h.push_str("</tr>\n");
        for row in &study.rows {
            h.push_str("<tr>");
            for cell in row {
                let _ = write!(h, "<td>{}</td>", escape(&cell.to_string()));
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table>\n<ul>\n");
        for f in &study.findings {
            let _ = writeln!(h, "<li>{}</li>", escape(f));
        }
        h.push_str("</ul>\n");
    }
}

fn run_section(h: &mut String, r: &RunReport) {
    let s = &r.scenario;
    let _ = writeln!(
        h,
        "<h3>{} — {}</h3>\n<p class=\"note\">{}dt = {}, {} substeps, {} stabilisation \
         iterations, {} steps; verdict <span class=\"{}\">{}</span>{}.</p>",
        escape(s.flavour),
        escape(s.flavour_doc),
        if r.failures.is_empty() {
            String::new()
        } else {
            escape(&format!("{}. ", r.failures.join("; ")))
        },
        duration(s.dt),
        s.substeps,
        s.stabilization_iterations,
        s.ticks,
        r.verdict,
        r.verdict,
        r.divergence
            .as_ref()
            .map_or(String::new(), |d| escape(&format!(
                ": {} at {}, {}",
                d.side,
                d.when(),
                d.reason
            ))),
    );
    if let Some(a) = &r.agreement {
        agreement_note(h, a);
    }
    accuracy_table(h, &r.accuracy);
    if !r.audit.is_empty() {
        h.push_str("<ul>\n");
        for f in &r.audit {
            let _ = writeln!(
                h,
                "<li>audit <b>{}</b>: {}; fix: <code>{}</code></li>",
                escape(f.code),
                escape(&f.saw),
                escape(f.fix)
            );
        }
        h.push_str("</ul>\n");
    }
    let Some(tr) = &r.trajectory else {
        return;
    };
    if r.metrics.engine.error.max == 0.0 && r.divergence.is_none() {
        h.push_str("<p class=\"note\">The two sides agree exactly at every tick (error 0).</p>\n");
    }
    h.push_str("<div class=\"plots\">\n");
    for (name, caption, chart) in charts(r, tr) {
        figure(
            h,
            &format!("{}/{}/{name}", r.system, s.flavour),
            &caption,
            &chart,
        );
    }
    h.push_str("</div>\n");
}

/// The agreement verdict of a run, its findings and the floors a named fact explains.
fn agreement_note(h: &mut String, a: &crate::agreement::Agreement) {
    let _ = writeln!(
        h,
        "<p class=\"note\">Agreement (convergence of the engine's field to f and of the \
         trajectory error with dt): <b class=\"{}\">{}</b>{}</p>",
        a.verdict,
        a.verdict,
        a.reason
            .as_ref()
            .map_or(String::new(), |r| escape(&format!(": {r}")))
    );
    if a.findings.is_empty() && a.explained.is_empty() {
        return;
    }
    h.push_str("<ul>\n");
    for f in &a.findings {
        let _ = writeln!(h, "<li>{}</li>", escape(&f.text));
    }
    for e in &a.explained {
        let _ = writeln!(h, "<li>floor explained: {}</li>", escape(e));
    }
    h.push_str("</ul>\n");
}

/// The accuracy of a run per state component: error over the judged window, scale (and where
/// it comes from) and tolerance, each with its unit.
fn accuracy_table(h: &mut String, a: &crate::accuracy::Accuracy) {
    let _ = writeln!(
        h,
        "<p class=\"note\">Accuracy over {}, tolerance {} × each component's scale{}.</p>\n\
         <table><tr><th>component</th><th>error</th><th>scale</th><th>tolerance</th>\
         <th>error / scale</th></tr>",
        escape(&a.window.words()),
        analytic::Num(a.relative_tolerance),
        a.reason
            .as_ref()
            .map_or(String::new(), |r| escape(&format!("; diverged: {r}")))
    );
    for c in &a.components {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"num\">{:.3e} {}</td><td class=\"num\">{:.3e} {} ({})</td>\
             <td class=\"num\">{:.3e} {}</td><td class=\"num {}\">{:.2e}</td></tr>",
            escape(&c.name),
            c.error,
            escape(&c.unit),
            c.scale,
            escape(&c.unit),
            c.scale_from.words(),
            c.tolerance,
            escape(&c.unit),
            if c.error <= c.tolerance {
                "pass"
            } else {
                "fail"
            },
            c.relative
        );
    }
    h.push_str("</table>\n");
}

/// One plot with its caption; `name` identifies it to the page's self-check.
fn figure(h: &mut String, name: &str, caption: &str, chart: &Chart) {
    let _ = writeln!(
        h,
        "<figure class=\"plot\" data-plot=\"{}\">{}<figcaption>{}</figcaption></figure>",
        escape(name),
        chart.to_svg(W, H),
        escape(caption)
    );
}

/// The system's convergence sweep and speed–accuracy front, as plots (or why there is none).
fn science_section(h: &mut String, report: &Report, system: &str) {
    let sweep = report.sweeps.iter().find(|s| s.system == system);
    let front = report.fronts.iter().find(|f| f.system == system);
    let drawn: Vec<(&str, Drawn)> = sweep
        .map(|s| ("convergence", convergence_chart(s)))
        .into_iter()
        .chain(front.map(|f| ("front", front_chart(f))))
        .collect();
    if drawn.is_empty() {
        return;
    }
    h.push_str("<h3>Convergence and speed–accuracy</h3>\n");
    for (name, result) in &drawn {
        if let Err(why) = result {
            let _ = writeln!(h, "<p class=\"note\">No {name} plot: {}.</p>", escape(why));
        }
    }
    h.push_str("<div class=\"plots\">\n");
    for (name, result) in drawn {
        if let Ok((caption, chart)) = result {
            figure(h, &format!("{system}/{name}"), &caption, &chart);
        }
    }
    h.push_str("</div>\n");
}

/// A plot with its caption, or why there is none.
type Drawn = Result<(String, Chart), String>;

/// The error at the horizon against the step, log–log, every side, with each fitted order
/// drawn over its asymptotic range and the reference floor.
pub fn convergence_chart(s: &SweepReport) -> Drawn {
    let mut chart = Chart::new(
        format!("{} — convergence", s.system),
        "h = dt / substeps [s]",
        "error at T: max_i |x_i − x_ref,i| [SI]",
    );
    chart.log_x = true;
    chart.log_y = true;
    for c in &s.convergence {
        let mut curve: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|p| p.side == c.side && p.kind == c.kind)
            .filter_map(|p| Some((p.h, p.error_final?)))
            .filter(|&(_, e)| e > 0.0)
            .collect();
        curve.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let order = c
            .fit
            .map_or("no order".to_string(), |f| format!("order {:.2}", f.slope));
        chart = chart.series(format!("{} {order}", c.side), curve, Mark::LinePoints);
        if let (Some(fit), Some(range)) = (c.fit, c.range) {
            let line = |h: f64| (h, 10f64.powf(fit.intercept + fit.slope * h.log10()));
            chart = chart.companion(range.iter().map(|&h| line(h)).collect());
        }
    }
    if chart.series.iter().all(|c| c.points.is_empty()) {
        return Err("every error of the sweep is zero or diverged".to_string());
    }
    chart
        .h_lines
        .push(("reference floor".to_string(), s.reference_floor));
    let caption = format!(
        "error at T = {} against the step h, log–log, each side of the modest sweep; wide light \
         lines: the fitted orders over their asymptotic ranges; below the reference floor ({:.1e}) errors \
         are not resolved",
        seconds(s.horizon),
        s.reference_floor
    );
    Ok((caption, chart))
}

/// Solver work against state error, log–log, every setting of the front by flavour, the
/// Pareto front highlighted, with the state tolerance.
pub fn front_chart(f: &FrontReport) -> Drawn {
    let mut chart = Chart::new(
        format!("{} — speed–accuracy", f.system),
        "solver work [passes / simulated s]",
        "state error within the trust horizon [SI]",
    );
    chart.log_x = true;
    chart.log_y = true;
    let mut flavours: Vec<&str> = f.points.iter().map(|p| p.flavour).collect();
    flavours.dedup();
    flavours.sort_unstable();
    flavours.dedup();
    let drawn = |p: &&crate::front::FrontPoint| p.error.is_some_and(|e| e > 0.0);
    for flavour in flavours {
        let points = f
            .points
            .iter()
            .filter(|p| p.flavour == flavour)
            .filter(drawn)
            .filter_map(|p| Some((p.work, p.error?)))
            .collect();
        chart = chart.series(flavour, points, Mark::Points);
    }
    let mut front: Vec<(f64, f64)> = f
        .points
        .iter()
        .filter(|p| p.pareto)
        .filter(drawn)
        .filter_map(|p| Some((p.work, p.error?)))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    if front.is_empty() {
        return Err(
            "no setting of the front has a positive error (every one agrees exactly, or diverged)"
                .to_string(),
        );
    }
    chart = chart.series("Pareto front", front, Mark::Front);
    chart
        .h_lines
        .push(("tolerance".to_string(), f.tolerance_state));
    let diverged = f.points.iter().filter(|p| p.error.is_none()).count();
    let exact = f.points.iter().filter(|p| p.error == Some(0.0)).count();
    let mut caption = format!(
        "{} settings over T = {}; work = (1/dt)·substeps·(pgs + 1 + stab); ringed: the Pareto \
         front (no other setting is both cheaper and more accurate)",
        f.points.len(),
        seconds(f.horizon)
    );
    if diverged > 0 {
        caption.push_str(&format!("; {diverged} diverged (not drawn)"));
    }
    if exact > 0 {
        caption.push_str(&format!(
            "; {exact} exact (error 0, not drawn on the log axis)"
        ));
    }
    Ok((caption, chart))
}

/// A time as a reader writes it: `2.67 s`, `80.3 s`, `1.2e6 s` (4 significant digits).
pub fn seconds(t: f64) -> String {
    if t != 0.0 && !(1e-3..1e5).contains(&t.abs()) {
        return format!("{t:.3e} s");
    }
    let digits = (3 - t.abs().log10().floor().max(-3.0) as i32).max(0) as usize;
    let s = format!("{t:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    format!("{s} s")
}

/// A step length as a reader writes it: `1/60 s` when it is one, else `0.004 s`.
pub fn duration(dt: f64) -> String {
    let per_second = 1.0 / dt;
    if (per_second - per_second.round()).abs() < 1e-9 * per_second && per_second >= 2.0 {
        format!("1/{} s", per_second.round())
    } else {
        format!("{dt} s")
    }
}

/// The plots of one run: `(name, caption, chart)`.
pub fn charts(r: &RunReport, tr: &Trajectory) -> Vec<(String, String, Chart)> {
    let s = &r.scenario;
    let engine_name = format!("engine ({})", s.flavour);
    let sie_name = format!("semi-implicit Euler h = dt/{}", s.substeps);
    let mut out = Vec::new();
    let units = &r.metrics.engine.error.components;
    for (i, name) in s.states.iter().enumerate() {
        let unit = units.get(i).map_or("", |c| c.unit);
        let series = |v: &[Vec<f64>]| {
            tr.t.iter()
                .copied()
                .zip(v[i].iter().copied())
                .collect::<Vec<_>>()
        };
        let chart = Chart::new(
            format!("{} — {name}", r.system),
            "t [s]",
            format!("{name} [{unit}]"),
        )
        .series("reference (DOP853)", series(&tr.reference), Mark::Wide)
        .series(engine_name.clone(), series(&tr.engine), Mark::Line)
        .series(sie_name.clone(), series(&tr.same_class), Mark::Line);
        out.push((
            format!("trajectory-{name}"),
            format!("{name}(t) of both sides and of the same-class integrator"),
            chart,
        ));
    }
    let mut divergence = Chart::new(
        format!("{} — divergence", r.system),
        "t [s]",
        "max_i |x_i − x_ref,i| [SI]",
    )
    .series(
        engine_name.clone(),
        tr.t.iter()
            .copied()
            .zip(tr.engine_error.iter().copied())
            .collect(),
        Mark::Line,
    );
    divergence.log_y = true;
    divergence
        .h_lines
        .push(("tolerance".into(), s.tolerance_state));
    let trust = &r.metrics.trust;
    let trust_words = match (trust.horizon, &trust.unavailable) {
        (_, Some(why)) => format!("the trust horizon is unavailable ({why})"),
        (Some(t), None) if t <= s.horizon => {
            divergence
                .v_lines
                .push((format!("trust horizon {}", seconds(t)), t));
            "the trust horizon (brown), beyond which the reference is not known to the tolerance \
             and the error is not judged"
                .to_string()
        }
        (Some(t), None) => format!("the trust horizon ({}) lies beyond the run", seconds(t)),
        (None, None) => "no trust horizon: perturbations do not grow".to_string(),
    };
    // An exact agreement (discrete systems) has nothing to draw on a log axis: the run's
    // note says so instead.
    if tr.engine_error.iter().any(|&e| e > 0.0) {
        out.push((
            "divergence".into(),
            format!("engine − reference on a log axis, with the scenario's tolerance (grey) and {trust_words}"),
            divergence,
        ));
    }
    if !tr.engine_energy.is_empty()
        && let (Some(scale), Some(e0)) = (r.metrics.energy_scale, tr.reference_energy.first())
    {
        let drift = |v: &[f64]| -> Vec<(f64, f64)> {
            tr.t.iter()
                .zip(v)
                .map(|(&t, &e)| (t, (e - e0) / scale))
                .collect()
        };
        let chart = Chart::new(
            format!("{} — energy drift", r.system),
            "t [s]",
            "(E − E₀) / energy scale [1]",
        )
        .series(
            "reference (DOP853)",
            drift(&tr.reference_energy),
            Mark::Wide,
        )
        .series(engine_name.clone(), drift(&tr.engine_energy), Mark::Line);
        out.push((
            "energy".into(),
            format!(
                "energy relative to the scale {} of the model",
                sci(Some(scale))
            ),
            chart,
        ));
    }
    if let Some(analytic::PlanarPath { x: ix, y: iy }) = tr.path {
        let path = |v: &[Vec<f64>]| {
            v[ix]
                .iter()
                .copied()
                .zip(v[iy].iter().copied())
                .collect::<Vec<_>>()
        };
        let mut chart = Chart::new(format!("{} — path", r.system), "x [m]", "y [m]")
            .series("reference (DOP853)", path(&tr.reference), Mark::Wide)
            .series(engine_name, path(&tr.engine), Mark::Line);
        chart.equal_axes = true;
        out.push((
            "path".into(),
            "x–y path of both sides, seen from above".into(),
            chart,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup() {
        assert_eq!(
            escape("<a href=\"x\">&</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;"
        );
    }

    #[test]
    fn times_read_with_four_significant_digits() {
        assert_eq!(seconds(0.26666666666666666), "0.2667 s");
        assert_eq!(seconds(80.29812), "80.3 s");
        assert_eq!(seconds(2.0), "2 s");
        assert_eq!(seconds(14.379), "14.38 s");
        assert_eq!(seconds(1.2e6), "1.200e6 s");
    }

    #[test]
    fn step_lengths_read_as_fractions_when_they_are() {
        assert_eq!(duration(1.0 / 60.0), "1/60 s");
        assert_eq!(duration(1.0 / 240.0), "1/240 s");
        assert_eq!(duration(0.004), "1/250 s");
        assert_eq!(duration(0.0035), "0.0035 s");
        assert_eq!(duration(1.0), "1 s");
    }
}
