//! Fragments: the connected sets of particles of a frame (docs/physics.md, "Fragments").
//!
//! Two particles i, j are linked when |x_i - x_j| < link (dx_i + dx_j)/2, with dx their initial
//! lattice spacings and `link` in spacings (default [`DEFAULT_LINK`]), and neither is fully
//! damaged (D >= 1: no link through fully damaged material, which belongs to no fragment). A
//! fragment is a connected component of that graph, found by union-find over the pairs of a cell
//! list; each union hangs the larger root under the smaller, so a fragment's root is its
//! smallest frame index, which is its smallest stable id (frames are in stable-id order). The
//! components, their labels and the id-ordered sums do not depend on the order the pairs are
//! visited in, so the result is the same for any thread count or particle order of the solver.
//!
//! In an axisymmetric frame the links are in the (r, z) plane: a fragment is a set of rings,
//! its mass the rings' mass, its centre and velocity the mass-weighted means of (r, z) and
//! (v_r, v_z) (a ring's centre of mass lies on the axis; the mean r is its mean radius).

use crate::output::Frame;
use std::collections::HashMap;

/// Default link length, in initial spacings: a square or cubic lattice's face (1) and face
/// diagonal (1.41) neighbours are linked, and a gap opening to half a spacing parts them.
pub const DEFAULT_LINK: f64 = 1.5;

/// One fragment.
#[derive(Clone, Debug, PartialEq)]
pub struct Fragment {
    /// the smallest stable id (frame index) of its particles
    pub label: u32,
    pub particles: usize,
    /// kg (per m^2 in 1D, per m in plane strain, the whole rings in axisymmetry)
    pub mass: f64,
    /// mass-weighted mean position (m)
    pub centre: [f64; 3],
    /// mass-weighted mean velocity (m/s)
    pub velocity: [f64; 3],
}

/// The fragments of a frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fragments {
    /// by mass, largest first; equal masses by label
    pub list: Vec<Fragment>,
    /// per frame particle: its fragment's label, or -1 (fully damaged, non-finite position or
    /// not selected)
    pub label: Vec<f64>,
    /// mass of the selected particles that are fully damaged (in no fragment)
    pub damaged_mass: f64,
}

impl Fragments {
    pub fn count(&self) -> usize {
        self.list.len()
    }
    pub fn largest(&self) -> Option<&Fragment> {
        self.list.first()
    }
    /// Mass of all fragments.
    pub fn mass(&self) -> f64 {
        self.list.iter().map(|f| f.mass).sum()
    }
}

/// Root of `i` with path halving.
fn root(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let g = parent[parent[i as usize] as usize];
        parent[i as usize] = g;
        i = g;
    }
    i
}

/// Join the sets of `a` and `b`: the larger root goes under the smaller.
fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (root(parent, a), root(parent, b));
    if ra != rb {
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        parent[hi as usize] = lo;
    }
}

/// Whether a particle of damage `d` is fully damaged: it links to nothing when fragments are cut
/// by damage.
#[inline]
pub fn fully_damaged(d: f64) -> bool {
    d >= 1.0
}

