//! A small DSL over the [`Graph`]: [`Expr`] and [`Vec3`] handles with operator
//! overloading, so that a model file reads like docs/model.md.
//!
//! ```text
//! let ctx = Ctx::new();
//! let x = Vec3::new(ctx.input("x"), ctx.input("y"), ctx.input("z"));
//! let m = ctx.param("m");
//! let kinetic = 0.5 * m * x.norm2(); // the test below evaluates it
//! ```

use crate::graph::{Graph, Id};
use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The graph under construction, shared by every handle built from it.
#[derive(Debug, Default)]
pub struct Ctx {
    graph: RefCell<Graph>,
}

impl Ctx {
    /// A context over an empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// A context that goes on building `graph`.
    pub fn from_graph(graph: Graph) -> Self {
        Ctx { graph: RefCell::new(graph) }
    }

    /// A per-evaluation input.
    pub fn input(&self, name: &str) -> Expr<'_> {
        let id = self.graph.borrow_mut().input(name);
        self.expr(id)
    }

    /// A robot parameter.
    pub fn param(&self, name: &str) -> Expr<'_> {
        let id = self.graph.borrow_mut().param(name);
        self.expr(id)
    }

    /// A constant.
    pub fn constant(&self, v: f64) -> Expr<'_> {
        let id = self.graph.borrow_mut().constant(v);
        self.expr(id)
    }

    /// The handle of an existing node.
    pub fn expr(&self, id: Id) -> Expr<'_> {
        Expr { ctx: self, id }
    }

    /// Runs `f` with write access to the graph (for differentiation passes).
    pub fn with_graph<R>(&self, f: impl FnOnce(&mut Graph) -> R) -> R {
        f(&mut self.graph.borrow_mut())
    }

    /// The graph, ending the context.
    pub fn into_graph(self) -> Graph {
        self.graph.into_inner()
    }
}

/// A scalar expression: a node id and the context it lives in.
#[derive(Clone, Copy, Debug)]
pub struct Expr<'c> {
    ctx: &'c Ctx,
    id: Id,
}

impl<'c> Expr<'c> {
    /// The node id.
    pub fn id(self) -> Id {
        self.id
    }

    fn with(self, f: impl FnOnce(&mut Graph) -> Id) -> Self {
        let id = self.ctx.with_graph(f);
        Expr { ctx: self.ctx, id }
    }

    fn lift(self, v: f64) -> Self {
        self.ctx.constant(v)
    }

    /// `self^n`.
    pub fn powi(self, n: i32) -> Self {
        self.with(|g| g.powi(self.id, n))
    }
    /// Square root.
    pub fn sqrt(self) -> Self {
        self.with(|g| g.sqrt(self.id))
    }
    /// Sine.
    pub fn sin(self) -> Self {
        self.with(|g| g.sin(self.id))
    }
    /// Cosine.
    pub fn cos(self) -> Self {
        self.with(|g| g.cos(self.id))
    }
    /// Arc sine.
    pub fn asin(self) -> Self {
        self.with(|g| g.asin(self.id))
    }
    /// Arc cosine.
    pub fn acos(self) -> Self {
        self.with(|g| g.acos(self.id))
    }
    /// `sign(self)`: 1, -1 or 0.
    pub fn sign(self) -> Self {
        self.with(|g| g.sign(self.id))
    }
    /// `atan2(self, x)`.
    pub fn atan2(self, x: Self) -> Self {
        self.with(|g| g.atan2(self.id, x.id))
    }
}

macro_rules! expr_binop {
    ($tr:ident, $m:ident) => {
        impl<'c> $tr for Expr<'c> {
            type Output = Expr<'c>;
            fn $m(self, o: Expr<'c>) -> Expr<'c> {
                self.with(|g| g.$m(self.id, o.id))
            }
        }
        impl<'c> $tr<f64> for Expr<'c> {
            type Output = Expr<'c>;
            fn $m(self, o: f64) -> Expr<'c> {
                self.$m(self.lift(o))
            }
        }
        impl<'c> $tr<Expr<'c>> for f64 {
            type Output = Expr<'c>;
            fn $m(self, o: Expr<'c>) -> Expr<'c> {
                o.lift(self).$m(o)
            }
        }
    };
}
expr_binop!(Add, add);
expr_binop!(Sub, sub);
expr_binop!(Mul, mul);
expr_binop!(Div, div);

impl<'c> Neg for Expr<'c> {
    type Output = Expr<'c>;
    fn neg(self) -> Expr<'c> {
        self.with(|g| g.neg(self.id))
    }
}

