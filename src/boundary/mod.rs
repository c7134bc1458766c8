//! Boundaries as ghosts: rigid walls (type II mirror particles, physics.md section 7),
//! symmetry planes and the axis of an axisymmetric run are all mirror planes that make ghost
//! copies of the particles near them. Planes are applied in turn to owned particles and to the
//! ghosts already made, so two planes meeting at a corner also fill the corner.
//! Type I walls (Monaghan 1994 repulsive force) act directly on the particles near the plane.

use crate::geometry::{Sym3, T3, V};
use crate::particles::Particles;

/// Velocity condition of a mirror plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slip {
    /// tangential velocity kept, normal reversed (symmetry planes, frictionless walls, the axis)
    Free,
    /// the whole velocity reversed relative to the wall
    NoSlip,
}

/// How a wall acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WallKind {
    Ghost,
    Repulsive,
    Both,
}

/// Monaghan (1994) repulsive force parameters: f(r) = D [(r0/r)^p1 - (r0/r)^p2] / r for r < r0
/// (Liu & Liu 2003 eq. 4.93), acting along the wall normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Repulsion {
    pub d: f64,
    pub r0: f64,
    pub p1: f64,
    pub p2: f64,
}

/// A plane x.n = x0.n with unit normal `normal` pointing into the material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane<const D: usize> {
    pub point: V<D>,
    pub normal: V<D>,
    pub kind: WallKind,
    pub slip: Slip,
    pub repulsion: Option<Repulsion>,
    /// true for a wall (its work is booked as wall work), false for symmetry
    pub is_wall: bool,
}

impl<const D: usize> Plane<D> {
    #[inline]
    pub fn distance(&self, x: &V<D>) -> f64 {
        (*x - self.point).dot(self.normal)
    }
    #[inline]
    pub fn mirror_point(&self, x: &V<D>) -> V<D> {
        *x - self.normal * (2.0 * self.distance(x))
    }
    #[inline]
    pub fn mirror_velocity(&self, v: &V<D>) -> V<D> {
        match self.slip {
            Slip::Free => *v - self.normal * (2.0 * v.dot(self.normal)),
            Slip::NoSlip => -*v,
        }
    }
    /// Mirror a tensor: R T R with R = I - 2 n n (the normal in the first D axes).
    pub fn mirror_tensor(&self, t: &Sym3) -> Sym3 {
        let full: [[f64; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|b| t.get(a, b)));
        let o = self.reflect(&full, 3);
        Sym3([o[0][0], o[1][1], o[2][2], o[0][1], o[0][2], o[1][2]])
    }
    /// Mirror a general (not necessarily symmetric) matrix of the first D axes: R A R.
    pub fn mirror_matrix(&self, t: &T3) -> T3 {
        T3(self.reflect(&t.0, D))
    }
    /// R T R on the leading `dims` x `dims` block of `t` (the other entries kept).
    fn reflect(&self, t: &[[f64; 3]; 3], dims: usize) -> [[f64; 3]; 3] {
        let mut n3 = [0.0; 3];
        n3[..D].copy_from_slice(&self.normal.0);
        let rm = |a: usize, b: usize| (if a == b { 1.0 } else { 0.0 }) - 2.0 * n3[a] * n3[b];
        let mut o = *t;
        for a in 0..dims {
            for b in 0..dims {
                let mut s = 0.0;
                for c in 0..dims {
                    for d in 0..dims {
                        s += rm(a, c) * t[c][d] * rm(d, b);
                    }
                }
                o[a][b] = s;
            }
        }
        o
    }
    pub fn makes_ghosts(&self) -> bool {
        matches!(self.kind, WallKind::Ghost | WallKind::Both)
    }
}

/// Make the ghosts of every mirror plane. `reach(i)` is the distance within which particle i's
/// image is needed (support times its smoothing length).
pub fn make_ghosts<const D: usize>(ps: &mut Particles<D>, planes: &[Plane<D>], support: f64) {
    make_ghosts_with_skin(ps, planes, support, 0.0);
}

/// `make_ghosts` for a Verlet list with a skin (a fraction of the reach): the images are made
/// within (support hmax)(1 + skin) of a plane, and also for sources up to skin support hmax
/// behind it (a ghost of another plane may move onto the material side before the next
/// rebuild). `refresh_images` then keeps, step by step, only the ghosts `make_ghosts` would make.
/// With skin = 0 this is `make_ghosts` exactly.
pub fn make_ghosts_with_skin<const D: usize>(
    ps: &mut Particles<D>,
    planes: &[Plane<D>],
    support: f64,
    skin: f64,
) {
    ps.truncate_ghosts();
    let hmax = ps.h.iter().cloned().fold(0.0, f64::max);
    let reach = support * hmax * (1.0 + skin);
    let behind = -(support * hmax * skin);
    for (k, pl) in planes.iter().enumerate() {
        if !pl.makes_ghosts() {
            continue;
        }
        let count = ps.total();
        for i in 0..count {
            let d = pl.distance(&ps.x[i]);
            if d >= behind && d < reach {
                let x = pl.mirror_point(&ps.x[i]);
                let v = pl.mirror_velocity(&ps.v[i]);
                let s = pl.mirror_tensor(&ps.s[i]);
                ps.push_ghost(i, k as u16, x, v, s);
            }
        }
    }
}

