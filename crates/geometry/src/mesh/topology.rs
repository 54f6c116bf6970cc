//! Bodies, consistent outward winding and open boundaries of a welded, clean mesh (stages 3–5
//! of [`prepare`](super::prepare)).

use std::collections::VecDeque;

use super::{bounds, Body, BoundaryLoop, FastMap, ScanMesh};
use crate::math::{Real, Vec3};

/// No neighbour across a triangle's edge (a boundary or a non-manifold edge).
const NONE: u32 = u32::MAX;

/// Split `mesh` into bodies (largest first), make each body's winding consistent and outward
/// (rewriting `mesh.triangles`), and find its open boundaries.
pub(crate) fn bodies(mesh: &mut ScanMesh) -> Vec<Body> {
    let roots = vertex_roots(mesh);
    let body_of_triangle: Vec<u32> = mesh
        .triangles
        .iter()
        .map(|t| roots[t[0] as usize])
        .collect();
    let groups = group_by_body(&body_of_triangle);
    let edges = EdgeTable::new(&mesh.triangles);
    let flips = orient(mesh, &roots, &body_of_triangle, &edges);
    for (t, flip) in mesh.triangles.iter_mut().zip(&flips) {
        if *flip {
            t.swap(1, 2);
        }
    }
    let (open, non_manifold) = open_edges(mesh, &groups, &edges);
    groups
        .into_iter()
        .zip(open)
        .zip(non_manifold)
        .map(|((triangles, open), non_manifold_edges)| {
            let mut body = describe_body(mesh, triangles, &flips, &open);
            body.non_manifold_edges = non_manifold_edges;
            body
        })
        .collect()
}

/// Per body, its boundary edges (directed as its final winding runs them) and its count of
/// edges with more than two triangles.
fn open_edges(
    mesh: &ScanMesh,
    groups: &[Vec<u32>],
    edges: &EdgeTable,
) -> (Vec<Vec<(u32, u32)>>, Vec<usize>) {
    let mut group_of = vec![0usize; mesh.triangles.len()];
    for (g, triangles) in groups.iter().enumerate() {
        triangles.iter().for_each(|&t| group_of[t as usize] = g);
    }
    let mut open = vec![Vec::new(); groups.len()];
    let mut non_manifold = vec![0; groups.len()];
    for run in edges.runs() {
        let (lo, hi, t) = run[0];
        let g = group_of[t as usize];
        match run.len() {
            1 if runs_up(&mesh.triangles[t as usize], lo, hi) => open[g].push((lo, hi)),
            1 => open[g].push((hi, lo)),
            2 => {}
            _ => non_manifold[g] += 1,
        }
    }
    (open, non_manifold)
}

/// Per vertex, the representative of its body (union–find with path halving over the edges
/// `ab`, `bc` of every triangle). A vertex in no triangle is its own body.
fn vertex_roots(mesh: &ScanMesh) -> Vec<u32> {
    // vertex count ≤ 3 · MAX_SCAN_TRIANGLES (the readers' cap), within u32
    let mut parent: Vec<u32> = (0..mesh.vertices.len() as u32).collect();
    fn find(parent: &mut [u32], mut i: u32) -> u32 {
        // each step halves the path; a path is at most the vertex count long
        while parent[i as usize] != i {
            let grand = parent[parent[i as usize] as usize];
            parent[i as usize] = grand;
            i = grand;
        }
        i
    }
    for t in &mesh.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2])] {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
    }
    (0..parent.len() as u32)
        .map(|i| find(&mut parent, i))
        .collect()
}

/// The triangles of each body, bodies by triangle count (most first; ties by first triangle).
fn group_by_body(body_of_triangle: &[u32]) -> Vec<Vec<u32>> {
    let mut index_of_root: FastMap<u32, usize> = FastMap::default();
    let mut groups: Vec<Vec<u32>> = Vec::new();
    for (t, root) in body_of_triangle.iter().enumerate() {
        let g = *index_of_root.entry(*root).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        // triangle count ≤ MAX_SCAN_TRIANGLES, within u32
        groups[g].push(t as u32);
    }
    // stable: equal sizes keep the order of their first triangle
    groups.sort_by_key(|g| std::cmp::Reverse(g.len()));
    groups
}

/// The undirected edges of a mesh, each with the triangles that use it.
struct EdgeTable {
    /// `(lo, hi, triangle)` sorted by edge: runs of one edge are adjacent.
    entries: Vec<(u32, u32, u32)>,
    /// Per triangle and edge slot `k` (corners `k`, `k+1`), the one other triangle on that edge
    /// if exactly two use it, else [`NONE`].
    neighbours: Vec<[u32; 3]>,
}

impl EdgeTable {
    fn new(triangles: &[[u32; 3]]) -> Self {
        let mut entries = Vec::with_capacity(3 * triangles.len());
        for (i, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                entries.push((a.min(b), a.max(b), i as u32));
            }
        }
        entries.sort_unstable();
        let mut neighbours = vec![[NONE; 3]; triangles.len()];
        for run in entries.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
            if let [(lo, hi, s), (_, _, t)] = *run {
                neighbours[s as usize][slot(&triangles[s as usize], lo, hi)] = t;
                neighbours[t as usize][slot(&triangles[t as usize], lo, hi)] = s;
            }
        }
        EdgeTable {
            entries,
            neighbours,
        }
    }

    /// The runs of entries, one per undirected edge.
    fn runs(&self) -> impl Iterator<Item = &[(u32, u32, u32)]> {
        self.entries.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1))
    }
}

