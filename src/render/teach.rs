//! The learning curve of `lrc teach`: success per round under each
//! scheduler, as SVG.

use crate::teach::Round;

/// The learning curve: success per round under each scheduler (and the
/// hazard windows), as SVG.
pub fn curve_svg(rounds: &[Round]) -> String {
    let (w, h, left, top, plot_w, plot_h) = (560.0, 300.0, 60.0, 30.0, 440.0, 200.0);
    let mut svg = crate::svg::Svg::new(w, h);
    svg.text(
        w / 2.0,
        18.0,
        13.0,
        "middle",
        "lrc teach: success per round",
    );
    svg.rect(left, top, plot_w, plot_h, "none", "#888");
    let n = rounds.len().max(2) - 1;
    let x = |i: usize| left + plot_w * i as f64 / n as f64;
    let y = |share: f64| top + plot_h * (1.0 - share);
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        svg.text(
            left - 6.0,
            y(t) + 4.0,
            10.0,
            "end",
            &format!("{:.0}%", t * 100.0),
        );
    }
    for (i, r) in rounds.iter().enumerate() {
        svg.text(
            x(i),
            top + plot_h + 16.0,
            10.0,
            "middle",
            &r.round.to_string(),
        );
    }
    svg.text(
        left + plot_w / 2.0,
        top + plot_h + 34.0,
        11.0,
        "middle",
        "round",
    );
    let share = |t: (usize, usize)| {
        if t.1 == 0 {
            0.0
        } else {
            t.0 as f64 / t.1 as f64
        }
    };
    type Series<'a> = (&'a str, &'a str, fn(&Round) -> (usize, usize));
    let series: [Series; 2] = [
        ("sequential", "#1f77b4", |r| r.exam.sequential),
        ("random", "#d62728", |r| r.exam.random),
    ];
    for (k, &(name, colour, tally)) in series.iter().enumerate() {
        let f = |r: &Round| share(tally(r));
        for i in 1..rounds.len() {
            svg.line(
                x(i - 1),
                y(f(&rounds[i - 1])),
                x(i),
                y(f(&rounds[i])),
                colour,
                2.0,
            );
        }
        for (i, r) in rounds.iter().enumerate() {
            svg.rect(x(i) - 3.0, y(f(r)) - 3.0, 6.0, 6.0, colour, colour);
        }
        let ly = top + 14.0 + 16.0 * k as f64;
        svg.rect(left + plot_w + 8.0, ly - 8.0, 10.0, 10.0, colour, colour);
        svg.text(left + plot_w + 22.0, ly, 10.0, "start", name);
    }
    svg.finish()
}