/// A 3-vector of expressions.
#[derive(Clone, Copy, Debug)]
pub struct Vec3<'c> {
    /// First component.
    pub x: Expr<'c>,
    /// Second component.
    pub y: Expr<'c>,
    /// Third component.
    pub z: Expr<'c>,
}

impl<'c> Vec3<'c> {
    /// A vector from its components.
    pub fn new(x: Expr<'c>, y: Expr<'c>, z: Expr<'c>) -> Self {
        Vec3 { x, y, z }
    }
    /// The components as an array.
    pub fn to_array(self) -> [Expr<'c>; 3] {
        [self.x, self.y, self.z]
    }
    /// A vector from an array.
    pub fn from_array(a: [Expr<'c>; 3]) -> Self {
        Vec3 { x: a[0], y: a[1], z: a[2] }
    }
    /// Dot product.
    pub fn dot(self, o: Self) -> Expr<'c> {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    pub fn cross(self, o: Self) -> Self {
        Vec3 { x: self.y * o.z - self.z * o.y, y: self.z * o.x - self.x * o.z, z: self.x * o.y - self.y * o.x }
    }
    /// Squared length.
    pub fn norm2(self) -> Expr<'c> {
        self.dot(self)
    }
    /// Scaled by `k`.
    pub fn scale(self, k: Expr<'c>) -> Self {
        Vec3 { x: self.x * k, y: self.y * k, z: self.z * k }
    }
}

impl<'c> Add for Vec3<'c> {
    type Output = Vec3<'c>;
    fn add(self, o: Self) -> Self {
        Vec3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<'c> Sub for Vec3<'c> {
    type Output = Vec3<'c>;
    fn sub(self, o: Self) -> Self {
        Vec3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl<'c> Neg for Vec3<'c> {
    type Output = Vec3<'c>;
    fn neg(self) -> Self {
        Vec3 { x: -self.x, y: -self.y, z: -self.z }
    }
}

impl<'c> Mul<Expr<'c>> for Vec3<'c> {
    type Output = Vec3<'c>;
    fn mul(self, k: Expr<'c>) -> Self {
        self.scale(k)
    }
}

impl<'c> Mul<f64> for Vec3<'c> {
    type Output = Vec3<'c>;
    fn mul(self, k: f64) -> Self {
        Vec3 { x: self.x * k, y: self.y * k, z: self.z * k }
    }
}

impl<'c> Mul<Vec3<'c>> for Expr<'c> {
    type Output = Vec3<'c>;
    fn mul(self, v: Vec3<'c>) -> Vec3<'c> {
        v.scale(self)
    }
}

impl<'c> Mul<Vec3<'c>> for f64 {
    type Output = Vec3<'c>;
    fn mul(self, v: Vec3<'c>) -> Vec3<'c> {
        v * self
    }
}

impl<'c> Div<Expr<'c>> for Vec3<'c> {
    type Output = Vec3<'c>;
    fn div(self, k: Expr<'c>) -> Self {
        Vec3 { x: self.x / k, y: self.y / k, z: self.z / k }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn energies_read_like_physics() {
        let ctx = Ctx::new();
        let x = Vec3::new(ctx.input("x"), ctx.input("y"), ctx.input("z"));
        let m = ctx.param("m");
        let kinetic = 0.5 * m * x.norm2();
        let id = kinetic.id();
        let g = ctx.into_graph();
        assert_eq!(g.eval(&[id], &[1.0, 2.0, 2.0], &[2.0]), vec![9.0]);
    }
}
