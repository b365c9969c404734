//! The LOOCV heatmap (seed Fig. 5 and 7): errors over the grid, the chosen
//! point marked.
//!
//! A key design decision is to draw the grid as it was computed, one cell
//! per point with its error count written in it, rather than the seed's
//! interpolated surface: the picture then shows exactly what the choice was
//! made from. Columns are γ (ascending to the east), rows C or λ (ascending
//! to the north); darker is more errors.

use super::loocv::GridReport;
use super::ModelKind;
use crate::svg::{ramp, Svg};

/// A value for an axis label: short, but exact enough to tell ticks apart.
fn tick(v: f64) -> String {
    if v >= 100.0 {
        format!("{v:.0}")
    } else if v >= 0.01 {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// The heatmap of `report` as an SVG document.
pub fn heatmap_svg(report: &GridReport) -> String {
    let cols = report.gamma_values.len();
    let (rows_values, row_name) = match report.kind {
        ModelKind::Svm => (&report.c_values, "C"),
        ModelKind::Rls => (&report.lambda_values, "lambda"),
    };
    let rows = rows_values.len();
    let cell = 38.0;
    let (left, top) = (80.0, 44.0);
    let width = left + cols as f64 * cell + 20.0;
    let height = top + rows as f64 * cell + 56.0;
    let mut svg = Svg::new(width, height);
    let n = report.points.first().map_or(0, |p| p.n);
    svg.text(
        width / 2.0,
        18.0,
        13.0,
        "middle",
        &format!(
            "{} errors of the {} over {n} samples (chosen: red)",
            match report.validation {
                crate::learn::Validation::LeaveOneOut => "LOOCV".to_string(),
                v => format!("{} cross-validation", v.name()),
            },
            report.kind.name().to_uppercase()
        ),
    );
    let lo = report
        .points
        .iter()
        .map(|p| p.loocv_errors)
        .min()
        .unwrap_or(0);
    let hi = report
        .points
        .iter()
        .map(|p| p.loocv_errors)
        .max()
        .unwrap_or(0);
    for (i, p) in report.points.iter().enumerate() {
        let (r, c) = (i / cols, i % cols);
        // Row 0 (smallest C or λ) at the bottom.
        let x = left + c as f64 * cell;
        let y = top + (rows - 1 - r) as f64 * cell;
        let t = if hi > lo {
            (p.loocv_errors - lo) as f64 / (hi - lo) as f64
        } else {
            0.0
        };
        svg.rect(x, y, cell, cell, &ramp(t), "#cccccc");
        let ink = if t > 0.55 { "white" } else { "black" };
        svg.raw(&format!(
            "<text x=\"{}\" y=\"{}\" font-size=\"11\" font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"{ink}\">{}</text>\n",
            x + cell / 2.0,
            y + cell / 2.0 + 4.0,
            p.loocv_errors
        ));
    }
    let (cr, cc) = (report.chosen / cols, report.chosen % cols);
    let (x, y) = (left + cc as f64 * cell, top + (rows - 1 - cr) as f64 * cell);
    svg.raw(&format!(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"red\" stroke-width=\"3\"/>\n",
        x + 1.5,
        y + 1.5,
        cell - 3.0,
        cell - 3.0
    ));
    for (c, g) in report.gamma_values.iter().enumerate() {
        let x = left + c as f64 * cell + cell / 2.0;
        svg.text(x, top + rows as f64 * cell + 14.0, 9.0, "middle", &tick(*g));
    }
    svg.text(
        left + cols as f64 * cell / 2.0,
        top + rows as f64 * cell + 34.0,
        12.0,
        "middle",
        "gamma",
    );
    for (r, v) in rows_values.iter().enumerate() {
        let y = top + (rows - 1 - r) as f64 * cell + cell / 2.0 + 3.0;
        svg.text(left - 6.0, y, 9.0, "end", &tick(*v));
    }
    // The row axis name reads bottom to top, so a long one (lambda) fits.
    let mid = top + rows as f64 * cell / 2.0;
    svg.raw(&format!(
        "<text x=\"0\" y=\"0\" font-size=\"12\" font-family=\"sans-serif\" text-anchor=\"middle\" transform=\"translate(16 {mid}) rotate(-90)\">{row_name}</text>\n"
    ));
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::loocv::{GridPoint, PointParams};
    use crate::learn::SvmParams;

    #[test]
    fn the_chosen_point_is_marked_and_axes_labelled() {
        let point = |c: f64, gamma: f64, e| GridPoint {
            params: PointParams::Svm(SvmParams::builder().c(c).gamma(gamma).build().unwrap()),
            loocv_errors: e,
            n: 20,
        };
        let report = GridReport {
            kind: ModelKind::Svm,
            c_values: vec![1000.0, 60000.0],
            gamma_values: vec![0.01, 0.2],
            lambda_values: vec![],
            points: vec![
                point(1000.0, 0.01, 5),
                point(1000.0, 0.2, 3),
                point(60000.0, 0.01, 4),
                point(60000.0, 0.2, 7),
            ],
            chosen: 1,
            validation: crate::learn::Validation::LeaveOneOut,
        };
        let svg = heatmap_svg(&report);
        assert!(svg.contains("stroke=\"red\""));
        assert!(svg.contains(">gamma<") && svg.contains("rotate(-90)\">C<"));
        assert!(svg.contains(">60000<") && svg.contains(">0.01<"));
        assert_eq!(tick(1e-5), "1.0e-5");
        assert!(svg.contains(">LOOCV errors of the SVM over 20 samples"));
        let kfold = GridReport {
            validation: crate::learn::Validation::KFold(5),
            ..report
        };
        let svg = heatmap_svg(&kfold);
        assert!(
            svg.contains(">5-fold cross-validation errors of the SVM"),
            "{svg}"
        );
        assert!(!svg.contains("LOOCV"));
    }
}