/// The slot `k` of the edge `{lo, hi}` in triangle `t` (corners `k`, `k+1`).
fn slot(t: &[u32; 3], lo: u32, hi: u32) -> usize {
    (0..3)
        .find(|&k| {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            a.min(b) == lo && a.max(b) == hi
        })
        .unwrap_or(0)
}

/// Whether triangle `t` runs along its edge `{lo, hi}` from `lo` to `hi`.
fn runs_up(t: &[u32; 3], lo: u32, hi: u32) -> bool {
    let k = slot(t, lo, hi);
    t[k] == lo && t[(k + 1) % 3] == hi
}

/// Which triangles to reverse: a breadth-first walk over manifold edges per patch makes
/// neighbours traverse their shared edge in opposite directions; a patch whose signed volume
/// about its body's vertex centroid is negative is then reversed whole.
fn orient(mesh: &ScanMesh, roots: &[u32], body_of: &[u32], edges: &EdgeTable) -> Vec<bool> {
    let tris = &mesh.triangles;
    let centroids = body_centroids(&mesh.vertices, roots);
    let mut flip = vec![false; tris.len()];
    let mut visited = vec![false; tris.len()];
    let mut queue = VecDeque::new();
    let mut patch = Vec::new();
    for seed in 0..tris.len() {
        if visited[seed] {
            continue;
        }
        visited[seed] = true;
        queue.push_back(seed);
        patch.clear();
        // each triangle enters the queue once
        while let Some(s) = queue.pop_front() {
            patch.push(s);
            for k in 0..3 {
                let u = edges.neighbours[s][k] as usize;
                if u == NONE as usize || visited[u] {
                    continue;
                }
                let (a, b) = (tris[s][k], tris[s][(k + 1) % 3]);
                let (lo, hi) = (a.min(b), a.max(b));
                flip[u] = flip[s] ^ (runs_up(&tris[s], lo, hi) == runs_up(&tris[u], lo, hi));
                visited[u] = true;
                queue.push_back(u);
            }
        }
        let c = centroids.get(&body_of[seed]).copied().unwrap_or_default();
        let volume: Real = patch
            .iter()
            .map(|&t| {
                let [a, b, d] = tris[t].map(|i| mesh.vertices[i as usize] - c);
                let signed = a.dot(&b.cross(&d));
                if flip[t] {
                    -signed
                } else {
                    signed
                }
            })
            .sum();
        if volume < 0.0 {
            patch.iter().for_each(|&t| flip[t] = !flip[t]);
        }
    }
    flip
}

/// The mean position of each body's vertices, by body root.
fn body_centroids(vertices: &[Vec3], roots: &[u32]) -> FastMap<u32, Vec3> {
    let mut sums: FastMap<u32, (Vec3, usize)> = FastMap::default();
    for (p, r) in vertices.iter().zip(roots) {
        let e = sums.entry(*r).or_insert((Vec3::zeros(), 0));
        e.0 += p;
        e.1 += 1;
    }
    sums.into_iter()
        .map(|(r, (s, n))| (r, s / n.max(1) as Real))
        .collect()
}

/// A body's bounding box, flips and boundary loops (its non-manifold count is set by the caller).
fn describe_body(
    mesh: &ScanMesh,
    triangles: Vec<u32>,
    flips: &[bool],
    open: &[(u32, u32)],
) -> Body {
    let (min_m, max_m) = bounds(
        triangles
            .iter()
            .flat_map(|&t| mesh.triangles[t as usize])
            .map(|i| mesh.vertices[i as usize]),
    )
    .unwrap_or_default();
    let flipped = triangles.iter().filter(|&&t| flips[t as usize]).count();
    let mut boundaries = boundary_loops(&mesh.vertices, open);
    boundaries.sort_by(|a, b| b.length_m.total_cmp(&a.length_m));
    Body {
        triangles,
        min_m,
        max_m,
        flipped,
        non_manifold_edges: 0,
        boundaries,
    }
}

/// Chain directed boundary edges head to tail into loops. Each edge is walked once.
fn boundary_loops(vertices: &[Vec3], open: &[(u32, u32)]) -> Vec<BoundaryLoop> {
    let mut leaving: FastMap<u32, Vec<usize>> = FastMap::default();
    for (e, (from, _)) in open.iter().enumerate() {
        leaving.entry(*from).or_default().push(e);
    }
    let mut used = vec![false; open.len()];
    let mut loops = Vec::new();
    for start in 0..open.len() {
        if used[start] {
            continue;
        }
        let first_vertex = open[start].0;
        let mut e = start;
        let (mut edges, mut length_m, mut weighted) = (0, 0.0, Vec3::zeros());
        let mut closed = false;
        // every pass marks one unused edge used: at most `open.len()` passes over all loops
        loop {
            used[e] = true;
            let (a, b) = open[e];
            let (pa, pb) = (vertices[a as usize], vertices[b as usize]);
            let l = (pb - pa).norm();
            edges += 1;
            length_m += l;
            weighted += (pa + pb) * (0.5 * l);
            if b == first_vertex {
                closed = true;
                break;
            }
            let next = leaving
                .get(&b)
                .and_then(|list| list.iter().copied().find(|&n| !used[n]));
            match next {
                Some(n) => e = n,
                None => break,
            }
        }
        let centre_m = if length_m > 0.0 {
            weighted / length_m
        } else {
            vertices[first_vertex as usize]
        };
        loops.push(BoundaryLoop {
            edges,
            length_m,
            centre_m,
            closed,
        });
    }
    loops
}
