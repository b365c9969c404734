//! The cross-validation grid as text: the error counts, rows C (SVM) or
//! λ (RLS), columns γ, then the choice (what `lrc train` prints). The
//! grid search ([`crate::learn::loocv`]) returns the report; this draws it.

use crate::learn::{GridReport, ModelKind, PointParams, Validation};

/// The LOOCV table as text: rows C (SVM) or λ (RLS), columns γ, each
/// entry the error count, then the choice.
pub fn grid_table(report: &GridReport) -> String {
    use std::fmt::Write;
    let (rows, name) = match report.kind {
        ModelKind::Svm => (&report.c_values, "C"),
        ModelKind::Rls => (&report.lambda_values, "lambda"),
    };
    let n = report.points.first().map_or(0, |p| p.n);
    let what = match report.validation {
        Validation::LeaveOneOut => "LOOCV".to_string(),
        Validation::KFold(k) => format!("{k}-fold CV"),
    };
    let mut out = format!(
        "{what} errors of {} samples, {}: rows {name}, columns gamma\n",
        n,
        report.kind.name()
    );
    let _ = write!(out, "{:>10}", "");
    for g in &report.gamma_values {
        let _ = write!(out, " {:>7}", format_value(*g));
    }
    out.push('\n');
    let cols = report.gamma_values.len();
    for (r, v) in rows.iter().enumerate() {
        let _ = write!(out, "{:>10}", format_value(*v));
        for p in &report.points[r * cols..(r + 1) * cols] {
            let _ = write!(out, " {:>7}", p.loocv_errors);
        }
        out.push('\n');
    }
    let c = report.chosen();
    let param = match c.params {
        PointParams::Svm(p) => format!("C = {}", format_value(p.c())),
        PointParams::Rls(p) => format!("lambda = {}", format_value(p.lambda())),
    };
    let _ = writeln!(
        out,
        "chosen: {param}, gamma = {}: {} errors ({what} {:.4})",
        format_value(c.gamma()),
        c.loocv_errors,
        c.loocv_errors as f64 / c.n.max(1) as f64
    );
    out
}

/// What `lrc train` says of a fit at fixed parameters without
/// cross-validation: the parameters, and `why` none was run.
pub fn fixed_text(params: &PointParams, why: &str) -> String {
    let shown = match params {
        PointParams::Svm(p) => format!(
            "svm, C = {}, gamma = {}",
            format_value(p.c()),
            format_value(p.gamma())
        ),
        PointParams::Rls(p) => format!(
            "rls, lambda = {}, gamma = {}",
            format_value(p.lambda()),
            format_value(p.gamma())
        ),
    };
    format!("no cross-validation ({why}): {shown} fixed\n")
}

/// A parameter value in at most 4 significant digits.
fn format_value(v: f64) -> String {
if v >= 1.0 {
    format!("{}", (v * 1.0).round())
} else if v >= 1e-3 {
    let s = format!("{v:.4}");
    s.trim_end_matches('0').to_string()
} else {
    format!("{v:.2e}")
}
}