/// Between rebuilds of a Verlet list: refresh every ghost from its immediate parent's current
/// state, in creation order (a parent before its children), as `make_ghosts` computes it
/// (position and velocity mirrored, stress mirrored, rho, e, p, c, h copied). A ghost that
/// `make_ghosts` would not make at the current state (its parent not made, or the parent
/// behind the plane or beyond the reach support hmax) is put at infinity, where no pair test
/// finds it: the ghosts in range are then exactly those of `make_ghosts`, in the same relative
/// order. `live` is a work buffer. Returns the number of ghosts in use.
pub fn refresh_images<const D: usize>(
    ps: &mut Particles<D>,
    planes: &[Plane<D>],
    support: f64,
    live: &mut Vec<bool>,
) -> usize {
    let n = ps.n;
    live.clear();
    if ps.n_ghosts() == 0 {
        return 0;
    }
    let hmax = ps.h[..n].iter().cloned().fold(0.0, f64::max);
    let reach = support * hmax;
    live.resize(ps.n_ghosts(), false);
    let mut used = 0;
    for g in 0..ps.n_ghosts() {
        let k = n + g;
        let p = ps.ghost_parent[g] as usize;
        let pl = &planes[ps.ghost_tf[g] as usize];
        let parent_live = p < n || live[p - n];
        let d = if parent_live {
            pl.distance(&ps.x[p])
        } else {
            -1.0
        };
        if parent_live && d >= 0.0 && d < reach {
            live[g] = true;
            used += 1;
            ps.x[k] = pl.mirror_point(&ps.x[p]);
            ps.v[k] = pl.mirror_velocity(&ps.v[p]);
            ps.s[k] = pl.mirror_tensor(&ps.s[p]);
            ps.copy_scalars(k, p);
        } else {
            ps.x[k] = V([f64::INFINITY; D]);
        }
    }
    used
}

/// Copy the scalar state of the owned particles into their ghosts again (after the owned
/// density, pressure or sound speed changed, e.g. by summation density).
pub fn refresh_ghosts<const D: usize>(ps: &mut Particles<D>) {
    let n = ps.n;
    for g in 0..ps.n_ghosts() {
        let k = n + g;
        let src = ps.ghost_src[g] as usize;
        ps.copy_scalars(k, src);
    }
}

/// Monaghan (1994) repulsive acceleration on particle at `x` from a type I wall.
#[inline]
pub fn repulsion_accel<const D: usize>(pl: &Plane<D>, x: &V<D>) -> V<D> {
    let Some(rp) = pl.repulsion else {
        return V::ZERO;
    };
    let r = pl.distance(x);
    if r <= 0.0 || r >= rp.r0 {
        return V::ZERO;
    }
    let q = rp.r0 / r;
    // f = D [(r0/r)^p1 - (r0/r)^p2] / r along the normal (x/r^2 times r)
    pl.normal * (rp.d * (q.powf(rp.p1) - q.powf(rp.p2)) / r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane() -> Plane<2> {
        Plane {
            point: V([0.0, 1.0]),
            normal: V([0.0, 1.0]),
            kind: WallKind::Ghost,
            slip: Slip::Free,
            repulsion: None,
            is_wall: true,
        }
    }

    /// R A R for the plane y = 1 (R = diag(1, -1)): the off-diagonal terms change sign.
    #[test]
    fn mirror_matrix_by_hand() {
        let a = T3([[1.0, 2.0, 0.0], [3.0, 4.0, 0.0], [0.0, 0.0, 1.0]]);
        let m = plane().mirror_matrix(&a);
        assert_eq!(m.0[0], [1.0, -2.0, 0.0]);
        assert_eq!(m.0[1], [-3.0, 4.0, 0.0]);
        assert_eq!(m.0[2], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn mirror_by_hand() {
        let p = plane();
        assert_eq!(p.mirror_point(&V([0.3, 1.5])), V([0.3, 0.5]));
        assert_eq!(p.mirror_velocity(&V([2.0, -3.0])), V([2.0, 3.0]));
        let mut q = p;
        q.slip = Slip::NoSlip;
        assert_eq!(q.mirror_velocity(&V([2.0, -3.0])), V([-2.0, 3.0]));
        // shear S_xy flips sign across a plane normal to y; normal stresses stay
        let t = p.mirror_tensor(&Sym3([1.0, 2.0, 3.0, 4.0, 0.0, 0.0]));
        assert_eq!(t, Sym3([1.0, 2.0, 3.0, -4.0, 0.0, 0.0]));
    }

    #[test]
    fn repulsion_by_hand() {
        let mut p = plane();
        p.repulsion = Some(Repulsion {
            d: 10.0,
            r0: 0.2,
            p1: 12.0,
            p2: 4.0,
        });
        // r = 0.1: q = 2, f = 10 (4096 - 16)/0.1 = 408000 along +y
        let a = repulsion_accel(&p, &V([0.0, 1.1]));
        assert!((a[1] - 408000.0).abs() < 1e-6 && a[0] == 0.0);
        assert_eq!(repulsion_accel(&p, &V([0.0, 1.3])), V::ZERO);
    }
}
