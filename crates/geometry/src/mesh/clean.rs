//! Welding vertices by position and dropping duplicate and degenerate triangles (stages 1 and 2
//! of [`prepare`](super::prepare)).

use super::FastMap;
use crate::math::{Real, Vec3, LENGTH_EPS, WELD_M};

/// The side of a welding cube (m): twice the weld distance, so that the ball of radius
/// [`WELD_M`] about a point reaches at most two cubes per axis.
const CUBE_M: Real = 2.0 * WELD_M;
/// No further representative in a cube's chain.
const END: u32 = u32::MAX;

/// The welding cube of a point, `⌊p / CUBE_M⌋` per axis (saturating for huge values, which only
/// puts far-apart points in one cube, never joins them: the distance is checked), and per axis
/// the neighbour its weld ball reaches: `−1` if it lies in the lower half of its cube, else `+1`.
fn cube(p: &Vec3) -> ([i64; 3], [i64; 3]) {
    let scaled = [p.x, p.y, p.z].map(|x| x / CUBE_M);
    let c = scaled.map(|x| x.floor() as i64);
    let side = scaled.map(|x| if x - x.floor() < 0.5 { -1 } else { 1 });
    (c, side)
}

/// The 8 cubes a weld ball about a point in cube `c` can reach (`side` from [`cube`]).
fn reachable_cubes(c: [i64; 3], side: [i64; 3]) -> impl Iterator<Item = [i64; 3]> {
    (0..8).map(move |k: i64| {
        let step = [k & 1, (k >> 1) & 1, (k >> 2) & 1];
        [0, 1, 2].map(|a| c[a].saturating_add(step[a] * side[a]))
    })
}

/// Weld vertices closer than [`WELD_M`]: the welded positions (first copy wins) and, per input
/// vertex, its welded index. Bit-identical copies (an STL repeats each corner exactly) are
/// joined first by a lookup on their bits; only distinct positions search the cubes, each cube
/// a chain of its representatives (`head` per cube, `next` per representative).
pub(crate) fn weld(vertices: &[Vec3]) -> (Vec<Vec3>, Vec<u32>) {
    let mut exact: FastMap<[u64; 3], u32> = FastMap::default();
    let mut head: FastMap<[i64; 3], u32> = FastMap::default();
    let mut next: Vec<u32> = Vec::new();
    let mut welded: Vec<Vec3> = Vec::new();
    let mut remap = Vec::with_capacity(vertices.len());
    for p in vertices {
        let bits = [p.x, p.y, p.z].map(f64::to_bits);
        if let Some(&index) = exact.get(&bits) {
            remap.push(index);
            continue;
        }
        let (c, side) = cube(p);
        let mut found = None;
        'cubes: for k in reachable_cubes(c, side) {
            let mut i = head.get(&k).copied().unwrap_or(END);
            // a chain holds each representative once: at most `welded.len()` steps
            while i != END {
                if (welded[i as usize] - p).norm() <= WELD_M {
                    found = Some(i);
                    break 'cubes;
                }
                i = next[i as usize];
            }
        }
        let index = found.unwrap_or_else(|| {
            // at most 3 · MAX_SCAN_TRIANGLES vertices (the readers' cap), within u32
            let i = welded.len() as u32;
            welded.push(*p);
            next.push(head.insert(c, i).unwrap_or(END));
            i
        });
        exact.insert(bits, index);
        remap.push(index);
    }
    (welded, remap)
}

/// The triangles that are left, and how many of each kind were dropped.
pub(crate) struct Cleaned {
    pub(crate) triangles: Vec<[u32; 3]>,
    pub(crate) duplicates: usize,
    pub(crate) degenerates: usize,
}

/// Map triangles to welded vertices; drop degenerate ones (a repeated vertex, or a height over
/// the longest edge of at most [`LENGTH_EPS`]) and repeats of the same vertex set: the sorted
/// vertex triples are sorted with their triangle's index, and in each run of equal triples all
/// but the first triangle in file order are duplicates. The kept triangles stay in file order.
pub(crate) fn clean_triangles(vertices: &[Vec3], triangles: &[[u32; 3]], remap: &[u32]) -> Cleaned {
    // the readers checked every index against the vertex count; `remap` has one per vertex
    let welded: Vec<[u32; 3]> = triangles
        .iter()
        .map(|t| t.map(|i| remap.get(i as usize).copied().unwrap_or(0)))
        .collect();
    let mut keep: Vec<bool> = welded
        .iter()
        .map(|&w| !is_degenerate(vertices, w))
        .collect();
    let degenerates = keep.iter().filter(|k| !**k).count();
    let mut keys: Vec<([u32; 3], u32)> = welded
        .iter()
        .zip(&keep)
        .enumerate()
        .filter(|(_, (_, k))| **k)
        .map(|(i, (w, _))| {
            let mut key = *w;
            key.sort_unstable();
            // triangle count ≤ MAX_SCAN_TRIANGLES, within u32
            (key, i as u32)
        })
        .collect();
    keys.sort_unstable();
    let mut duplicates = 0;
    for run in keys.chunk_by(|a, b| a.0 == b.0) {
        // sorted by index within the run: the first is the one in file order
        for &(_, i) in run.iter().skip(1) {
            keep[i as usize] = false;
            duplicates += 1;
        }
    }
    Cleaned {
        triangles: welded
            .into_iter()
            .zip(keep)
            .filter_map(|(w, k)| k.then_some(w))
            .collect(),
        duplicates,
        degenerates,
    }
}

/// A repeated vertex, or a triangle whose height over its longest edge is at most
/// [`LENGTH_EPS`]: `|(b − a) × (c − a)| ≤ LENGTH_EPS · ℓ_max` (twice the area over the base).
fn is_degenerate(vertices: &[Vec3], [a, b, c]: [u32; 3]) -> bool {
    if a == b || b == c || a == c {
        return true;
    }
    let p = |i: u32| vertices.get(i as usize).copied().unwrap_or_default();
    let (pa, pb, pc) = (p(a), p(b), p(c));
    let longest: Real = [(pb - pa).norm(), (pc - pb).norm(), (pa - pc).norm()]
        .into_iter()
        .fold(0.0, Real::max);
    !((pb - pa).cross(&(pc - pa)).norm() > LENGTH_EPS * longest)
}
