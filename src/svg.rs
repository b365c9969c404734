//! A small SVG writer for the pictures lrc draws (gaits, LOOCV heatmaps,
//! support vectors, outcome matrices).
//!
//! Plain string building is enough for rectangles, lines and text, and keeps
//! the output byte-stable (fixed number formatting), which lets snapshot
//! tests pin pictures. Numbers are written with at most two decimals.

use std::fmt::Write;

/// An SVG document under construction.
#[derive(Clone, Debug)]
pub struct Svg {
    width: f64,
    height: f64,
    body: String,
}

/// Formats a coordinate with at most two decimals and no trailing zeros.
fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// Escapes text for an SVG text node or attribute.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Svg {
    pub fn new(width: f64, height: f64) -> Svg {
        Svg {
            width,
            height,
            body: String::new(),
        }
    }

    /// A filled rectangle; `stroke` may be empty for none.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str, stroke: &str) -> &mut Self {
        let _ = write!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{}""#,
            num(x),
            num(y),
            num(w),
            num(h),
            fill
        );
        if !stroke.is_empty() {
            let _ = write!(self.body, r#" stroke="{stroke}" stroke-width="0.5""#);
        }
        self.body.push_str("/>\n");
        self
    }

    /// A line segment.
    pub fn line(
        &mut self,
        x1: f64,
        y1: f64,
        x2: f64,
        y2: f64,
        stroke: &str,
        width: f64,
    ) -> &mut Self {
        let _ = writeln!(
            self.body,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{}"/>"#,
            num(x1),
            num(y1),
            num(x2),
            num(y2),
            stroke,
            num(width)
        );
        self
    }

    /// Text anchored at (x, y); `anchor` is `start`, `middle` or `end`.
    pub fn text(&mut self, x: f64, y: f64, size: f64, anchor: &str, text: &str) -> &mut Self {
        let _ = writeln!(
            self.body,
            r#"<text x="{}" y="{}" font-size="{}" font-family="sans-serif" text-anchor="{}">{}</text>"#,
            num(x),
            num(y),
            num(size),
            anchor,
            escape(text)
        );
        self
    }

    /// A `<title>` tooltip for the element group that follows (readers that
    /// hover see the exact value).
    pub fn raw(&mut self, fragment: &str) -> &mut Self {
        self.body.push_str(fragment);
        self
    }

    /// The finished document.
    pub fn finish(&self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
            self.body,
            w = num(self.width),
            h = num(self.height)
        )
    }
}

/// A colour on a white-to-dark-blue ramp for t in [0, 1] (heatmaps).
pub fn ramp(t: f64) -> String {
    let t = t.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        lerp(255.0, 8.0),
        lerp(255.0, 48.0),
        lerp(255.0, 107.0)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_is_stable_and_escaped() {
        let mut s = Svg::new(10.0, 5.5);
        s.rect(0.0, 0.0, 1.0 / 3.0, 2.0, "#fff", "black")
            .text(1.0, 2.0, 8.0, "middle", "a<b");
        let out = s.finish();
        assert!(out.contains(r#"width="0.33""#), "{out}");
        assert!(out.contains("a&lt;b"));
        assert!(out.starts_with("<svg xmlns"));
        assert_eq!(ramp(0.0), "#ffffff");
        assert_eq!(ramp(1.0), "#08306b");
    }
}
