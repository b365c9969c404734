//! Superposed support vectors (seed Fig. 6): for each class, how often each
//! cell of the 5×5 window is empty, a module or an obstacle among the
//! class's support vectors.
//!
//! A key design decision is to draw proportions, not a majority: each cell
//! is a stacked bar (yellow empty, brown module, grey obstacle, as in the
//! seed's colours), so a cell that is always the same in a class's support
//! vectors reads as one solid colour and a cell the class does not care
//! about reads as a mixture.

use crate::runtime::{Cell, Label, WindowKey, CENTRE, SIDE};
use crate::svg::Svg;

use super::svm::SvmModel;

/// One class's superposition: its support-vector count and, per cell
/// k = 5c + r, the counts of (empty, module, obstacle).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClassCells {
    pub label: Label,
    pub support_vectors: usize,
    pub cells: [[u32; 3]; SIDE * SIDE],
}

/// The superposition of every class of `model`, in class order.
pub fn superpose(model: &SvmModel) -> Vec<ClassCells> {
    model
        .classes()
        .iter()
        .map(|&label| {
            let mut cells = [[0u32; 3]; SIDE * SIDE];
            let mut n = 0;
            for sv in model.support_vectors().iter().filter(|s| s.label == label) {
                n += 1;
                for (k, c) in cells.iter_mut().enumerate() {
                    let i = match sv.key.cell_at(k) {
                        Cell::Empty => 0,
                        Cell::Module => 1,
                        Cell::Obstacle => 2,
                    };
                    c[i] += 1;
                }
            }
            ClassCells {
                label,
                support_vectors: n,
                cells,
            }
        })
        .collect()
}

const COLOURS: [&str; 3] = ["#f2d04b", "#8b5a2b", "#555555"];

/// The picture: one 5×5 panel per class, north up, west left.
pub fn svs_svg(model: &SvmModel) -> String {
    let classes = superpose(model);
    let cell = 20.0;
    let panel = cell * SIDE as f64;
    let gap = 24.0;
    let per_row = classes.len().min(5);
    let rows = classes.len().div_ceil(per_row);
    let width = gap + per_row as f64 * (panel + gap);
    let height = 40.0 + rows as f64 * (panel + 46.0) + 30.0;
    let mut svg = Svg::new(width, height);
    svg.text(
        width / 2.0,
        20.0,
        13.0,
        "middle",
        &format!(
            "Superposed support vectors (C = {}, gamma = {})",
            model.params().c(),
            model.params().gamma()
        ),
    );
    for (i, cls) in classes.iter().enumerate() {
        let x0 = gap + (i % per_row) as f64 * (panel + gap);
        let y0 = 40.0 + (i / per_row) as f64 * (panel + 46.0) + 18.0;
        svg.text(
            x0 + panel / 2.0,
            y0 - 6.0,
            11.0,
            "middle",
            &format!("{} ({} SVs)", cls.label, cls.support_vectors),
        );
        for c in 0..SIDE {
            for r in 0..SIDE {
                let k = WindowKey::cell_index(c, r);
                let (x, y) = (x0 + c as f64 * cell, y0 + r as f64 * cell);
                let counts = cls.cells[k];
                let total: u32 = counts.iter().sum();
                let mut top = y;
                for (n, colour) in counts.iter().zip(COLOURS) {
                    if total > 0 && *n > 0 {
                        let h = cell * *n as f64 / total as f64;
                        svg.rect(x, top, cell, h, colour, "");
                        top += h;
                    }
                }
                svg.rect(x, y, cell, cell, "none", "#999999");
                if k == CENTRE {
                    svg.text(x + cell / 2.0, y + cell * 0.7, 11.0, "middle", "@");
                }
            }
        }
    }
    let ly = height - 14.0;
    for (i, (name, colour)) in ["empty", "module", "obstacle"]
        .iter()
        .zip(COLOURS)
        .enumerate()
    {
        let x = gap + i as f64 * 90.0;
        svg.rect(x, ly - 10.0, 12.0, 12.0, colour, "#999999");
        svg.text(x + 16.0, ly, 11.0, "start", name);
    }
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::fit_svm;
    use crate::learn::svm::tests::synthetic;
    use crate::learn::SvmParams;

    #[test]
    fn every_support_vector_is_counted_once_per_cell() {
        let p = SvmParams::builder().c(1000.0).gamma(0.1).build().unwrap();
        let m = fit_svm(&synthetic(), &p).unwrap();
        let s = superpose(&m);
        let total: usize = s.iter().map(|c| c.support_vectors).sum();
        assert_eq!(total, m.support_vectors().len());
        for c in &s {
            // The centre is always a module.
            assert_eq!(c.cells[CENTRE], [0, c.support_vectors as u32, 0]);
            assert!(c
                .cells
                .iter()
                .all(|k| k.iter().sum::<u32>() == c.support_vectors as u32));
        }
        let svg = svs_svg(&m);
        assert!(svg.contains("STAY ("), "{svg}");
    }
}
