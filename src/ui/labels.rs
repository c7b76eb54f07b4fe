//! Placing plot labels so that they never lie on each other.
//!
//! Each label offers candidate rectangles (screen points) in order of preference — beside its
//! line on the first text row, on the other side, then on lower rows; [`place`] takes them in the
//! labels' order of importance and gives each the first candidate that lies inside the plot and
//! clear of every label placed before it, or none: a label with no room is left out (and named
//! in the plot's tooltip) rather than drawn over another. A greedy choice is enough here: a
//! plot has at most a dozen labels.

use egui::{Pos2, Rect, Vec2, pos2, vec2};

/// Gap kept between two labels side by side, points (text rows above each other need none:
/// a row's height already includes the line spacing).
pub const GAP_PT: f32 = 2.0;

/// For each label (its candidates, best first), the index of the candidate it gets, or `None`.
/// Candidates must lie within `bounds` and clear of `obstacles` (markers, notes); placed labels
/// keep [`GAP_PT`] apart.
pub fn place(candidates: &[Vec<Rect>], bounds: Rect, obstacles: &[Rect]) -> Vec<Option<usize>> {
    let mut placed: Vec<Rect> = obstacles.to_vec();
    candidates
        .iter()
        .map(|cands| {
            let pick = cands.iter().position(|r| {
                let gap = vec2(GAP_PT * 0.5, 0.0);
                bounds.contains_rect(*r)
                    && placed
                        .iter()
                        .all(|p| !p.expand2(gap).intersects(r.expand2(gap)))
            });
            if let Some(k) = pick {
                placed.push(cands[k]);
            }
            pick
        })
        .collect()
}

/// Candidates for a label of `size` beside a vertical line at `x` whose labels sit in text rows
/// from `top` down (`rows` of them, `row_h` apart), starting at row `first_row`: right of the
/// line, then left, on each row in turn.
pub fn beside_vertical_line(
    x: f32,
    top: f32,
    size: Vec2,
    row_h: f32,
    first_row: usize,
    rows: usize,
) -> Vec<Rect> {
    (0..rows)
        .map(|k| (first_row + k) % rows.max(1))
        .flat_map(|row| {
            let y = top + row as f32 * row_h;
            [
                Rect::from_min_size(pos2(x + 2.0, y), size),
                Rect::from_min_size(pos2(x - 2.0 - size.x, y), size),
            ]
        })
        .collect()
}

/// Candidates for a label of `size` at a point: above right, below right, above left, below
/// left, then the same one and two text heights further up and down.
pub fn around_point(p: Pos2, size: Vec2) -> Vec<Rect> {
    let mut out = Vec::new();
    for shift in [0.0, 1.0, -1.0, 2.0, -2.0] {
        let q = p + vec2(0.0, shift * size.y);
        out.extend([
            Rect::from_min_size(pos2(q.x + 2.0, q.y - size.y), size),
            Rect::from_min_size(pos2(q.x + 2.0, q.y), size),
            Rect::from_min_size(pos2(q.x - 2.0 - size.x, q.y - size.y), size),
            Rect::from_min_size(pos2(q.x - 2.0 - size.x, q.y), size),
        ]);
    }
    out
}

/// Whether any two of `rects` overlap (for tests and debug checks).
pub fn any_overlap(rects: &[Rect]) -> bool {
    rects
        .iter()
        .enumerate()
        .any(|(i, a)| rects[i + 1..].iter().any(|b| a.intersects(*b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Rect {
        Rect::from_min_size(pos2(0.0, 0.0), vec2(400.0, 200.0))
    }

    /// The crowded case: BPFO, BPFI and 2·BSF lines a few pixels apart all get a place, none on
    /// another, and in order of importance.
    #[test]
    fn close_lines_stack_their_labels() {
        let size = vec2(30.0, 10.0);
        let cands: Vec<Vec<Rect>> = [100.0, 104.0, 106.0]
            .iter()
            .map(|&x| beside_vertical_line(x, 5.0, size, 11.0, 0, 5))
            .collect();
        let pick = place(&cands, bounds(), &[]);
        let rects: Vec<Rect> = pick
            .iter()
            .zip(&cands)
            .map(|(p, c)| c[p.expect("placed")])
            .collect();
        assert!(!any_overlap(&rects), "{rects:?}");
        // The first keeps its preferred place: right of its line on the top row. The second's
        // line is 4 points on: left of it would touch the first, so it goes to the next row;
        // the third (2 points further) touches one of them on either side of the first two
        // rows and goes to the third.
        assert_eq!(pick[0], Some(0));
        assert_eq!(pick[1], Some(2));
        assert_eq!(pick[2], Some(4));
    }

    /// A label with no room left is left out, not drawn over another.
    #[test]
    fn no_room_means_left_out() {
        let size = vec2(30.0, 10.0);
        let cands: Vec<Vec<Rect>> = (0..5)
            .map(|_| beside_vertical_line(100.0, 5.0, size, 11.0, 0, 1))
            .collect();
        let pick = place(&cands, bounds(), &[]);
        assert_eq!(pick, vec![Some(0), Some(1), None, None, None]);
    }

    /// An obstacle (a marker dot, a note) pushes a label to its next candidate.
    #[test]
    fn obstacles_are_avoided() {
        let size = vec2(30.0, 10.0);
        let cands = vec![beside_vertical_line(100.0, 5.0, size, 11.0, 0, 3)];
        let dot = Rect::from_center_size(pos2(110.0, 10.0), vec2(6.0, 6.0));
        assert_eq!(place(&cands, bounds(), &[dot]), vec![Some(1)]);
    }

    /// Candidates outside the plot are never chosen.
    #[test]
    fn labels_stay_inside_the_plot() {
        let size = vec2(60.0, 10.0);
        let cands = vec![beside_vertical_line(380.0, 5.0, size, 11.0, 0, 3)];
        let pick = place(&cands, bounds(), &[]);
        assert_eq!(pick, vec![Some(1)], "left of a line near the right edge");
        let cands = vec![around_point(pos2(399.0, 5.0), size)];
        let r = cands[0][place(&cands, bounds(), &[])[0].expect("placed")];
        assert!(bounds().contains_rect(r));
    }
}