/// The fragments of `frame` among the particles `select` (all when None), with links of
/// `link` spacings; `cut_damaged`: fully damaged particles link to nothing and belong to no
/// fragment (`[output.fragments]` always cuts; a fragment measure with `cut_damaged = false`
/// does not: its pieces are parted by a gap only).
/// Err when the frame has no `mass` field or no spacings.
pub fn find(
    frame: &Frame,
    link: f64,
    select: Option<&[usize]>,
    cut_damaged: bool,
) -> Result<Fragments, String> {
    let n = frame.len();
    let mass = frame.scalar("mass").ok_or("no field 'mass' in the frame")?;
    if frame.spacing.len() != n {
        return Err("the frame carries no particle spacing".into());
    }
    let damage = frame.scalar("damage");
    let vel = frame
        .vectors
        .iter()
        .find(|(name, _)| name == "velocity")
        .map(|(_, v)| v);
    let dim = frame.dim.clamp(1, 3);
    let all: Vec<usize>;
    let sel = match select {
        Some(s) => s,
        None => {
            all = (0..n).collect();
            &all
        }
    };
    let mut damaged_mass = 0.0;
    let mut members: Vec<u32> = Vec::with_capacity(sel.len());
    let mut sorted_sel = sel.to_vec();
    sorted_sel.sort_unstable();
    sorted_sel.dedup();
    for &k in &sorted_sel {
        let p = &frame.positions[k];
        if !p[..dim].iter().all(|c| c.is_finite()) {
            continue;
        }
        if cut_damaged && damage.as_ref().is_some_and(|d| fully_damaged(d[k])) {
            damaged_mass += mass[k];
            continue;
        }
        members.push(k as u32);
    }
    // cell list of side link * (largest spacing): every linked pair is in adjacent cells
    let dmax = members
        .iter()
        .map(|&k| frame.spacing[k as usize])
        .fold(0.0f64, f64::max);
    let side = link * dmax;
    let mut parent: Vec<u32> = (0..n as u32).collect();
    if side > 0.0 && side.is_finite() {
        let key = |k: usize| -> [i64; 3] {
            let p = &frame.positions[k];
            std::array::from_fn(|c| {
                if c < dim {
                    (p[c] / side).floor() as i64
                } else {
                    0
                }
            })
        };
        let mut cells: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for &k in &members {
            cells.entry(key(k as usize)).or_default().push(k);
        }
        let span = |c: usize| if c < dim { -1i64..=1 } else { 0..=0 };
        for &i in &members {
            let (iu, c) = (i as usize, key(i as usize));
            let xi = &frame.positions[iu];
            for ox in span(0) {
                for oy in span(1) {
                    for oz in span(2) {
                        let Some(cell) = cells.get(&[c[0] + ox, c[1] + oy, c[2] + oz]) else {
                            continue;
                        };
                        for &j in cell {
                            if j <= i {
                                continue;
                            }
                            let ju = j as usize;
                            let xj = &frame.positions[ju];
                            let r2: f64 = (0..dim).map(|a| (xi[a] - xj[a]).powi(2)).sum();
                            let rc = link * 0.5 * (frame.spacing[iu] + frame.spacing[ju]);
                            if r2 < rc * rc {
                                union(&mut parent, i, j);
                            }
                        }
                    }
                }
            }
        }
    }
    // sums per fragment in id order; slots made in id order (a root is its smallest member)
    let mut slot: HashMap<u32, usize> = HashMap::new();
    let mut list: Vec<Fragment> = Vec::new();
    let mut label = vec![-1.0; n];
    for &k in &members {
        let r = root(&mut parent, k);
        let s = *slot.entry(r).or_insert_with(|| {
            list.push(Fragment {
                label: r,
                particles: 0,
                mass: 0.0,
                centre: [0.0; 3],
                velocity: [0.0; 3],
            });
            list.len() - 1
        });
        let (f, ku) = (&mut list[s], k as usize);
        let m = mass[ku];
        f.particles += 1;
        f.mass += m;
        for a in 0..3 {
            f.centre[a] += m * frame.positions[ku][a];
            f.velocity[a] += m * vel.map_or(0.0, |v| v[ku][a]);
        }
        label[ku] = r as f64;
    }
    for f in &mut list {
        let w = if f.mass != 0.0 { 1.0 / f.mass } else { 0.0 };
        for a in 0..3 {
            f.centre[a] *= w;
            f.velocity[a] *= w;
        }
    }
    list.sort_by(|a, b| b.mass.total_cmp(&a.mass).then(a.label.cmp(&b.label)));
    Ok(Fragments {
        list,
        label,
        damaged_mass,
    })
}

/// The cumulative mass distribution: for each fragment, smallest first, (mass, fraction of
/// the fragments' mass in fragments of at most this mass, number of fragments of at least this
/// mass).
pub fn cumulative(frags: &Fragments) -> Vec<(f64, f64, usize)> {
    let total = frags.mass();
    let mut acc = 0.0;
    let n = frags.list.len();
    frags
        .list
        .iter()
        .rev()
        .enumerate()
        .map(|(k, f)| {
            acc += f.mass;
            (f.mass, if total > 0.0 { acc / total } else { 0.0 }, n - k)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2D frame of unit-mass particles at `pts`, spacing 1, velocity (1, 2) times the index
    /// parity, damage as given.
    fn frame(pts: &[[f64; 2]], damage: Option<Vec<f64>>) -> Frame {
        let n = pts.len();
        let mut scalars = vec![("mass".to_string(), vec![1.0; n])];
        if let Some(d) = damage {
            scalars.push(("damage".to_string(), d));
        }
        Frame {
            dim: 2,
            positions: pts.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            body: vec![0; n],
            spacing: vec![1.0; n],
            body_names: vec!["b".into()],
            scalars,
            vectors: vec![(
                "velocity".into(),
                (0..n).map(|k| [(k % 2) as f64, 2.0, 0.0]).collect(),
            )],
            ..Default::default()
        }
    }

    /// 3 x 3 block at offset (ox, oy).
    fn block(ox: f64, oy: f64) -> Vec<[f64; 2]> {
        (0..9)
            .map(|k| [ox + (k % 3) as f64, oy + (k / 3) as f64])
            .collect()
    }

    #[test]
    fn two_blocks_apart_are_two_fragments() {
        // a 3 x 3 block and a 2 x 2 one, 3 spacings apart; the small one comes first in id order
        let mut pts: Vec<[f64; 2]> = vec![[5.0, 0.0], [6.0, 0.0], [5.0, 1.0], [6.0, 1.0]];
        pts.extend(block(0.0, 0.0));
        let fr = find(&frame(&pts, None), DEFAULT_LINK, None, true).unwrap();
        assert_eq!(fr.count(), 2);
        // ordered by mass: the 9-particle block (smallest id 4) first
        let big = &fr.list[0];
        assert_eq!((big.label, big.particles, big.mass), (4, 9, 9.0));
        assert_eq!(big.centre, [1.0, 1.0, 0.0]);
        let small = &fr.list[1];
        assert_eq!((small.label, small.particles), (0, 4));
        assert_eq!(small.centre, [5.5, 0.5, 0.0]);
        // ids 0..3: parities 0, 1, 0, 1 -> mean vx 0.5
        assert_eq!(small.velocity, [0.5, 2.0, 0.0]);
        assert_eq!(&fr.label[..5], &[0.0, 0.0, 0.0, 0.0, 4.0]);
        assert_eq!(fr.largest().unwrap().mass, 9.0);
    }

    #[test]
    fn the_link_length_decides() {
        // two particles 1.4 apart are linked at 1.5 spacings, 1.6 apart are not
        let near = find(&frame(&[[0.0, 0.0], [1.4, 0.0]], None), 1.5, None, true).unwrap();
        assert_eq!(near.count(), 1);
        let far = find(&frame(&[[0.0, 0.0], [1.6, 0.0]], None), 1.5, None, true).unwrap();
        assert_eq!(far.count(), 2);
        // a longer link joins them
        let long = find(&frame(&[[0.0, 0.0], [1.6, 0.0]], None), 2.0, None, true).unwrap();
        assert_eq!(long.count(), 1);
        // the link scales with the mean spacing of the pair: 2.2 < 1.5 x 1.5
        let mut f = frame(&[[0.0, 0.0], [2.2, 0.0]], None);
        assert_eq!(find(&f, 1.5, None, true).unwrap().count(), 2);
        f.spacing = vec![1.0, 2.0];
        assert_eq!(find(&f, 1.5, None, true).unwrap().count(), 1);
    }

    #[test]
    fn no_link_through_fully_damaged_material() {
        // a chain of 7 particles, the middle one fully damaged: two fragments of 3
        let pts: Vec<[f64; 2]> = (0..7).map(|k| [k as f64, 0.0]).collect();
        let mut d = vec![0.0; 7];
        d[3] = 1.0;
        d[2] = 0.99; // partly damaged material still links
        let fr = find(&frame(&pts, Some(d.clone())), DEFAULT_LINK, None, true).unwrap();
        assert_eq!(fr.count(), 2);
        assert_eq!(
            fr.list
                .iter()
                .map(|f| (f.label, f.particles))
                .collect::<Vec<_>>(),
            vec![(0, 3), (4, 3)]
        );
        assert_eq!(fr.damaged_mass, 1.0);
        assert_eq!(fr.label[3], -1.0);
        // without the cut the chain is one piece
        let whole = find(&frame(&pts, Some(d)), DEFAULT_LINK, None, false).unwrap();
        assert_eq!(whole.count(), 1);
        assert_eq!(whole.damaged_mass, 0.0);
    }

    #[test]
    fn a_selection_and_non_finite_positions() {
        let mut pts = block(0.0, 0.0);
        pts.push([f64::NAN, 0.0]);
        let fr = find(&frame(&pts, None), DEFAULT_LINK, Some(&[0, 1, 2, 9]), true).unwrap();
        // the bottom row only; the NaN particle is in none
        assert_eq!(fr.count(), 1);
        assert_eq!(fr.list[0].particles, 3);
        assert_eq!(fr.label[9], -1.0);
        assert_eq!(fr.label[4], -1.0);
    }

    #[test]
    fn labels_do_not_depend_on_the_visiting_order() {
        // particles 0 and 2 are linked only through 3: the label is still the smallest id;
        // equal masses are ordered by label
        let pts = vec![[0.0, 0.0], [10.0, 0.0], [2.0, 0.0], [1.0, 0.0], [11.0, 0.0]];
        let fr = find(&frame(&pts, None), DEFAULT_LINK, None, true).unwrap();
        assert_eq!(
            fr.list
                .iter()
                .map(|f| (f.label, f.particles))
                .collect::<Vec<_>>(),
            vec![(0, 3), (1, 2)]
        );
        assert_eq!(fr.label, vec![0.0, 1.0, 0.0, 0.0, 1.0]);
        let pts2 = vec![[0.0, 0.0], [10.0, 0.0], [12.0, 0.0]];
        let fr2 = find(&frame(&pts2, None), DEFAULT_LINK, None, true).unwrap();
        assert_eq!(
            fr2.list.iter().map(|f| f.label).collect::<Vec<_>>(),
            vec![0, 1, 2]
        );
    }

    #[test]
    fn cumulative_distribution_by_hand() {
        // fragments of 9 and 4 particles: smallest first, 4/13 then 13/13; counts 2 then 1
        let mut pts: Vec<[f64; 2]> = vec![[5.0, 0.0], [6.0, 0.0], [5.0, 1.0], [6.0, 1.0]];
        pts.extend(block(0.0, 0.0));
        let fr = find(&frame(&pts, None), DEFAULT_LINK, None, true).unwrap();
        let c = cumulative(&fr);
        assert_eq!(c, vec![(4.0, 4.0 / 13.0, 2), (9.0, 1.0, 1)]);
    }

    #[test]
    fn three_dimensions_and_one() {
        // 3D: two cubes of 8 with a gap of 2 spacings along z
        let mut f = frame(&[], None);
        f.dim = 3;
        for k in 0..16 {
            let z = (k / 4 % 2) as f64 + if k >= 8 { 3.0 } else { 0.0 };
            f.positions.push([(k % 2) as f64, (k / 2 % 2) as f64, z]);
        }
        f.spacing = vec![1.0; 16];
        f.body = vec![0; 16];
        f.scalars = vec![("mass".into(), vec![0.5; 16])];
        f.vectors.clear();
        let fr = find(&f, DEFAULT_LINK, None, true).unwrap();
        assert_eq!(fr.count(), 2);
        assert_eq!(fr.list[0].mass, 4.0);
        assert_eq!(fr.list[1].centre, [0.5, 0.5, 3.5]);
        // 1D: a rod with one gap
        let mut g = frame(&[], None);
        g.dim = 1;
        g.positions = [0.0, 1.0, 2.0, 4.0, 5.0]
            .iter()
            .map(|&x| [x, 0.0, 0.0])
            .collect();
        g.spacing = vec![1.0; 5];
        g.body = vec![0; 5];
        g.scalars = vec![("mass".into(), vec![1.0; 5])];
        g.vectors.clear();
        assert_eq!(find(&g, DEFAULT_LINK, None, true).unwrap().count(), 2);
    }
}
